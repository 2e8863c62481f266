#include "rendezvous/model/robot_structure.hpp"

#include "rendezvous/error.hpp"

namespace rendezvous {

void RobotStructure::check_size(const char* what, const Eigen::Ref<const Eigen::VectorXd>& v,
                                int expected) const {
  // Tested first: name() builds a string, and this runs on every evaluation.
  if (v.size() == expected && v.allFinite()) return;
  require(v.size() == expected, name(), ": ", what, " must have ", expected, " entries, got ", v.size());
  require_finite(false, name(), ": ", what, " must be finite");
}

std::vector<std::string> RobotStructure::do_state_names() const {
  std::vector<std::string> names;
  for (int k = 0; k < num_states(); ++k) names.push_back("x" + std::to_string(k));
  return names;
}

Eigen::VectorXd RobotStructure::q(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_q(x);
}

Eigen::VectorXd RobotStructure::qd(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_qd(x);
}

void RobotStructure::q_into(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& out) const {
  check_size("state", x, num_states());
  out.resize(num_dofs());
  do_q_into(x, out);
}

void RobotStructure::qd_into(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& out) const {
  check_size("state", x, num_states());
  out.resize(num_dofs());
  do_qd_into(x, out);
}

Eigen::MatrixXd RobotStructure::regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                                          const Eigen::Ref<const Eigen::VectorXd>& a,
                                          const Eigen::Ref<const Eigen::VectorXd>& b) const {
  check_size("state", x, num_states());
  check_size("acceleration argument of Y", a, num_dofs());
  check_size("velocity argument of Y", b, num_dofs());
  return do_regressor(x, a, b);
}

Eigen::VectorXd RobotStructure::input_from_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                 const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  check_size("state", x, num_states());
  check_size("generalized force", tau, num_dofs());
  return do_input_from_force(x, tau);
}

Eigen::VectorXd RobotStructure::force_from_input(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                 const Eigen::Ref<const Eigen::VectorXd>& u) const {
  check_size("state", x, num_states());
  check_size("input", u, num_inputs());
  return do_force_from_input(x, u);
}

Eigen::VectorXd RobotStructure::rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const {
  check_size("pose", pose, num_pose());
  return do_rest_state(pose);
}

Eigen::VectorXd RobotStructure::pose(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  check_size("state", x, num_states());
  return do_pose(x);
}

}  // namespace rendezvous
