#pragma once

#include <span>
#include <string>
#include <vector>

#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous::fast {

/// Whether a SimulationSetup is in the subset the optimised engine handles, and if
/// not, why (one line naming the first unsupported feature).
struct Support {
  bool supported = false;
  std::string reason;
};

/// The optimised counterpart of rendezvous::Simulator for one SimulationSetup.
///
/// Supported subset: every robot a UnicycleModel, or every robot a PointMassModel of
/// one dimension, gravity and parameter layout (per-robot parameters and gains may
/// differ); continuous controller timing; RK4; delta > 0; relocation events. Anything
/// else (sampled control, Dormand-Prince, delta = 0 policies, realism, mixed or other models)
/// is refused by the constructor; simulate() falls back to the reference Simulator.
///
/// The collision report (docs/bodies.md) comes from the reference's CollisionMonitor,
/// shown every team's state after every step (the engine then steps one step at a
/// time); bodies.collision: contact is refused (only the reference applies contact forces).
/// The summary carries the reference's fields except the Lyapunov ones
/// (lyapunov_nonincreasing, lyapunov_max_increase stay at their defaults); nothing
/// is recorded (OutputSettings::record is ignored; the output rate still clips steps).
class FastSimulator {
 public:
  static Support supports(const SimulationSetup& setup);
  /// Validates and converts; throws InvalidArgument when unsupported.
  explicit FastSimulator(const SimulationSetup& setup, FastOptions options = {});

  RunSummary run() const;
  /// The final physical state and theta_hat of every robot: [x_i; theta_hat_i] per robot.
  struct Result {
    RunSummary summary;
    std::vector<std::vector<double>> final_state;
  };
  Result run_with_state() const;

  const FastProblem& problem() const { return problem_; }

 private:
  FastProblem problem_;
  FastOptions options_;
  SimulationSetup setup_;  ///< the bodies' footprints and models, for the collision report
};

/// Converts a supported setup (throws InvalidArgument otherwise).
FastProblem to_fast_problem(const SimulationSetup& setup);

/// The velocity path's sensor for realism.sensing sampled every `period` seconds (the
/// latency in whole periods: throws InvalidArgument as latency_in_samples does).
FastSensor to_fast_sensor(const SensingRealism& sensing, double period);

/// The fast engine when the setup is supported, else rendezvous::Simulator with
/// record = false. `used_fast` (optional) reports which.
RunSummary simulate(const SimulationSetup& setup, FastOptions options = {}, bool* used_fast = nullptr);

/// Why `p` cannot join a batch whose first run is `first` (run_batch's conditions
/// below), or empty when it can.
std::string batch_mismatch(const FastProblem& first, const FastProblem& p);

/// Appends `team`'s per-robot parameters, gains and initial values (one team of
/// `batch`'s shape) after `batch`'s, as run_batch packs runs into teams; events, the
/// team count and everything shared are the caller's.
void append_team(FastProblem& batch, const FastProblem& team);

/// Many runs of one team shape at once (a sweep): every setup must be supported and
/// share the model kind, graph, delta, step, duration, output rate, stop settings and
/// event times/robots (poses, parameters, gains and initial states may differ). Groups
/// of up to 64 runs are packed into one engine as disjoint teams (SIMD lanes then span
/// runs); the groups run in parallel on `threads` workers. The summaries are identical,
/// bit for bit, to running each setup alone.
std::vector<RunSummary> run_batch(std::span<const SimulationSetup> setups, FastOptions options = {});

}  // namespace rendezvous::fast
