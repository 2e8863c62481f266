#include "rendezvous/control/frozen_adaptation_law.hpp"

namespace rendezvous {

FrozenAdaptationLaw::FrozenAdaptationLaw(std::shared_ptr<const RobotStructure> structure,
                                         ControllerGains gains, IsolatedPolicy policy)
    : ControlLaw(structure), controller_(std::move(structure), gains, policy) {}

ControllerOutput FrozenAdaptationLaw::do_compute(
    const Eigen::Ref<const Eigen::VectorXd>& own_state, std::span<const NeighbourMeasurement> neighbours,
    const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const {
  ControllerOutput out = controller_.compute(own_state, neighbours, theta_hat);
  out.theta_hat_dot.setZero();  // adaptation off: theta_hat(t) = theta_hat(0)
  return out;
}

}  // namespace rendezvous
