#pragma once

// Progress of a long step on stderr, one reporter for every command (docs/cli.md):
// - stderr a terminal: one line redrawn in place, at most 10 times a second, with
//   the percentage, the rate and the ETA;
// - stderr not a terminal (a batch job's log): one such line every few seconds
//   (RENDEZVOUS_PROGRESS_INTERVAL_S, default 5; 0 logs every update) and a last
//   one when done;
// - quiet: nothing.
// The rate and the ETA are measured from the first update on (so start-up, or runs
// finished before a --resume, do not count) and are shown only once a second of
// work has been measured: no ETA extrapolated from the first instant.

#include <chrono>
#include <string>

namespace rendezvous::cli {

class ProgressReporter {
 public:
  /// What `done` and `total` count: simulated seconds of one run, or runs.
  enum class Unit { kSimulatedSeconds, kRuns };

  /// `label` starts every line, e.g. "rendezvous run: simulating".
  ProgressReporter(std::string label, Unit unit, bool quiet);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// done of total so far; cheap when nothing is due. Not thread-safe: callers
  /// serialise (the sweep calls it under its writer lock).
  void update(double done, double total);
  /// Ends the display: clears the terminal line, or writes the last log line.
  /// Called by the destructor too; idempotent.
  void finish();

  /// The line for a state, without "\r" or "\n" (for tests and both modes):
  /// "<label>  41%  t = 24.60 / 60.00 s  123 sim s/s  ETA 0m01s" or
  /// "<label>  41%  1234/3000 runs  12.3 runs/s  ETA 2m10s" ("ETA --" until measured).
  std::string line(double done, double total, double elapsed_s) const;

  /// Seconds between log lines when stderr is not a terminal.
  static double log_interval_s();

 private:
  using Clock = std::chrono::steady_clock;
  double since_start(Clock::time_point t) const;

  std::string label_;
  Unit unit_;
  bool enabled_;
  bool tty_;
  double interval_s_;
  bool started_ = false;
  bool drawn_ = false;         ///< a terminal line is on screen
  long logged_ = 0;            ///< log lines written
  double logged_done_ = -1.0;  ///< `done` of the last log line
  bool finished_ = false;
  Clock::time_point start_{}, last_{};
  double start_done_ = 0.0;
  double done_ = 0.0, total_ = 0.0;
};

/// "2m10s", "1h05m", "0m03s".
std::string clock_text(double seconds);

}  // namespace rendezvous::cli
