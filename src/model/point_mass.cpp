#include "rendezvous/model/point_mass.hpp"

#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

PointMassModel::PointMassModel(const PointMassParameters& parameters) : parameters_(parameters) {
  require(parameters.dim == 2 || parameters.dim == 3, "PointMassModel: dim must be 2 or 3, got ",
          parameters.dim);
  require(std::isfinite(parameters.mass) && parameters.mass > 0.0,
          "PointMassModel: mass (m) must be positive and finite, got ", parameters.mass);
  require(std::isfinite(parameters.gravity), "PointMassModel: gravity (g) must be finite, got ",
          parameters.gravity);
  require(std::isfinite(parameters.drag) && parameters.drag >= 0.0,
          "PointMassModel: drag (b) must be non-negative and finite, got ", parameters.drag);
  if (parameters.drag == 0.0 && !parameters.drag_unknown) {
    theta_ = Eigen::VectorXd::Constant(1, parameters.mass);
  } else {
    theta_ = Eigen::Vector2d(parameters.mass, parameters.drag);
  }
}

std::vector<std::string> PointMassModel::do_param_names() const {
  if (theta_.size() == 1) return {"m"};
  return {"m", "b"};
}

std::vector<std::string> PointMassModel::do_state_names() const {
  if (parameters_.dim == 2) return {"x", "y", "vx", "vy"};
  return {"x", "y", "z", "vx", "vy", "vz"};
}

Eigen::VectorXd PointMassModel::do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd q(parameters_.dim);
  do_q_into(x, q);
  return q;
}

Eigen::VectorXd PointMassModel::do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd qd(parameters_.dim);
  do_qd_into(x, qd);
  return qd;
}

void PointMassModel::do_q_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> out) const {
  out = x.head(parameters_.dim);
}

void PointMassModel::do_qd_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                                Eigen::Ref<Eigen::VectorXd> out) const {
  out = x.tail(parameters_.dim);
}

Eigen::MatrixXd PointMassModel::do_regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                                             const Eigen::Ref<const Eigen::VectorXd>& a,
                                             const Eigen::Ref<const Eigen::VectorXd>& /*b*/) const {
  // Property 3: m a + m g e_last + b qd = [a + g e_last, qd] [m; b]. C = 0, so
  // the velocity argument does not enter.
  const int d = parameters_.dim;
  Eigen::MatrixXd Y(d, theta_.size());
  Y.col(0) = a;
  Y(d - 1, 0) += parameters_.gravity;
  if (theta_.size() == 2) Y.col(1) = x.tail(d);
  return Y;
}

Eigen::VectorXd PointMassModel::do_input_from_force(const Eigen::Ref<const Eigen::VectorXd>& /*x*/,
                                                    const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  return tau;  // fully actuated: u = tau
}

Eigen::VectorXd PointMassModel::do_force_from_input(const Eigen::Ref<const Eigen::VectorXd>& /*x*/,
                                                    const Eigen::Ref<const Eigen::VectorXd>& u) const {
  return u;
}

Eigen::VectorXd PointMassModel::do_rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * parameters_.dim);
  x.head(parameters_.dim) = pose;
  return x;
}

Eigen::VectorXd PointMassModel::do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.head(parameters_.dim);
}

Eigen::MatrixXd PointMassModel::do_M(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::MatrixXd M(parameters_.dim, parameters_.dim);
  do_M_into(x, M);
  return M;
}

void PointMassModel::do_M_into(const Eigen::Ref<const Eigen::VectorXd>& /*x*/,
                               Eigen::Ref<Eigen::MatrixXd> out) const {
  const int d = parameters_.dim;
  out = parameters_.mass * Eigen::MatrixXd::Identity(d, d);
}

Eigen::MatrixXd PointMassModel::do_C(const Eigen::Ref<const Eigen::VectorXd>& /*x*/) const {
  const int d = parameters_.dim;
  return Eigen::MatrixXd::Zero(d, d);
}

Eigen::VectorXd PointMassModel::do_G(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  // G = m g e_last + b qd (gravity plus linear drag, see the header).
  const int d = parameters_.dim;
  Eigen::VectorXd G = parameters_.drag * x.tail(d);
  G(d - 1) += parameters_.mass * parameters_.gravity;
  return G;
}

Eigen::VectorXd PointMassModel::do_state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                    const Eigen::Ref<const Eigen::VectorXd>& u) const {
  // (1) with M = m I, C = 0: qdd = (u - G) / m.
  const int d = parameters_.dim;
  Eigen::VectorXd xdot(2 * d);
  xdot.head(d) = x.tail(d);
  xdot.tail(d) = (u - do_G(x)) / parameters_.mass;
  return xdot;
}

std::unique_ptr<RobotModel> PointMassModel::do_with_theta(
    const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  require(theta(0) > 0.0, "PointMassModel: theta[0] (m) must be positive, got ", theta(0));
  PointMassParameters p = parameters_;
  p.mass = theta(0);
  if (theta.size() == 2) {
    require(theta(1) >= 0.0, "PointMassModel: theta[1] (b) must be non-negative, got ", theta(1));
    p.drag = theta(1);
    p.drag_unknown = true;  // keep the two-parameter layout even if b = 0
  }
  return std::make_unique<PointMassModel>(p);
}

}  // namespace rendezvous
