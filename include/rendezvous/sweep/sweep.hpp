#pragma once

// Monte Carlo sweeps over a base scenario (docs/sweep.md): seeds of the initial
// conditions (and, optionally, random connected graphs) times a grid of any
// numeric scenario keys. Runs go in parallel, each with its own deterministic
// seed; finished runs are appended to a CSV and a journal as they finish, so an
// interrupted sweep loses no finished run and resumes where it stopped.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rendezvous/error.hpp"
#include "rendezvous/sim/engine.hpp"
#include "rendezvous/sweep/sweep_files.hpp"

namespace rendezvous {

/// One swept key and its values (YAML scalars as written, e.g. "0.05").
struct SweepAxis {
  std::string key;  ///< an override path, e.g. realism.sensing.latency_s
  std::vector<std::string> values;
};

struct SweepSpec {
  std::string origin;           ///< the scenario file (for messages and the rerun hint)
  std::string base_text;        ///< the scenario YAML, sweep block included (parse_scenario ignores it)
  std::uint64_t base_seed = 0;  ///< the scenario's seed
  std::vector<std::string> overrides;  ///< --set applied to every run, before the grid values
  std::vector<SweepAxis> grid;         ///< empty: one grid point
  int seeds = 1;                       ///< replicates (seeds) per grid point, >= 1
  /// sweep.random_graph: every replicate draws its own random connected graph
  /// with this extra-edge probability (graph seed = run seed).
  std::optional<double> random_graph_extra_edge_probability;

  int num_points() const;
  long num_runs() const { return static_cast<long>(num_points()) * seeds; }
  /// Values of every axis at grid point `point` (row-major, the last axis fastest).
  std::vector<std::string> point_values(int point) const;
  /// A hash of everything that defines the runs (not the shard).
  std::uint64_t fingerprint() const;
  /// fingerprint() as the journals write it (lower-case hex).
  std::string fingerprint_hex() const;
};

/// Reads a scenario file with a `sweep:` block (docs/sweep.md); `overrides` apply
/// to the base scenario (and may set sweep.* keys too). Checks that the base
/// scenario and every grid value parse. Throws SweepError / ScenarioError.
SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& overrides = {});
SweepSpec parse_sweep_text(const std::string& text, const std::vector<std::string>& overrides,
                           const std::string& origin);

/// One run of the sweep.
struct RunSpec {
  long run_id = 0;
  int point = 0;
  int replicate = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> values;  ///< one per grid axis
  /// Everything to give `rendezvous run <scenario> --set ...` to redo this run alone.
  std::vector<std::string> run_overrides() const;
  std::vector<std::string> grid_keys;
  std::vector<std::string> fixed;  ///< the spec's overrides
  std::optional<double> random_graph;
};

/// The seed of replicate r: derived from the base seed and r only, so every grid
/// point sees the same initial conditions (common random numbers).
std::uint64_t replicate_seed(std::uint64_t base_seed, int replicate);

std::vector<RunSpec> expand_runs(const SweepSpec& spec, const Shard& shard = {});

/// Runs one sweep run (no time series kept) through rendezvous::run_simulations:
/// with EngineKind::kAuto on the optimised engine when the run's scenario is in its
/// subset (rendezvous::optimised_refusal), else on the reference Simulator. The two
/// agree within the tests' 1e-9 (tests/fast, tests/sweep); the row does not say
/// which ran.
RunRow run_one(const SweepSpec& spec, const RunSpec& run, EngineKind engine = EngineKind::kAuto);

/// Runs handed to one sweep worker at a time. A chunk the optimised engine runs
/// whole goes through it as one batch (several teams per core hide the latency of
/// one team's chain) and its rows are journaled together when the batch ends; a chunk
/// with any run the optimised engine cannot take runs one by one, each journaled as
/// it finishes (docs/sweep.md, journaling).
inline constexpr std::size_t kSweepChunk = 32;

/// run_one for consecutive runs, as one rendezvous::run_simulations call: the runs in
/// the optimised engine's subset are batched by team shape (fast::run_batch, whose
/// results are bit-identical to running each alone), the others run one by one on
/// the reference. A run's wall_time is its own parse time plus the call's time
/// divided by the number of runs. Each scenario is parsed once. `engine_note`
/// (optional) receives the first fallback line (run_simulations). `on_row`, when
/// given, gets each row as soon as it is known: after the batch when every run of the
/// chunk is in the optimised engine's subset, else as each run finishes (they then
/// run one by one, and once `stop` is set no further run of the chunk starts: the
/// rows returned are those that ran).
std::vector<RunRow> run_chunk(const SweepSpec& spec, std::span<const RunSpec> runs,
                              EngineKind engine = EngineKind::kAuto, std::string* engine_note = nullptr,
                              const std::function<void(const RunRow&)>& on_row = {},
                              const std::atomic<bool>* stop = nullptr);

/// Per grid point.
struct PointSummary {
  int point = 0;
  std::vector<std::string> values;
  int runs = 0;
  int successes = 0;
  int diverged = 0;
  int disconnected = 0;
  double success_rate = 0.0;
  std::optional<double> median_time, p90_time;  ///< over successful runs
  double median_final_spread = 0.0;
  double max_peak_linear_speed = 0.0;
  double max_peak_angular_speed = 0.0;
  double median_final_total_distance = 0.0;
  double median_peak_head_speed = 0.0;          ///< median over runs of the run's max |qd|
  std::optional<double> median_control_effort;  ///< over the runs that have one
};

/// Percentile p in [0, 100] by linear interpolation between order statistics
/// (NumPy's default). Empty input: nullopt.
std::optional<double> percentile(std::vector<double> v, double p);

std::vector<PointSummary> summarize(const std::vector<std::string>& grid_keys,
                                    const std::vector<RunRow>& rows);
std::string summary_csv(const std::vector<std::string>& grid_keys,
                        const std::vector<PointSummary>& points);
/// A fixed-width table for the terminal / docs (Markdown). The peak v and omega
/// columns only with `peak_v_omega` (a team with unicycles: other models have no
/// v or omega, and their peaks are 0).
std::string summary_table(const std::vector<std::string>& grid_keys,
                          const std::vector<PointSummary>& points, bool peak_v_omega = true);

struct SweepOptions {
  std::string out_dir;
  Shard shard;
  int threads = 0;      ///< 0: all cores
  bool resume = false;  ///< continue an interrupted sweep in out_dir
  bool force = false;   ///< replace a non-empty out_dir that is not an earlier sweep's output
  long max_runs = -1;   ///< stop after this many new runs (tests; -1 = all)
  EngineKind engine = EngineKind::kAuto;  ///< which engine runs the runs (see run_one)
  /// Called once (under the writer lock), the first time a run falls back from the
  /// optimised engine under kAuto, with the one-line reason (SweepOutcome::engine_note).
  std::function<void(const std::string& note)> engine_note;
  const std::atomic<bool>* stop = nullptr;  ///< set (e.g. by SIGINT): take no new runs
  /// Called after each finished run (under the writer lock) with done / total.
  std::function<void(long done, long total)> progress;
};

struct SweepOutcome {
  long total = 0;    ///< runs of this shard
  long done = 0;     ///< finished, including those from before a resume
  long resumed = 0;  ///< finished runs found in out_dir on --resume
  long ran = 0;      ///< runs executed by this call
  bool complete = false;
  bool interrupted = false;
  double wall_time_s = 0.0;
  std::vector<PointSummary> summary;
  std::string engine_note;  ///< the first fallback line of a run (empty: none fell back)
  /// Where the runs are: out_dir, or while a sweep that replaces out_dir is
  /// unfinished, its staging folder beside it (which --resume continues).
  std::string saved_in;
};

/// Runs (or resumes) the sweep into options.out_dir: runs.csv, journal.txt and,
/// when complete, summary.csv. Throws SweepError on a bad out_dir or a journal
/// from another sweep.
SweepOutcome run_sweep(const SweepSpec& spec, const SweepOptions& options);

/// Combines the out_dirs of the shards of one sweep into out_dir (runs.csv and
/// summary.csv). Throws SweepError when the inputs belong to different sweeps,
/// overlap, or (unless allow_incomplete) miss runs.
SweepOutcome merge_sweeps(const std::vector<std::string>& inputs, const std::string& out_dir,
                          bool allow_incomplete = false);

}  // namespace rendezvous
