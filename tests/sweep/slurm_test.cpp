// The Slurm plan of a sweep (include/rendezvous/sweep/slurm.hpp): shard sizes,
// resources, scripts, the submission record and shard states. The cluster itself
// is exercised by tests/slurm/slurm_sweep_test.py.

#include "rendezvous/sweep/slurm.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

// 3 robots, 2 s: a few milliseconds per run.
const char* const kTiny = R"(
name: tiny_slurm
seed: 5
team:
  count: 3
  model: {type: unicycle, preset: turtlebot3_burger}
  initial:
    random: {min: [-1, -1], max: [1, 1], heading: [-3.14, 3.14], min_separation: 0.4}
graph: {type: ring}
sensing: {delta: 0.3}
integrator: {type: rk4, step: 0.01}
simulation: {duration: 2}
sweep:
  seeds: 5
  grid: {controller.k_c: [2, 5]}
)";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(RENDEZVOUS_BINARY_DIR) / "test-scratch" / "slurm" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(SlurmPlan, RunsInShardCountsTheRunIdsOfEachShard) {
  for (long runs : {1L, 7L, 12L, 100L}) {
    for (int n : {1, 3, 4, 7}) {
      long sum = 0;
      for (int k = 1; k <= n; ++k) {
        long count = 0;  // independently: the ids that Shard::contains
        for (long id = 0; id < runs; ++id) count += Shard{k, n}.contains(id);
        EXPECT_EQ(runs_in_shard(runs, k, n), count) << runs << " " << k << "/" << n;
        sum += count;
      }
      EXPECT_EQ(sum, runs);
    }
  }
}

TEST(SlurmPlan, TimeLimitsAndArrayRangesInSlurmsFormats) {
  EXPECT_EQ(slurm_time(1), "0:01:00");
  EXPECT_EQ(slurm_time(60), "0:01:00");
  EXPECT_EQ(slurm_time(61), "0:02:00");
  EXPECT_EQ(slurm_time(3 * 3600 + 5 * 60), "3:05:00");
  EXPECT_EQ(slurm_time(2 * 86400 + 3600), "2-01:00:00");
  EXPECT_EQ(array_ranges({1, 2, 3, 4}), "1-4");
  EXPECT_EQ(array_ranges({7, 3, 5, 8, 9}), "3,5,7-9");
  EXPECT_EQ(array_ranges({2}), "2");
}

TEST(SlurmPlan, ResourcesFollowTheProbe) {
  CostProbe p;
  p.mean_run_s = 8.0;
  p.max_run_s = 10.0;
  p.peak_rss_mb = 100;
  // 100 runs on 4 CPUs: 25 rounds of the slowest run, doubled, plus a minute.
  ShardResources r = estimate_resources(p, 100, 4);
  EXPECT_EQ(r.cpus, 4);
  EXPECT_EQ(r.time, slurm_time(2 * 10.0 * 25 + 60));  // 560 s -> 10 min
  EXPECT_EQ(r.time, "0:10:00");
  EXPECT_EQ(r.mem, "320M");  // 2 x 100 + 3 x 32 = 296, up to a multiple of 64
  EXPECT_EQ(estimate_resources(p, 100, 1).mem, "256M");  // 200: the 256 MB floor
  p.peak_rss_mb = 300;
  r = estimate_resources(p, 100, 4);
  EXPECT_EQ(r.mem, "704M");  // 600 + 96 = 696 -> 704
  p.max_run_s = 0.01;
  EXPECT_EQ(estimate_resources(p, 3, 1).time, "0:05:00");  // the 5-minute floor
  // Shards: one hour of mean work each, within [1, min(runs, 1000)].
  EXPECT_EQ(default_shard_count(p, 900, 1), 2);  // 7200 s
  EXPECT_EQ(default_shard_count(p, 901, 1), 3);
  EXPECT_EQ(default_shard_count(p, 900, 2), 1);
  p.mean_run_s = 1000.0;
  EXPECT_EQ(default_shard_count(p, 12, 1), 4);  // 12000 s: 3.3 hours
  p.mean_run_s = 10000.0;
  EXPECT_EQ(default_shard_count(p, 12, 1), 12);  // one run per shard at most
  EXPECT_EQ(default_shard_count(p, 100000, 1), 1000);
}

TEST(SlurmPlan, ScriptsRunEveryShardIntoItsOwnDirectory) {
  SlurmPlan p;
  p.exe = "/opt/rv/bin/rendezvous";
  p.dir = "/scratch/it's/sweep";
  p.overrides = {"sweep.seeds=4", "sweep.grid={controller.k_c: [2, 5]}"};
  p.shards = 4;
  p.array = {1, 2, 4};
  p.job_name = "rv-x";
  p.partition = "short";
  p.resources = {2, "0:05:00", "256M"};
  const std::string a = array_script(p);
  EXPECT_NE(a.find("#SBATCH --array=1-2,4\n"), std::string::npos) << a;
  EXPECT_NE(a.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_EQ(a.find("--account"), std::string::npos);
  EXPECT_NE(a.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
  EXPECT_NE(a.find("--shard \"${SLURM_ARRAY_TASK_ID}/4\""), std::string::npos);
  EXPECT_NE(a.find("--resume"), std::string::npos);
  const std::string m = merge_script(p);
  for (int k = 1; k <= 4; ++k) EXPECT_NE(m.find(shell_quote(shard_dir(p.dir, k))), std::string::npos);
  EXPECT_EQ(shard_dirs(p.dir, 2),
            (std::vector<std::string>{"/scratch/it's/sweep/shards/1", "/scratch/it's/sweep/shards/2"}));
  EXPECT_NE(report_script(p).find("sweep-status"), std::string::npos);

  // The exec line, run by /bin/sh with echo in place of the program, gives the
  // words back exactly (quoting of ', spaces, braces).
  const std::string exec_line =
      a.substr(a.find("exec ") + 5, a.find('\n', a.find("exec ")) - a.find("exec ") - 5);
  const fs::path dir = scratch("quote");
  const std::string cmd = "SLURM_ARRAY_TASK_ID=3 SLURM_CPUS_PER_TASK=2; printf '%s\\n' " +
                          exec_line.substr(exec_line.find(' ') + 1) + " > " + (dir / "words").string();
  ASSERT_EQ(std::system(("/bin/sh -c " + shell_quote(cmd)).c_str()), 0);
  std::ifstream in(dir / "words");
  std::vector<std::string> words;
  for (std::string w; std::getline(in, w);) words.push_back(w);
  const std::vector<std::string> want = {"sweep",     "/scratch/it's/sweep/slurm/scenario.yaml",
                                         "--set",     "sweep.seeds=4",
                                         "--set",     "sweep.grid={controller.k_c: [2, 5]}",
                                         "--shard",   "3/4",
                                         "--out",     "/scratch/it's/sweep/shards/3",
                                         "--threads", "2",
                                         "--resume",  "--no-plots",
                                         "-q"};
  EXPECT_EQ(words, want);
}

/// An #SBATCH value read back by the rules of sbatch's own parser (src/sbatch/opt.c,
/// _get_argument): ' or " group characters, blanks included; a backslash takes the
/// next character as it is, inside quotes too; an unquoted # ends the line; an
/// unquoted blank ends the argument.
std::string read_back(const std::string& text) {
  std::string out;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\\' && i + 1 < text.size()) {
      out += text[++i];
    } else if (quote != 0) {
      if (c == quote) quote = 0;
      else out += c;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' || c == ' ' || c == '\t') {
      break;
    } else {
      out += c;
    }
  }
  return out;
}

TEST(SlurmPlan, SbatchValuesWithBlanksQuotesAndHashesReadBackWhole) {
  for (const std::string v : {"rv-x", "/scratch/my sweeps/x", "it's", "a \"b\" c", "back\\slash",
                              "/data/run #1/logs/shard-%a-%A.out", "tab\there", ""}) {
    EXPECT_EQ(read_back(sbatch_quote(v, "--output")), v) << sbatch_quote(v, "--output");
  }
  EXPECT_EQ(sbatch_quote("rv-x", "--job-name"), "rv-x");  // plain words stay as they are
  try {
    sbatch_quote("a\nb", "--job-name");
    ADD_FAILURE() << "a line break was accepted";
  } catch (const SweepError& e) {
    EXPECT_STREQ(e.what(), "--job-name: a line break cannot go in an #SBATCH line");
  }
  // Every #SBATCH line of the scripts reads back to the value given.
  SlurmPlan p;
  p.exe = "/opt/rv/bin/rendezvous";
  p.dir = "/scratch/my sweeps/run #1 (50%)";
  p.shards = 2;
  p.array = {1, 2};
  p.job_name = "rv test";
  p.account = "lab \"a\"";
  p.resources = {1, "0:05:00", "256M"};
  std::map<std::string, std::string> got;
  std::istringstream in(array_script(p));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#SBATCH --", 0) != 0) continue;
    const std::string arg = line.substr(8);
    const auto eq = arg.find('=');
    got[arg.substr(0, eq)] = read_back(arg.substr(eq + 1));
  }
  EXPECT_EQ(got["--job-name"], "rv test");
  EXPECT_EQ(got["--account"], "lab \"a\"");
  EXPECT_EQ(got["--output"], "/scratch/my sweeps/run #1 (50%%)/slurm/logs/shard-%a-%A.out");
  EXPECT_EQ(got["--array"], "1-2");
}

TEST(SlurmPlan, SubmissionRecordRoundTrips) {
  const fs::path dir = scratch("record");
  fs::create_directories(dir / "slurm");
  SubmissionRecord r;
  r.fingerprint = "abc123";
  r.shards = 5;
  r.runs = 17;
  r.jobs = {{"array", "40", {1, 2, 3, 4, 5}},
            {"merge", "41", {}},
            {"report", "42", {}},
            {"array", "50", {2, 5}},
            {"merge", "51", {}}};
  write_submission(dir.string(), r);
  const SubmissionRecord back = read_submission(dir.string());
  EXPECT_EQ(back.fingerprint, "abc123");
  EXPECT_EQ(back.shards, 5);
  EXPECT_EQ(back.runs, 17);
  ASSERT_EQ(back.jobs.size(), 5u);
  EXPECT_EQ(back.jobs[3].shards, (std::vector<int>{2, 5}));
  EXPECT_EQ(back.array_job_of(1), "40");
  EXPECT_EQ(back.array_job_of(5), "50");
  std::ofstream(dir / "slurm" / "submission.txt") << "something else\n";
  try {
    read_submission(dir.string());
    FAIL();
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("not a rendezvous Slurm submission record"), std::string::npos);
  }
}

TEST(SlurmPlan, JobStatesFromSqueueAndSacct) {
  const auto s = parse_job_states(
      "40_1|COMPLETED|0:0\n40_3|FAILED|1:0\n40_[4-5]|PENDING\n40_2|CANCELLED by 0|0:15\n"
      "40.batch|FAILED|1:0\n41|PENDING\ngarbage\n");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s.at("40_3"), (std::pair<std::string, std::string>{"FAILED", "1:0"}));
  EXPECT_EQ(s.at("40_2").first, "CANCELLED");
  EXPECT_EQ(s.at("41").first, "PENDING");
  EXPECT_TRUE(slurm_state_active("RUNNING"));
  EXPECT_TRUE(slurm_state_active("PENDING"));
  EXPECT_FALSE(slurm_state_active("FAILED"));
  EXPECT_FALSE(slurm_state_active(""));
}

TEST(SlurmPlan, ShardStatesComeFromTheJournals) {
  const fs::path dir = scratch("states");
  const SweepSpec spec = parse_sweep_text(kTiny, {}, "tiny.yaml");
  ASSERT_EQ(spec.num_runs(), 10);
  SubmissionRecord r;
  std::ostringstream fp;
  fp << std::hex << spec.fingerprint();
  r.fingerprint = fp.str();
  EXPECT_EQ(spec.fingerprint_hex(), fp.str());
  r.shards = 3;
  r.runs = spec.num_runs();
  r.jobs = {{"array", "7", {1, 2}}};
  SweepOptions o;
  o.threads = 1;
  o.out_dir = shard_dir(dir.string(), 1);
  o.shard = {1, 3};
  run_sweep(spec, o);  // shard 1 complete: 4 runs
  o.out_dir = shard_dir(dir.string(), 2);
  o.shard = {2, 3};
  o.max_runs = 1;
  run_sweep(spec, o);  // shard 2: 1 of 3
  const std::vector<ShardState> s = read_shard_states(dir.string(), r);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].runs, 4);
  EXPECT_EQ(s[0].done, 4);
  EXPECT_EQ(s[0].state(), "done");
  EXPECT_EQ(s[1].done, 1);
  EXPECT_EQ(s[1].job, "7_2");
  EXPECT_EQ(s[1].state(), "failed");
  ShardState running = s[1];
  running.slurm_state = "RUNNING";
  EXPECT_EQ(running.state(), "running");
  EXPECT_EQ(s[2].done, 0);
  EXPECT_EQ(s[2].state(), "not submitted");
  // A shard directory of another sweep is refused.
  r.fingerprint = "0";
  EXPECT_THROW(read_shard_states(dir.string(), r), SweepError);
}

TEST(SlurmPlan, ProbeMeasuresRunsSpreadOverTheSweep) {
  const SweepSpec spec = parse_sweep_text(kTiny, {}, "tiny.yaml");
  const CostProbe p = probe_cost(spec, 3, false);
  EXPECT_EQ(p.runs, 3);
  EXPECT_GT(p.mean_run_s, 0.0);
  EXPECT_GE(p.max_run_s, p.mean_run_s);
  EXPECT_GT(p.peak_rss_mb, 1);
  EXPECT_EQ(probe_cost(spec, 50, false).runs, 10);  // at most every run once
  EXPECT_EQ(probe_cost(spec, 0, false).runs, 0);
}

}  // namespace
}  // namespace rendezvous
