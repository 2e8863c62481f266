// `rendezvous sweep-submit SCENARIO` and `rendezvous sweep-status DIR`: a sweep as a
// Slurm job array (docs/sweep.md, "Slurm"). Thin: parse, plan with the sweep
// library (src/sweep/slurm.cpp), call sbatch / squeue / sacct, print.

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "rendezvous/io/run_output.hpp"
#include "rendezvous/sweep/slurm.hpp"
#include "rendezvous/sweep/sweep.hpp"

namespace rendezvous::cli {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& what) { throw SweepError(what); }

struct Captured {
  bool started = false;
  int status = -1;  ///< exit status, -1 if killed by a signal
  std::string out, err;
};

/// Runs argv (no shell) and captures stdout and stderr.
Captured run_captured(const std::vector<std::string>& args) {
  Captured c;
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) return c;
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    return c;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(err_pipe[0]);
    std::vector<std::string> a = args;
    std::vector<char*> argv;
    for (std::string& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (pid < 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    return c;
  }
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&c.out, &c.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) break;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<std::size_t>(n));
      } else {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  if (waitpid(pid, &status, 0) == pid) {
    c.started = !(WIFEXITED(status) && WEXITSTATUS(status) == 127 && c.out.empty());
    c.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return c;
}

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    if (d.empty()) d = ".";
    if (access((d + "/" + name).c_str(), X_OK) == 0) return true;
  }
  return false;
}

/// The lines of a tool's stderr (or stdout) as one line.
std::string one_line(const std::string& text) {
  std::string s;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (!s.empty()) s += "; ";
    s += line;
  }
  return s.empty() ? "(no message)" : s;
}

std::string absolute(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

void write_text(const std::string& path, const std::string& text, bool executable) {
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw OutputError(path + ": cannot write");
  }
  if (executable)
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

/// Every job of the record as the scheduler sees it: squeue (live, and finished
/// jobs for MinJobAge) then sacct (when accounting is on) for exit codes and
/// jobs squeue no longer knows. `note` says what could not be asked.
std::map<std::string, std::pair<std::string, std::string>> query_jobs(const SubmissionRecord& r,
                                                                      std::string* note) {
  std::map<std::string, std::pair<std::string, std::string>> states;
  std::string ids;
  for (const SubmissionRecord::Job& j : r.jobs) ids += (ids.empty() ? "" : ",") + j.job_id;
  if (ids.empty()) return states;
  if (on_path("sacct")) {
    const Captured c =
        run_captured({"sacct", "-n", "-P", "-X", "-j", ids, "-o", "JobID,State,ExitCode"});
    if (c.status == 0 && (c.out + c.err).find("accounting storage is disabled") == std::string::npos)
      states = parse_job_states(c.out);
    else if (note) *note = "sacct: " + one_line(c.out + c.err);
  }
  if (!on_path("squeue")) {
    if (note) *note = "squeue not on PATH: states from the journals only";
    return states;
  }
  const Captured c = run_captured({"squeue", "-h", "-r", "-t", "all", "-j", ids, "-o", "%i|%T"});
  for (const auto& [job, st] : parse_job_states(c.out)) {
    std::string code = states.count(job) ? states[job].second : "";
    states[job] = {st.first, code};
  }
  return states;
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

struct SweepView {
  SubmissionRecord record;
  std::vector<ShardState> shards;
  std::string merge_job, merge_state, report_job, report_state, note;
  long merged = -1;  ///< rows in DIR/runs.csv, -1 without a merged journal
  bool shards_active() const {
    for (const ShardState& s : shards)
      if (slurm_state_active(s.slurm_state)) return true;
    return false;
  }
  bool active() const {
    return shards_active() || slurm_state_active(merge_state) || slurm_state_active(report_state);
  }
};

SweepView view_of(const std::string& dir) {
  SweepView v;
  v.record = read_submission(dir);
  v.shards = read_shard_states(dir, v.record);
  const auto states = query_jobs(v.record, &v.note);
  for (ShardState& s : v.shards) {
    if (auto it = states.find(s.job); it != states.end()) {
      s.slurm_state = it->second.first;
      s.exit_code = it->second.second;
    }
  }
  for (const SubmissionRecord::Job& j : v.record.jobs) {
    if (j.kind == "merge") v.merge_job = j.job_id;
    if (j.kind == "report") v.report_job = j.job_id;
  }
  if (auto it = states.find(v.merge_job); it != states.end()) v.merge_state = it->second.first;
  if (auto it = states.find(v.report_job); it != states.end()) v.report_state = it->second.first;
  if (fs::exists(dir + "/journal.txt"))
    v.merged = static_cast<long>(read_sweep_rows(dir, nullptr).size());
  return v;
}

void print_view(const std::string& dir, const SweepView& v) {
  std::map<std::string, int> count;
  std::cout << "sweep " << dir << ": " << v.record.runs << " runs in " << v.record.shards
            << " shards\nshard  runs  done  state          job         slurm\n";
  char buf[256];
  for (const ShardState& s : v.shards) {
    const std::string st = s.state();
    ++count[st];
    std::string slurm = s.slurm_state + (s.exit_code.empty() ? "" : " " + s.exit_code);
    std::snprintf(buf, sizeof buf, "%5d %5ld %5ld  %-13s  %-10s  %s", s.index, s.runs, s.done,
                  st.c_str(), s.job.empty() ? "-" : s.job.c_str(), slurm.empty() ? "-" : slurm.c_str());
    std::cout << buf;
    if (st == "failed" && !s.job.empty()) {
      const std::string log = dir + "/slurm/logs/shard-" + std::to_string(s.index) + "-" +
                              s.job.substr(0, s.job.find('_')) + ".out";
      const std::string last = last_line(log);
      std::cout << "  " << log << (last.empty() ? " (no output)" : ": " + last);
    }
    std::cout << "\n";
  }
  std::cout << "merge: "
            << (v.merge_job.empty() ? "not submitted"
                                    : "job " + v.merge_job + " " +
                                          (v.merge_state.empty() ? "(state unknown)" : v.merge_state))
            << "; merged: "
            << (v.merged < 0 ? "no"
                             : std::to_string(v.merged) + " of " + std::to_string(v.record.runs) +
                                   " runs in " + dir + "/runs.csv")
            << "\n";
  std::cout << v.record.shards << " shards: " << count["done"] << " done, " << count["running"]
            << " running, " << count["pending"] << " pending, " << count["failed"] << " failed, "
            << count["not submitted"] << " not submitted\n";
  if (!v.note.empty()) std::cout << "note: " << v.note << "\n";
  if (count["failed"] + count["not submitted"] > 0 && !v.shards_active())
    std::cout << "resubmit the unfinished shards: rendezvous sweep-submit <scenario> [--set ...] --out "
              << dir << " --resume\n";
  std::cout << std::flush;
}

/// sbatch --parsable ARGS...; returns the job id or throws with sbatch's message.
std::string sbatch(const std::vector<std::string>& args, const std::string& what) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  const Captured c = run_captured(argv);
  if (!c.started) fail("sbatch could not be started (install slurm-client, or pass --dry-run)");
  if (c.status != 0) fail("sbatch rejected the " + what + ": " + one_line(c.err + c.out));
  const std::string id = c.out.substr(0, c.out.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    fail("sbatch: unexpected answer for the " + what + ": " + one_line(c.out));
  return id;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) fail("cannot find the rendezvous executable (/proc/self/exe)");
  return p.string();
}

}  // namespace

Subcommand add_sweep_submit_command(CLI::App& parent) {
  struct Options {
    std::string scenario, out, job_name, partition, account, time, mem;
    std::vector<std::string> overrides;
    int shards = 0, cpus = 1, probe_runs = 3;
    bool resume = false, dry_run = false, reference = false, no_plot = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "sweep-submit",
      "run a sweep as a Slurm job array: one task per shard, then merge (docs/sweep.md)");
  app->add_option("scenario", o->scenario, "scenario YAML with a sweep: block")->required();
  app->add_option("--set", o->overrides, "override key=value (repeatable; sweep.* too)");
  app->add_option(
      "--out", o->out,
      "sweep directory, on a filesystem the nodes share (default out/<scenario file stem>-sweep)");
  app->add_option("--shards", o->shards, "array tasks (default: about one hour of measured work each)");
  app->add_option("--job-name", o->job_name,
                  "job name (default rv-<scenario file stem>; -merge, -report appended)");
  app->add_option("--partition", o->partition, "partition (default: the cluster's default)");
  app->add_option("--account", o->account, "account (default: your default account)");
  app->add_option("--time", o->time, "time limit per shard, Slurm format (default: from the probe)");
  app->add_option("--mem", o->mem, "memory per shard, e.g. 2G (default: from the probe)");
  app->add_option("--cpus-per-task", o->cpus, "CPUs (sweep threads) per shard (default 1)");
  app->add_option("--probe-runs", o->probe_runs, "runs measured here to size the shards (default 3)");
  app->add_flag("--resume", o->resume,
                "resubmit only the shards whose journals are missing or incomplete");
  app->add_flag("--dry-run", o->dry_run,
                "write the batch scripts, print the sbatch commands, submit nothing");
  app->add_flag("--reference", o->reference, "every run on the reference Simulator");
  add_no_plots_flag(*app, o->no_plot, "the merge job does not plot", true);
  add_quiet_flag(*app, o->quiet, "print only the job ids");
  return {app, [o]() {
            if (!o->dry_run && !on_path("sbatch"))
              fail(
                  "sbatch not found on PATH (install slurm-client, or pass --dry-run to write the "
                  "scripts only)");
            if (o->cpus < 1) fail("--cpus-per-task: expected >= 1, got " + std::to_string(o->cpus));
            if (o->probe_runs < 0)
              fail("--probe-runs: expected >= 0, got " + std::to_string(o->probe_runs));
            const SweepSpec spec = load_sweep(o->scenario, o->overrides);
            const long runs = spec.num_runs();
            if (o->shards < 0 || o->shards > runs)
              fail("--shards: expected 1 <= N <= " + std::to_string(runs) + " (the sweep's runs), got " +
                   std::to_string(o->shards));
            const std::string stem = fs::path(o->scenario).stem().string();
            const std::string dir = absolute(o->out.empty() ? "out/" + stem + "-sweep" : o->out);
            const std::string fp = spec.fingerprint_hex();

            SubmissionRecord record;
            std::vector<int> shards_to_submit;
            long runs_per_shard = 0;
            if (o->resume) {
              record = read_submission(dir);
              if (record.fingerprint != fp)
                fail(dir +
                     ": submitted for another sweep (scenario, --set, grid and seeds must be the same "
                     "to resume)");
              if (o->shards != 0 && o->shards != record.shards)
                fail("--shards: the sweep in " + dir + " has " + std::to_string(record.shards) +
                     " shards; --resume keeps them (got " + std::to_string(o->shards) + ")");
              SweepView v = view_of(dir);
              std::string active;
              for (const ShardState& s : v.shards)
                if (slurm_state_active(s.slurm_state)) active += (active.empty() ? "" : ", ") + s.job;
              if (slurm_state_active(v.merge_state))
                active += (active.empty() ? "" : ", ") + v.merge_job;
              if (!active.empty())
                fail("--resume: jobs of this sweep are still queued or running (" + active +
                     "); wait for them (rendezvous sweep-status " + dir + " --wait) or scancel them");
              for (const ShardState& s : v.shards) {
                if (s.complete()) continue;
                shards_to_submit.push_back(s.index);
                runs_per_shard = std::max(runs_per_shard, s.runs - s.done);
              }
              if (shards_to_submit.empty() && v.merged == runs) {
                if (!o->quiet)
                  std::cout << "rendezvous sweep-submit: all " << record.shards
                            << " shards are done and merged in " << dir << "; nothing to submit\n";
                return static_cast<int>(kExitOk);
              }
            } else {
              if (fs::exists(submission_path(dir)))
                fail(dir +
                     " already holds a submitted sweep (slurm/submission.txt); pass --resume to "
                     "continue it or choose another --out");
              if (fs::exists(dir + "/journal.txt"))
                fail(dir + " already holds a sweep (journal.txt); choose another --out");
            }

            const bool need_probe = o->time.empty() || o->mem.empty() || (!o->resume && o->shards == 0);
            if (need_probe && o->probe_runs == 0)
              fail("--probe-runs 0: give --shards, --time and --mem, or let a probe measure the runs");
            CostProbe probe;
            if (need_probe) probe = probe_cost(spec, o->probe_runs, o->reference);
            if (!o->resume) {
              record.fingerprint = fp;
              record.runs = runs;
              record.shards = o->shards != 0 ? o->shards : default_shard_count(probe, runs, o->cpus);
              for (int k = 1; k <= record.shards; ++k) shards_to_submit.push_back(k);
              runs_per_shard = runs_in_shard(runs, 1, record.shards);
            }
            SlurmPlan plan;
            plan.exe = self_exe();
            plan.dir = dir;
            plan.overrides = o->overrides;
            plan.shards = record.shards;
            plan.array = shards_to_submit;
            plan.job_name = o->job_name.empty() ? "rv-" + stem : o->job_name;
            plan.partition = o->partition;
            plan.account = o->account;
            plan.resources = estimate_resources(probe, runs_per_shard, o->cpus);
            if (!o->time.empty()) plan.resources.time = o->time;
            if (!o->mem.empty()) plan.resources.mem = o->mem;
            plan.reference_only = o->reference;
            plan.plot = !o->no_plot;

            std::error_code ec;
            fs::create_directories(dir + "/slurm/logs", ec);
            fs::create_directories(dir + "/shards", ec);
            if (ec || !fs::is_directory(dir + "/slurm/logs"))
              throw OutputError(dir + "/slurm: cannot create the directory");
            write_text(slurm_scenario_path(dir), spec.base_text, false);
            const std::string array_sh = dir + "/slurm/shards.sbatch",
                              merge_sh = dir + "/slurm/merge.sbatch",
                              report_sh = dir + "/slurm/report.sbatch";
            if (!shards_to_submit.empty()) write_text(array_sh, array_script(plan), true);
            write_text(merge_sh, merge_script(plan), true);
            write_text(report_sh, report_script(plan), true);
            if (!o->quiet) {
              if (probe.runs > 0) {
                char buf[256];
                std::snprintf(buf, sizeof buf,
                              "probe: %d runs here, mean %.3g s, slowest %.3g s, peak RSS %ld MB\n",
                              probe.runs, probe.mean_run_s, probe.max_run_s, probe.peak_rss_mb);
                std::cout << buf;
              }
              std::cout << "shards: " << record.shards << " (up to " << runs_per_shard
                        << " runs each), --cpus-per-task " << plan.resources.cpus << " --time "
                        << plan.resources.time << " --mem " << plan.resources.mem << "\n";
            }

            if (o->dry_run) {
              if (!shards_to_submit.empty()) std::cout << "sbatch --parsable " << array_sh << "\n";
              const std::string dep =
                  shards_to_submit.empty()
                      ? ""
                      : "--dependency=afterok:<array job> --kill-on-invalid-dep=yes ";
              std::cout << "sbatch --parsable " << dep << merge_sh << "\n";
              if (!shards_to_submit.empty())
                std::cout << "sbatch --parsable --dependency=afterany:<array job> " << report_sh << "\n";
              std::cout << "dry run: scripts in " << dir << "/slurm; nothing submitted\n";
              return static_cast<int>(kExitOk);
            }
            std::string array_id, merge_id, report_id;
            if (!shards_to_submit.empty()) array_id = sbatch({array_sh}, "job array");
            try {
              if (array_id.empty()) {
                merge_id = sbatch({merge_sh}, "merge job");
              } else {
                merge_id =
                    sbatch({"--dependency=afterok:" + array_id, "--kill-on-invalid-dep=yes", merge_sh},
                           "merge job");
                report_id = sbatch({"--dependency=afterany:" + array_id, report_sh}, "report job");
              }
            } catch (const SweepError&) {
              // Never leave half a submission queued.
              for (const std::string& id : {array_id, merge_id})
                if (!id.empty()) run_captured({"scancel", id});
              throw;
            }
            if (!array_id.empty()) record.jobs.push_back({"array", array_id, shards_to_submit});
            record.jobs.push_back({"merge", merge_id, {}});
            if (!report_id.empty()) record.jobs.push_back({"report", report_id, {}});
            write_submission(dir, record);
            if (o->quiet) {
              std::cout << (array_id.empty() ? merge_id : array_id) << "\n";
            } else {
              if (!array_id.empty())
                std::cout << "submitted shards " << array_ranges(shards_to_submit) << " of "
                          << record.shards << " as job array " << array_id << "; merge job " << merge_id
                          << " runs after all succeed, report job " << report_id << " after all end\n";
              else std::cout << "all shards done; submitted the merge job " << merge_id << "\n";
              std::cout << "watch: rendezvous sweep-status " << dir << "\n";
            }
            return static_cast<int>(kExitOk);
          }};
}

Subcommand add_sweep_status_command(CLI::App& parent) {
  struct Options {
    std::string dir;
    bool wait = false;
    double poll = 10.0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app =
      parent.add_subcommand("sweep-status",
                            "done / running / failed shards of a sweep submitted with sweep-submit");
  app->add_option("dir", o->dir, "the sweep directory (sweep-submit --out)")->required();
  app->add_flag("--wait", o->wait, "wait until no job of the sweep is queued or running, then print");
  app->add_option("--poll", o->poll, "seconds between checks with --wait (default 10)");
  return {app, [o]() {
            if (!(o->poll > 0)) fail("--poll: expected seconds > 0");
            const std::string dir = absolute(o->dir);
            SweepView v = view_of(dir);
            while (o->wait && v.active()) {
              std::this_thread::sleep_for(std::chrono::duration<double>(o->poll));
              v = view_of(dir);
            }
            print_view(dir, v);
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace rendezvous::cli
