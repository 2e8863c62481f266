#pragma once

#include <memory>
#include <span>
#include <string>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"
#include "rendezvous/control/control_law.hpp"

namespace rendezvous {

/// Baseline "adaptation off", named "frozen": law (4) with theta_hat_dot = 0, so
/// theta_hat stays at theta_hat(0) for the whole run (bit for bit):
///
///   tau = -k_c s + qd_r + Y(x; qdd_r, qd_r) theta_hat(0),   theta_hat_dot = 0
///
/// It is what (4) becomes with gamma -> 0: a certainty-equivalence feedforward
/// with whatever parameters the robot started with. It evaluates
/// AdaptiveRendezvousController (the one copy of (4)) and discards its rate.
class FrozenAdaptationLaw final : public ControlLaw {
 public:
  FrozenAdaptationLaw(std::shared_ptr<const RobotStructure> structure, ControllerGains gains,
                      IsolatedPolicy policy = IsolatedPolicy::kDampToRest);

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                              std::span<const NeighbourMeasurement> neighbours,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override;
  std::string do_name() const override { return "frozen"; }
  bool do_returns_bearing_references() const override { return true; }

  AdaptiveRendezvousController controller_;
};

}  // namespace rendezvous
