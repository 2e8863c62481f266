#pragma once

// A sweep as a Slurm job array (docs/sweep.md, "Slurm"): one array task per
// --shard K/N, a merge job under afterok and a failure report under afterany.
// This header holds the plan (resources from a measured cost per run), the batch
// scripts, the submission record and the state of each shard read from its
// journal and from squeue / sacct. Submitting runs sbatch; nothing here starts a
// run of the sweep except probe_cost.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rendezvous/sweep/sweep.hpp"

namespace rendezvous {

/// What a few runs of the sweep cost on this machine (probe_cost).
struct CostProbe {
  int runs = 0;             ///< runs measured
  double mean_run_s = 0.0;  ///< mean wall time of one run
  double max_run_s = 0.0;   ///< slowest run
  long peak_rss_mb = 0;     ///< peak resident set of this process after them (getrusage)
};

/// Runs `runs` runs of the sweep spread evenly over its run_ids (first, ..., last)
/// one by one on this thread, each as run_one does, and measures them.
CostProbe probe_cost(const SweepSpec& spec, int runs, bool reference_only);

/// sbatch resources of one shard.
struct ShardResources {
  int cpus = 1;      ///< --cpus-per-task (the shard's --threads)
  std::string time;  ///< --time, Slurm's [D-]HH:MM:SS
  std::string mem;   ///< --mem, e.g. "256M"
};

/// From a probe: time = 2 x max_run_s x ceil(runs_per_shard / cpus) + 60 s, in whole
/// minutes, at least 5 min; mem = 2 x peak RSS + 32 MB per CPU beyond the first, in
/// multiples of 64 MB, at least 256 MB (docs/sweep.md says why).
ShardResources estimate_resources(const CostProbe& probe, long runs_per_shard, int cpus);
/// Default --shards: about one hour of estimated work per shard (mean_run_s x runs /
/// cpus), at least 1, at most min(runs, 1000) (Slurm's default MaxArraySize is 1001).
int default_shard_count(const CostProbe& probe, long runs, int cpus);
/// Runs of shard K of N of a sweep of `runs` runs (run_id % N == K - 1).
long runs_in_shard(long runs, int index, int count);
/// Formats seconds as Slurm's time limit, whole minutes rounded up: "1:05:00", "2-00:00:00".
std::string slurm_time(double seconds);

/// Everything the batch scripts say.
struct SlurmPlan {
  std::string exe;                     ///< absolute path of the rendezvous executable
  std::string dir;                     ///< absolute sweep directory (--out)
  std::vector<std::string> overrides;  ///< the sweep's --set list
  int shards = 1;
  std::vector<int> array;  ///< shards this submission runs (1-based)
  std::string job_name, partition, account;
  ShardResources resources;
  bool reference_only = false;
  bool plot = true;  ///< the merge job plots (rendezvous sweep-merge without --no-plots)
};

/// DIR/slurm/scenario.yaml: the frozen copy of the scenario every shard runs.
std::string slurm_scenario_path(const std::string& dir);
/// DIR/shards/K: the --out of shard K. The same layout serves every executor of the
/// shards (the Slurm array here, a dask.distributed Client from Python: docs/python.md).
std::string shard_dir(const std::string& dir, int index);
/// shard_dir(dir, 1) ... shard_dir(dir, count): the inputs of the merge into DIR.
std::vector<std::string> shard_dirs(const std::string& dir, int count);
/// "1-4" or "3,5,7-9" for --array.
std::string array_ranges(const std::vector<int>& shards);
/// Single-quotes a word for /bin/sh.
std::string shell_quote(const std::string& word);
/// A value for an #SBATCH line as sbatch reads it back: as is when it has no
/// blank, quote, backslash or #, else in double quotes with " and \ escaped.
/// A line break cannot be written: SweepError naming `what` (the option).
std::string sbatch_quote(const std::string& value, const std::string& what);

/// The three batch scripts (bash): the array of shards, the merge (sweep-merge DIR
/// DIR/shards/1 ... N), the report (sweep-status DIR > DIR/slurm/report.txt).
std::string array_script(const SlurmPlan& plan);
std::string merge_script(const SlurmPlan& plan);
std::string report_script(const SlurmPlan& plan);

/// DIR/slurm/submission.txt: a header `rendezvous-slurm-sweep v1 fingerprint <hex>
/// shards N runs M`, then per sbatch call `array <jobid> <ranges>`, `merge <jobid>`
/// or `report <jobid>`.
struct SubmissionRecord {
  std::string fingerprint;
  int shards = 0;
  long runs = 0;
  struct Job {
    std::string kind;  ///< array, merge, report
    std::string job_id;
    std::vector<int> shards;  ///< array only
  };
  std::vector<Job> jobs;
  /// The array job that last ran shard K, or "" if none did.
  std::string array_job_of(int shard) const;
};
std::string submission_path(const std::string& dir);
/// Throws SweepError when the file is missing or malformed.
SubmissionRecord read_submission(const std::string& dir);
void write_submission(const std::string& dir, const SubmissionRecord& record);

/// One shard as its journal and the scheduler see it.
struct ShardState {
  int index = 0;
  long runs = 0;  ///< runs of this shard
  long done = 0;  ///< journaled runs (0 without a journal)
  bool complete() const { return done == runs; }
  std::string job;          ///< "<array>_<K>" of the last submission, "" if never submitted
  std::string slurm_state;  ///< PENDING, RUNNING, FAILED, ... ("" if the scheduler does not know)
  std::string exit_code;    ///< sacct's ExitCode, when known
  /// done, pending, running, failed, not submitted (see docs/sweep.md)
  std::string state() const;
};

/// Journal view of every shard (no scheduler): done runs of DIR/shards/K/journal.txt.
/// A journal of another sweep or shard is an error (SweepError).
std::vector<ShardState> read_shard_states(const std::string& dir, const SubmissionRecord& record);

/// Parses `squeue -h -r -t all -o %i|%T` and `sacct -n -P -X -o JobID,State,ExitCode`
/// lines ("12_3|FAILED|1:0") into job -> {state, exit code}. Lines of other shapes
/// are ignored.
std::map<std::string, std::pair<std::string, std::string>> parse_job_states(const std::string& text);

/// True for the states in which a job may still run (PENDING, RUNNING, CONFIGURING,
/// COMPLETING, REQUEUED, RESIZING, SUSPENDED, ...).
bool slurm_state_active(const std::string& state);

}  // namespace rendezvous
