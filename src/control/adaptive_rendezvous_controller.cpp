#include "rendezvous/control/adaptive_rendezvous_controller.hpp"

#include <cmath>

#include "adaptive_force.hpp"
#include "rendezvous/control/bearing_references.hpp"
#include "rendezvous/error.hpp"

namespace rendezvous {

AdaptiveRendezvousController::AdaptiveRendezvousController(
    std::shared_ptr<const RobotStructure> structure, ControllerGains gains, IsolatedPolicy policy)
    : structure_(std::move(structure)), gains_(gains), policy_(policy) {
  require(structure_ != nullptr, "AdaptiveRendezvousController: robot structure is null");
  require(std::isfinite(gains_.k_c) && gains_.k_c > 0.0,
          "AdaptiveRendezvousController: k_c must be > 0, got ", gains_.k_c);
  require(std::isfinite(gains_.gamma) && gains_.gamma > 0.0,
          "AdaptiveRendezvousController: gamma must be > 0, got ", gains_.gamma);
}

ControllerOutput AdaptiveRendezvousController::compute(
    const Eigen::Ref<const Eigen::VectorXd>& own_state, std::span<const NeighbourMeasurement> neighbours,
    const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const {
  BearingReferences ref =
      bearing_references(*structure_, own_state, neighbours, theta_hat, "AdaptiveRendezvousController");
  ControllerOutput out;
  out.qd_r = std::move(ref.qd_r);
  out.qdd_r = std::move(ref.qdd_r);
  out.s = std::move(ref.s);
  out.active_bearings = ref.active_bearings;

  if (out.active_bearings == 0 && policy_ == IsolatedPolicy::kZeroForce) {
    out.tau = Eigen::VectorXd::Zero(structure_->num_dofs());
    out.theta_hat_dot = Eigen::VectorXd::Zero(structure_->num_params());
    return out;
  }

  // (4) with Y(q, qd, x = qdd_r, y = qd_r) (NOTES items 1 and 2).
  const Eigen::MatrixXd Y =
      control_detail::adaptive_force_into(*structure_, gains_.k_c, own_state, out.qd_r, out.qdd_r, out.s,
                                          theta_hat, out.tau);
  out.theta_hat_dot = -gains_.gamma * Y.transpose() * out.s;
  return out;
}

}  // namespace rendezvous
