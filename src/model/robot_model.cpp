#include "rendezvous/model/robot_model.hpp"

#include "rendezvous/error.hpp"

namespace rendezvous {

Eigen::MatrixXd RobotModel::M(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_M(x);
}

Eigen::MatrixXd RobotModel::C(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_C(x);
}

Eigen::VectorXd RobotModel::G(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_G(x);
}

Eigen::VectorXd RobotModel::state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                             const Eigen::Ref<const Eigen::VectorXd>& u) const {
  check_size("state", x, num_states());
  check_size("input", u, num_inputs());
  return do_state_derivative(x, u);
}

Eigen::VectorXd RobotModel::generalized_acceleration(
    const Eigen::Ref<const Eigen::VectorXd>& x,
    const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  check_size("state", x, num_states());
  check_size("generalized force", tau, num_dofs());
  // (1): M qdd + C qd + G = tau
  const Eigen::VectorXd rhs = tau - do_C(x) * qd(x) - do_G(x);
  return do_M(x).ldlt().solve(rhs);
}

std::unique_ptr<RobotModel> RobotModel::with_theta(
    const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  check_size("theta", theta, num_params());
  return do_with_theta(theta);
}

}  // namespace rendezvous
