#pragma once

#include <string>
#include <vector>

#include "rendezvous/sim/run_result.hpp"
#include "rendezvous_deploy/config.hpp"

namespace rendezvous::deploy {

/// A relocation the launcher sent, on the launcher's clock.
struct SentRelocation {
  double time = 0.0;  ///< seconds since `fleet up` started, when the simulator acknowledged it
  std::string robot;
  /// When sending began (before the relocation's participant was discovered); the
  /// simulator applied it between `started` and `time`. Negative: the same as `time`.
  double started = -1.0;
};

/// A fleet run as the library's RunResult: one TeamSample per row of
/// <log_dir>/bearing_service.csv (20 Hz), t in seconds since `wall_start` (the
/// launcher's start, wall clock). Robots: q = head point from the service's log;
/// with the simulator's log, the Burger's state x = [x_o, y_o, phi, v, omega] of
/// its last row at or before the sample and qd from it (UnicycleModel::qd),
/// otherwise qd by finite difference of the head points. What the fleet does not
/// log (tau, u, theta_hat, the Lyapunov terms) is left empty or NaN. Throws
/// InvalidArgument when the service log is missing or has no rows.
RunResult read_fleet_run(const FleetConfig& config, double wall_start,
                         const std::vector<SentRelocation>& events);

/// Writes summary.json, timeseries.csv and robots.csv into config.log_dir with the
/// library's writer (docs/file-formats.md), so `rendezvous plot` reads a fleet run;
/// summary.json says "source": "rendezvous-fleet" and null for what is not measured.
void write_fleet_run(const FleetConfig& config, const RunResult& run);

/// The final line of `fleet up`: whether and when rendezvous (23) was reached.
std::string describe_fleet_outcome(const RunSummary& summary);

}  // namespace rendezvous::deploy
