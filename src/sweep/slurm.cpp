#include "rendezvous/sweep/slurm.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& what) { throw SweepError(what); }

const char* const kSubmissionMagic = "rendezvous-slurm-sweep v1";

/// One #SBATCH line, its value quoted (sbatch_quote).
std::string sbatch_line(const std::string& option, const std::string& value) {
  return "#SBATCH " + option + "=" + sbatch_quote(value, option) + "\n";
}

/// The #SBATCH lines every job of the sweep shares.
std::string common_header(const SlurmPlan& p, const std::string& name, const std::string& time,
                          const std::string& log) {
  std::string s = "#!/bin/bash\n";
  s += sbatch_line("--job-name", name);
  if (!p.partition.empty()) s += sbatch_line("--partition", p.partition);
  if (!p.account.empty()) s += sbatch_line("--account", p.account);
  s += sbatch_line("--time", time);
  s += sbatch_line("--mem", p.resources.mem);
  // In --output, % starts one of Slurm's replacement symbols (%a, %A, %j); %% is a %.
  std::string dir;
  for (char c : p.dir) dir += c == '%' ? std::string("%%") : std::string(1, c);
  s += sbatch_line("--output", dir + "/slurm/logs/" + log);
  return s;
}

}  // namespace

CostProbe probe_cost(const SweepSpec& spec, int runs, bool reference_only) {
  CostProbe probe;
  const std::vector<RunSpec> all = expand_runs(spec);
  const long n = static_cast<long>(all.size());
  const int k = static_cast<int>(std::min<long>(std::max(runs, 0), n));
  double total = 0.0;
  for (int i = 0; i < k; ++i) {
    const long id =
        k == 1 ? 0 : static_cast<long>(std::llround(static_cast<double>(i) * (n - 1) / (k - 1)));
    const auto t0 = std::chrono::steady_clock::now();
    run_one(spec, all[static_cast<std::size_t>(id)],
            reference_only ? EngineKind::kReference : EngineKind::kAuto);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total += s;
    probe.max_run_s = std::max(probe.max_run_s, s);
  }
  probe.runs = k;
  probe.mean_run_s = k > 0 ? total / k : 0.0;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  probe.peak_rss_mb = (ru.ru_maxrss + 1023) / 1024;  // Linux: kilobytes
  return probe;
}

std::string slurm_time(double seconds) {
  const long minutes = static_cast<long>(std::ceil(std::max(0.0, seconds) / 60.0 - 1e-9));
  const long days = minutes / (24 * 60), h = (minutes / 60) % 24, m = minutes % 60;
  char buf[64];
  if (days > 0) std::snprintf(buf, sizeof buf, "%ld-%02ld:%02ld:00", days, h, m);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld:00", h, m);
  return buf;
}

ShardResources estimate_resources(const CostProbe& probe, long runs_per_shard, int cpus) {
  ShardResources r;
  r.cpus = std::max(1, cpus);
  const long rounds = (std::max(0L, runs_per_shard) + r.cpus - 1) / r.cpus;
  r.time = slurm_time(std::max(300.0, 2.0 * probe.max_run_s * static_cast<double>(rounds) + 60.0));
  long mb = 2 * probe.peak_rss_mb + 32L * (r.cpus - 1);
  mb = std::max(256L, (mb + 63) / 64 * 64);
  r.mem = std::to_string(mb) + "M";
  return r;
}

int default_shard_count(const CostProbe& probe, long runs, int cpus) {
  const double work = probe.mean_run_s * static_cast<double>(runs) / std::max(1, cpus);
  const long want = static_cast<long>(std::ceil(work / 3600.0));
  return static_cast<int>(std::clamp<long>(want, 1, std::max(1L, std::min(runs, 1000L))));
}

long runs_in_shard(long runs, int index, int count) {
  const long first = index - 1;
  return first >= runs ? 0 : (runs - first + count - 1) / count;
}

std::string slurm_scenario_path(const std::string& dir) { return dir + "/slurm/scenario.yaml"; }
std::string shard_dir(const std::string& dir, int index) {
  return dir + "/shards/" + std::to_string(index);
}
std::vector<std::string> shard_dirs(const std::string& dir, int count) {
  std::vector<std::string> out;
  for (int k = 1; k <= count; ++k) out.push_back(shard_dir(dir, k));
  return out;
}
std::string submission_path(const std::string& dir) { return dir + "/slurm/submission.txt"; }

std::string array_ranges(const std::vector<int>& shards) {
  std::vector<int> s = shards;
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    while (j + 1 < s.size() && s[j + 1] == s[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(s[i]);
    if (j > i) out += '-' + std::to_string(s[j]);
    i = j + 1;
  }
  return out;
}

std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string sbatch_quote(const std::string& value, const std::string& what) {
  if (value.find_first_of("\n\r") != std::string::npos)
    fail(what + ": a line break cannot go in an #SBATCH line");
  // sbatch's #SBATCH parser: quotes group words, a backslash escapes the next
  // character (in quotes too), an unquoted # starts a comment.
  if (!value.empty() && value.find_first_of(" \t\"'\\#") == std::string::npos) return value;
  std::string out = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string array_script(const SlurmPlan& p) {
  std::string s = common_header(p, p.job_name, p.resources.time, "shard-%a-%A.out");
  s += "#SBATCH --array=" + array_ranges(p.array) + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(p.resources.cpus) + "\n";
  s += "# Written by rendezvous sweep-submit (docs/sweep.md): array task K runs shard K of " +
       std::to_string(p.shards) + "\n# into " + p.dir +
       "/shards/K, continuing its journal if an earlier attempt left one.\n";
  s += "set -eu\nexec " + shell_quote(p.exe) + " sweep " + shell_quote(slurm_scenario_path(p.dir));
  for (const std::string& o : p.overrides) s += " --set " + shell_quote(o);
  s += " --shard \"${SLURM_ARRAY_TASK_ID}/" + std::to_string(p.shards) + "\"";
  s += " --out " + shell_quote(p.dir + "/shards") + "/\"${SLURM_ARRAY_TASK_ID}\"";
  s += " --threads \"${SLURM_CPUS_PER_TASK:-" + std::to_string(p.resources.cpus) + "}\"";
  s += " --resume --no-plots -q";
  if (p.reference_only) s += " --reference";
  return s + "\n";
}

std::string merge_script(const SlurmPlan& p) {
  std::string s = common_header(p, p.job_name + "-merge", "0:15:00", "merge-%j.out");
  s += "# Written by rendezvous sweep-submit (docs/sweep.md): merges the " + std::to_string(p.shards) +
       " shards into " + p.dir + " once all succeeded (afterok).\n";
  s += "set -eu\nexec " + shell_quote(p.exe) + " sweep-merge " + shell_quote(p.dir);
  for (const std::string& d : shard_dirs(p.dir, p.shards)) s += " " + shell_quote(d);
  s += p.plot ? " -q" : " --no-plots -q";
  return s + "\n";
}

std::string report_script(const SlurmPlan& p) {
  std::string s = common_header(p, p.job_name + "-report", "0:05:00", "report-%j.out");
  s += "# Written by rendezvous sweep-submit (docs/sweep.md): after every shard ended\n"
       "# (afterany), the state of each shard, failed ones with their last log line.\n";
  s += "set -eu\n" + shell_quote(p.exe) + " sweep-status " + shell_quote(p.dir) + " > " +
       shell_quote(p.dir + "/slurm/report.txt") + "\ncat " + shell_quote(p.dir + "/slurm/report.txt") +
       "\n";
  return s;
}

std::string SubmissionRecord::array_job_of(int shard) const {
  for (auto it = jobs.rbegin(); it != jobs.rend(); ++it) {
    if (it->kind == "array" &&
        std::find(it->shards.begin(), it->shards.end(), shard) != it->shards.end())
      return it->job_id;
  }
  return "";
}

SubmissionRecord read_submission(const std::string& dir) {
  const std::string path = submission_path(dir);
  std::ifstream in(path);
  if (!in) fail(dir + ": no submitted sweep (" + path + " missing)");
  SubmissionRecord r;
  std::string line, m1, m2, w1, w2, w3;
  std::getline(in, line);
  std::istringstream head(line);
  head >> m1 >> m2 >> w1 >> r.fingerprint >> w2 >> r.shards >> w3 >> r.runs;
  if (!head || m1 + " " + m2 != kSubmissionMagic || w1 != "fingerprint" || w2 != "shards" ||
      w3 != "runs" || r.shards < 1)
    fail(path + ": not a rendezvous Slurm submission record");
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    SubmissionRecord::Job job;
    std::string ranges;
    if (!(ls >> job.kind >> job.job_id)) continue;
    if (job.kind == "array") {
      ls >> ranges;
      std::istringstream rs(ranges);
      std::string part;
      while (std::getline(rs, part, ',')) {
        const auto dash = part.find('-');
        try {
          const int a = std::stoi(part.substr(0, dash));
          const int b = dash == std::string::npos ? a : std::stoi(part.substr(dash + 1));
          for (int k = a; k <= b; ++k) job.shards.push_back(k);
        } catch (const std::exception&) {
          fail(path + ": bad shard list '" + ranges + "'");
        }
      }
    } else if (job.kind != "merge" && job.kind != "report") {
      fail(path + ": unknown line '" + line + "'");
    }
    r.jobs.push_back(std::move(job));
  }
  return r;
}

void write_submission(const std::string& dir, const SubmissionRecord& r) {
  std::string text = std::string(kSubmissionMagic) + " fingerprint " + r.fingerprint + " shards " +
                     std::to_string(r.shards) + " runs " + std::to_string(r.runs) + "\n";
  for (const SubmissionRecord::Job& j : r.jobs) {
    text += j.kind + " " + j.job_id;
    if (j.kind == "array") text += " " + array_ranges(j.shards);
    text += "\n";
  }
  const std::string path = submission_path(dir), tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out) fail(tmp + ": cannot write");
  }
  fs::rename(tmp, path);
}

std::string ShardState::state() const {
  if (complete()) return "done";
  if (slurm_state_active(slurm_state))
    return slurm_state == "PENDING" || slurm_state == "REQUEUED" ? "pending" : "running";
  if (job.empty()) return "not submitted";
  return "failed";
}

std::vector<ShardState> read_shard_states(const std::string& dir, const SubmissionRecord& record) {
  std::vector<ShardState> out;
  for (int k = 1; k <= record.shards; ++k) {
    ShardState s;
    s.index = k;
    s.runs = runs_in_shard(record.runs, k, record.shards);
    s.job = record.array_job_of(k);
    if (!s.job.empty()) s.job += "_" + std::to_string(k);
    const std::string d = shard_dir(dir, k);
    if (fs::exists(d + "/journal.txt")) {
      std::ifstream in(d + "/journal.txt");
      std::string head;
      std::getline(in, head);
      const std::string want = "fingerprint " + record.fingerprint + " shard " + std::to_string(k) +
                               "/" + std::to_string(record.shards) + " ";
      if (head.find(want) == std::string::npos)
        fail(d + "/journal.txt: belongs to another sweep or shard (expected " + want + "...)");
      // The rows themselves, as a resume or a merge would keep them.
      s.done = static_cast<long>(read_sweep_rows(d, nullptr).size());
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::map<std::string, std::pair<std::string, std::string>> parse_job_states(const std::string& text) {
  std::map<std::string, std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    std::string field;
    while (std::getline(ls, field, '|')) f.push_back(field);
    if (f.size() < 2 || f[0].empty() || f[1].empty()) continue;
    if (f[0].find_first_not_of("0123456789_") != std::string::npos) continue;  // 12_[3-4], 12.batch
    std::string state = f[1].substr(0, f[1].find(' '));                        // "CANCELLED by 0"
    out[f[0]] = {state, f.size() > 2 ? f[2] : ""};
  }
  return out;
}

bool slurm_state_active(const std::string& s) {
  static const char* const kActive[] = {"PENDING",      "RUNNING",     "CONFIGURING",  "COMPLETING",
                                        "REQUEUED",     "REQUEUE_FED", "REQUEUE_HOLD", "RESIZING",
                                        "SUSPENDED",    "SIGNALING",   "STAGE_OUT",    "STOPPED",
                                        "RESV_DEL_HOLD"};
  return std::find(std::begin(kActive), std::end(kActive), s) != std::end(kActive);
}

}  // namespace rendezvous
