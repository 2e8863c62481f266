#pragma once

#include <memory>
#include <span>
#include <string>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"
#include "rendezvous/control/control_law.hpp"

namespace rendezvous {

/// The paper's adaptive law (4)-(5)/(21) as a ControlLaw, named "adaptive": the
/// first implementation of the interface and the simulator's default law. It
/// evaluates AdaptiveRendezvousController, the one copy of the law.
class AdaptiveLaw final : public ControlLaw {
 public:
  AdaptiveLaw(std::shared_ptr<const RobotStructure> structure, ControllerGains gains,
              IsolatedPolicy policy = IsolatedPolicy::kDampToRest);

  const AdaptiveRendezvousController& controller() const { return controller_; }

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                              std::span<const NeighbourMeasurement> neighbours,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override {
    return controller_.compute(own_state, neighbours, theta_hat);
  }
  std::string do_name() const override { return "adaptive"; }
  bool do_returns_bearing_references() const override { return true; }
  const AdaptiveRendezvousController* do_adaptive_controller() const override { return &controller_; }

  AdaptiveRendezvousController controller_;
};

}  // namespace rendezvous
