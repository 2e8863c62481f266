#include "rendezvous/control/known_parameters_law.hpp"

#include "rendezvous/error.hpp"

namespace rendezvous {

KnownParametersLaw::KnownParametersLaw(std::shared_ptr<const RobotStructure> structure,
                                       ControllerGains gains, Eigen::VectorXd theta,
                                       IsolatedPolicy policy)
    : ControlLaw(structure), controller_(std::move(structure), gains, policy), theta_(std::move(theta)) {
  require(theta_.size() == num_params(), "KnownParametersLaw: theta must have ", num_params(),
          " entries, got ", theta_.size());
  require(theta_.allFinite(), "KnownParametersLaw: theta must be finite");
}

ControllerOutput KnownParametersLaw::do_compute(
    const Eigen::Ref<const Eigen::VectorXd>& own_state, std::span<const NeighbourMeasurement> neighbours,
    const Eigen::Ref<const Eigen::VectorXd>& /*theta_hat*/) const {
  // (4) with theta_hat replaced by the known theta; nothing is adapted.
  ControllerOutput out = controller_.compute(own_state, neighbours, theta_);
  out.theta_hat_dot.setZero();
  return out;
}

}  // namespace rendezvous
