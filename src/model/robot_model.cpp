#include "rendezvous/model/robot_model.hpp"

#include "rendezvous/error.hpp"

namespace rendezvous {

Eigen::MatrixXd RobotModel::M(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_M(x);
}

void RobotModel::M_into(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::MatrixXd& out) const {
  check_size("state", x, num_states());
  out.resize(num_dofs(), num_dofs());
  do_M_into(x, out);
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
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  check_size("state", x, num_states());
  check_size("generalized force", tau, num_dofs());
  // (1): M qdd + C qd + G = tau
  const Eigen::VectorXd rhs = tau - do_C(x) * qd(x) - do_G(x);
  return do_M(x).ldlt().solve(rhs);
}

Eigen::VectorXd RobotModel::body_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_body_centre(x);
}

Eigen::VectorXd RobotModel::body_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_body_velocity(x);
}

Eigen::VectorXd RobotModel::input_from_body_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                  const Eigen::Ref<const Eigen::VectorXd>& force) const {
  check_size("state", x, num_states());
  check_size("body force", force, num_dofs());
  return do_input_from_body_force(x, force);
}

double RobotModel::body_mass(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_body_mass(x);
}

// The fully actuated convention: the body is centred at q, u = tau, and a force at the
// body centre is a generalized force (J_b = I).
Eigen::VectorXd RobotModel::do_body_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return q(x);
}

Eigen::VectorXd RobotModel::do_body_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return qd(x);
}

Eigen::VectorXd RobotModel::do_input_from_body_force(
    const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>& force) const {
  return force;
}

double RobotModel::do_body_mass(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  // 1 / lambda_max(M^{-1}) = lambda_min(M), M symmetric positive definite (Property 1).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(do_M(x), Eigen::EigenvaluesOnly);
  return eig.eigenvalues().minCoeff();
}

std::unique_ptr<RobotModel> RobotModel::with_theta(
    const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  check_size("theta", theta, num_params());
  return do_with_theta(theta);
}

}  // namespace rendezvous
