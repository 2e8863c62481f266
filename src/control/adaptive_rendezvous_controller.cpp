#include "rendezvous/control/adaptive_rendezvous_controller.hpp"

#include <cmath>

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
    const Eigen::Ref<const Eigen::VectorXd>& own_state,
    std::span<const NeighbourMeasurement> neighbours,
    const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const {
  const int d = structure_->num_dofs();
  const int p = structure_->num_params();
  require(theta_hat.size() == p, "AdaptiveRendezvousController: theta_hat must have ", p,
          " entries, got ", theta_hat.size());
  require(theta_hat.allFinite(), "AdaptiveRendezvousController: theta_hat must be finite");

  ControllerOutput out;
  out.qd_r = Eigen::VectorXd::Zero(d);
  out.qdd_r = Eigen::VectorXd::Zero(d);
  for (std::size_t k = 0; k < neighbours.size(); ++k) {
    const NeighbourMeasurement& n = neighbours[k];
    require(n.g_ij.size() == d && n.gd_ij.size() == d, "AdaptiveRendezvousController: neighbour ",
            k, " bearing must have ", d, " entries, got g: ", n.g_ij.size(),
            ", gd: ", n.gd_ij.size());
    require(n.g_ij.allFinite() && n.gd_ij.allFinite() && std::isfinite(n.a_ij),
            "AdaptiveRendezvousController: neighbour ", k, " measurement must be finite");
    require(n.a_ij >= 0.0, "AdaptiveRendezvousController: neighbour ", k,
            " weight a_ij must be >= 0, got ", n.a_ij);
    out.qd_r += n.a_ij * n.g_ij;    // (5): qd_r = sum_j a_ij g_ij
    out.qdd_r += n.a_ij * n.gd_ij;  // qdd_r = sum_j a_ij gd_ij (NOTES item 3)
    if (n.g_ij.squaredNorm() > 0.0) ++out.active_bearings;
  }

  const Eigen::VectorXd qd = structure_->qd(own_state);
  out.s = qd - out.qd_r;  // (5): s = qd - qd_r

  if (out.active_bearings == 0 && policy_ == IsolatedPolicy::kZeroForce) {
    out.tau = Eigen::VectorXd::Zero(d);
    out.theta_hat_dot = Eigen::VectorXd::Zero(p);
    return out;
  }

  // (4) with Y(q, qd, x = qdd_r, y = qd_r) (NOTES items 1 and 2).
  const Eigen::MatrixXd Y = structure_->regressor(own_state, out.qdd_r, out.qd_r);
  out.tau = -gains_.k_c * out.s + out.qd_r + Y * theta_hat;
  out.theta_hat_dot = -gains_.gamma * Y.transpose() * out.s;
  return out;
}

}  // namespace rendezvous
