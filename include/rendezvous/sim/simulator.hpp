#pragma once

#include <functional>

#include "rendezvous/sim/run_result.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous {

/// Integrates the closed loop of every robot's true dynamics and every robot's
/// theta_hat under law (4)-(5) (see docs/simulator.md). Immutable; run() is const
/// and deterministic: the same setup gives bit-identical results.
class Simulator {
 public:
  /// Validates the setup (throws InvalidArgument naming the bad field).
  explicit Simulator(SimulationSetup setup);

  const SimulationSetup& setup() const { return setup_; }

  /// Called now and then with the current simulated time (for progress bars).
  using Progress = std::function<void(double t, double duration)>;

  /// Called with each recorded sample as soon as it is made (a live view of the run).
  using SampleObserver = std::function<void(const TeamSample&)>;
  RunResult run(const Progress& progress = {}, const SampleObserver& on_sample = {}) const;

 private:
  SimulationSetup setup_;
  SimulationSetup plant_setup_;  ///< setup_ with the true (mismatched) plant models
};

}  // namespace rendezvous
