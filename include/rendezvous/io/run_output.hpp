#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/run_result.hpp"

namespace rendezvous {

/// The output directory cannot be created or written. One line naming the path
/// and the operating system's reason.
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& what) : std::runtime_error(what) {}
};

struct WriteOptions {
  /// Write the measured wall time into summary.json; false writes null, so two
  /// identical runs give byte-identical files.
  bool timing = true;
  /// Keys set in summary.json after summary_to_json (added, or replacing its value):
  /// a run that did not come from the simulator (a fleet run) sets what it did not
  /// measure to null and says where it came from.
  nlohmann::ordered_json summary_overrides = nlohmann::ordered_json::object();
  /// Write scenario.yaml. False for a run that has no scenario (a fleet run).
  bool scenario_file = true;
  /// Replace a non-empty `dir` that is not an earlier run's output (OutputFolder).
  bool force = false;
  /// More than 1: scenario.yaml's text and robots.csv are made on a second thread beside
  /// summary.json and timeseries.csv (the same bytes; summary.json is still the first
  /// file written and the last).
  int threads = 1;
};

/// Writes timeseries.csv, robots.csv, scenario.yaml and summary.json as
/// docs/file-formats.md specifies, replacing `dir` as a whole (OutputFolder: the
/// files are written beside it and swapped in when all are complete). Throws
/// OutputError; `dir` then still holds its earlier content.
void write_run_output(const std::string& dir, const Scenario& scenario, const RunResult& result,
                      const WriteOptions& options = {});

/// Writes the same files into the existing folder `dir` (OutputFolder::staging()),
/// summary.json first with "complete": false and last with true. Throws OutputError.
void write_run_files(const std::string& dir, const Scenario& scenario, const RunResult& result,
                     const WriteOptions& options = {});

/// The content of summary.json (with "complete": true).
nlohmann::ordered_json summary_to_json(const Scenario& scenario, const RunSummary& summary, bool timing);

/// Column names of timeseries.csv and robots.csv for this scenario's team.
std::vector<std::string> timeseries_columns();
std::vector<std::string> robots_columns(const SimulationSetup& setup);

}  // namespace rendezvous
