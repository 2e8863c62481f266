#pragma once

// The files of a sweep folder (docs/sweep.md): runs.csv, one row per finished run,
// and journal.txt, the runs whose row is complete. `--resume` and `sweep merge` read
// them back; these readers take whatever is on disk (torn, edited or foreign files)
// and either return the complete rows or throw SweepError.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "rendezvous/error.hpp"

namespace rendezvous {

/// A sweep file or option is invalid; the message names the key or option.
class SweepError : public InvalidArgument {
 public:
  explicit SweepError(const std::string& what) : InvalidArgument(what) {}
};

/// --shard K/N: this process runs the runs with run_id % N == K - 1.
struct Shard {
  int index = 1;  ///< K, 1-based
  int count = 1;  ///< N
  bool contains(long run_id) const { return run_id % count == index - 1; }
};
/// Parses "K/N" with 1 <= K <= N. Throws SweepError ("--shard: ...").
Shard parse_shard(const std::string& text);

/// One CSV row: what a run measured.
struct RunRow {
  long run_id = 0;
  int point = 0;
  int replicate = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> values;
  std::string status;    ///< ok, diverged, coincidence, error
  bool success = false;  ///< status ok and Delta = 1 at the end
  bool rendezvous_reached = false;
  std::optional<double> rendezvous_time;
  double final_spread = 0.0;
  double final_total_distance = 0.0;
  double peak_head_speed = 0.0;     ///< max over robots of max |qd|
  double peak_linear_speed = 0.0;   ///< max |v|
  double peak_angular_speed = 0.0;  ///< max |omega|
  double max_theta_hat_norm = 0.0;
  /// RunSummary::control_effort (sum over robots of the integral of |tau_i|^2); empty
  /// for a velocity-commanding law.
  std::optional<double> control_effort;
  bool sensing_disconnected = false;
  // Bodies and the safety filter (docs/bodies.md, docs/safety.md), from RunSummary.
  long collisions = 0;                         ///< contact onsets over all pairs
  std::optional<double> first_collision_time;  ///< empty: no collision
  double contact_time = 0.0;                   ///< time with some pair in contact [s]
  std::optional<double> min_clearance;  ///< smallest gap between two bodies [m]; empty with one robot
  long safety_interventions = 0;        ///< filtered commands the filter changed
  long safety_infeasible = 0;           ///< of those, with no command meeting every constraint
  double end_time = 0.0;
  double wall_time = 0.0;
  std::string overrides;  ///< run_overrides() joined with ';'
};

std::string csv_header(const std::vector<std::string>& grid_keys);
std::string csv_row(const RunRow& row);
/// Parses a data line of runs.csv. Throws SweepError on a malformed line.
RunRow parse_csv_row(const std::string& line, std::size_t num_keys);

/// journal.txt's first line starts with this.
inline constexpr const char* kJournalMagic = "rendezvous-sweep-journal v1";

/// What journal.txt says: the sweep it belongs to and the runs whose rows are complete.
struct SweepJournal {
  std::string fingerprint;
  Shard shard;
  long runs = 0;
  std::set<long> done;
};

/// Reads journal.txt. Throws SweepError on a missing file or a foreign header; a
/// malformed "done" line (torn by a kill) is skipped.
SweepJournal read_journal(const std::filesystem::path& path);

/// Rows of runs.csv whose run_id is in `done` (first occurrence); torn or
/// unjournaled lines are dropped. `header`, when given, receives the first line.
std::vector<RunRow> journaled_rows(const std::filesystem::path& csv, const std::set<long>& done,
                                   std::size_t num_keys, std::string* header);

/// Reads the journaled rows of one sweep directory.
std::vector<RunRow> read_sweep_rows(const std::string& dir, std::vector<std::string>* grid_keys);

}  // namespace rendezvous
