#pragma once

#include <algorithm>
#include <cmath>

#include "rendezvous/sim/run_result.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous {

/// The step-by-step check of docs/simulator.md, "V of (7) non-increasing over steps
/// with every edge active and no switch": V of (7) is non-increasing while every edge
/// is active (the bearings are then the ideal ones (2)) and the law is continuous.
/// Fed one V per step by both engines' recording (Run::check_lyapunov in
/// src/sim/simulator.cpp, and src/sim/engine.cpp through TeamLyapunov), it writes
/// RunSummary::lyapunov_nonincreasing and lyapunov_max_increase.
class LyapunovTrend {
 public:
  /// Whether a run of `s` is checked at all: only with the continuous law on the force
  /// path and ideal sensing (a held input, Section V's velocity path or the sensor
  /// pipeline's measured bearings are not the law (4)-(5) of the ideal bearings).
  static bool applies(const SimulationSetup& s) {
    return s.controller.mode != ControllerTiming::kSampled &&
           s.realism.actuation.command != CommandPath::kVelocity && !s.realism.sensing.active();
  }
  /// V of (7) after a step whose state has every edge active: compared with the V of
  /// the step before when that step had every edge active too (then no edge switched
  /// between the two); an increase above 1e-9 max(1, |V before|) clears
  /// lyapunov_nonincreasing.
  void observe(double V, RunSummary& summary) {
    if (last_all_active_ && std::isfinite(last_V_)) {
      const double increase = V - last_V_;
      summary.lyapunov_max_increase = std::max(summary.lyapunov_max_increase, increase);
      if (increase > 1e-9 * std::max(1.0, std::abs(last_V_))) summary.lyapunov_nonincreasing = false;
    }
    last_V_ = V;
    last_all_active_ = true;
  }
  /// A step with an inactive edge, a held input, or a state changed by an event: the
  /// next observe() starts the chain afresh.
  void restart() { last_all_active_ = false; }

 private:
  double last_V_ = HUGE_VAL;  // +inf: no V yet
  bool last_all_active_ = false;
};

}  // namespace rendezvous
