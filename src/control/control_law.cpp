#include "rendezvous/control/control_law.hpp"

#include "rendezvous/error.hpp"

namespace rendezvous {

ControlLaw::ControlLaw(std::shared_ptr<const RobotStructure> structure)
    : structure_(std::move(structure)) {
  require(structure_ != nullptr, "ControlLaw: robot structure is null");
}

ControllerOutput ControlLaw::compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                                     std::span<const NeighbourMeasurement> neighbours,
                                     const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const {
  ControllerOutput out = do_compute(own_state, neighbours, theta_hat);
  const Eigen::Index d = num_dofs(), p = num_params();
  const auto check = [&](const Eigen::VectorXd& v, Eigen::Index n, const char* field) {
    require(v.size() == n, "control law '", name(), "': returned ", field, " with ", v.size(),
            " entries, expected ", n);
  };
  check(out.tau, d, "tau");
  check(out.theta_hat_dot, p, "theta_hat_dot");
  check(out.qd_r, d, "qd_r");
  check(out.qdd_r, d, "qdd_r");
  check(out.s, d, "s");
  return out;
}

}  // namespace rendezvous
