#include "rendezvous/model/unicycle.hpp"

#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

namespace {

void require_positive(const char* what, double value) {
  require(std::isfinite(value) && value > 0.0, "UnicycleModel: ", what,
          " must be positive and finite, got ", value);
}

}  // namespace

UnicycleParameters UnicycleParameters::turtlebot3_burger() {
  UnicycleParameters p{};
  p.mass = 1.0;  // TurtleBot3 Burger specification: ~1 kg
  // Uniform solid cylinder of the ~0.14 m Burger footprint diameter,
  // about its vertical axis: I = m r^2 / 2 = 1.0 * 0.07^2 / 2.
  p.inertia = 0.5 * 1.0 * 0.07 * 0.07;
  p.head_offset = 0.1;
  p.wheel_separation = 0.160;
  p.wheel_radius = 0.033;
  p.max_linear_speed = 0.22;
  p.max_angular_speed = 2.84;
  return p;
}

UnicycleModel::UnicycleModel(const UnicycleParameters& parameters) : parameters_(parameters) {
  require_positive("mass (m)", parameters.mass);
  require_positive("inertia (I)", parameters.inertia);
  require(std::isfinite(parameters.head_offset), "UnicycleModel: head_offset (l) must be finite, got ",
          parameters.head_offset);
  // (17) contains 1/l: the head point must be off the wheel axle centre.
  require(parameters.head_offset != 0.0, "UnicycleModel: head_offset (l) must be non-zero, got ",
          parameters.head_offset);
  require_positive("wheel_separation", parameters.wheel_separation);
  require_positive("wheel_radius", parameters.wheel_radius);
  require_positive("max_linear_speed", parameters.max_linear_speed);
  require_positive("max_angular_speed", parameters.max_angular_speed);
  const double l = parameters.head_offset;
  const double inertia_over_l2 = parameters.inertia / (l * l);
  require(std::isfinite(inertia_over_l2), "UnicycleModel: I/l^2 must be finite, got ", inertia_over_l2,
          " (I = ", parameters.inertia, ", l = ", l, ")");
  theta_ = Eigen::Vector2d(parameters.mass, inertia_over_l2);
}

Eigen::VectorXd UnicycleModel::do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd q(2);
  do_q_into(x, q);
  return q;
}

void UnicycleModel::do_q_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::VectorXd> out) const {
  // (11): p = p_o + l [cos phi; sin phi]
  const double l = parameters_.head_offset;
  out(0) = x(0) + l * std::cos(x(2));
  out(1) = x(1) + l * std::sin(x(2));
}

Eigen::VectorXd UnicycleModel::do_body_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.head<2>();  // the centroid p_o of (9), not the head point (11)
}

Eigen::VectorXd UnicycleModel::do_body_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  // (9): pd_o = v [cos phi; sin phi]
  return Eigen::Vector2d(x(3) * std::cos(x(2)), x(3) * std::sin(x(2)));
}

Eigen::VectorXd UnicycleModel::do_input_from_body_force(
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& force) const {
  // J_b = d pd_o / d(v, omega) = [cos phi, 0; sin phi, 0]: u += J_b^T F. The lateral part
  // of F is taken by the wheels (the no-slip constraint of (9)); F acts through the
  // centroid, so it adds no torque.
  return Eigen::Vector2d(std::cos(x(2)) * force(0) + std::sin(x(2)) * force(1), 0.0);
}

Eigen::VectorXd UnicycleModel::do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd qd(2);
  do_qd_into(x, qd);
  return qd;
}

void UnicycleModel::do_qd_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> out) const {
  // (12): pd = [cos phi, -l sin phi; sin phi, l cos phi] [v; omega]
  const double l = parameters_.head_offset;
  const double c = std::cos(x(2));
  const double s = std::sin(x(2));
  const double v = x(3);
  const double omega = x(4);
  out(0) = c * v - l * s * omega;
  out(1) = s * v + l * c * omega;
}

Eigen::MatrixXd UnicycleModel::do_regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                                            const Eigen::Ref<const Eigen::VectorXd>& a,
                                            const Eigen::Ref<const Eigen::VectorXd>& b) const {
  // (20) with a3 = phi and b3 = omega taken from the state (NOTES item 4).
  const double c = std::cos(x(2));
  const double s = std::sin(x(2));
  const double omega = x(4);
  const double e1 = a(0) + b(1) * omega;  // a1 + b2 b3
  const double e2 = a(1) - b(0) * omega;  // a2 - b1 b3
  Eigen::Matrix2d Y;
  Y << e1 * c * c + e2 * s * c, e1 * s * s - e2 * s * c,  //
      e1 * s * c + e2 * s * s, -e1 * s * c + e2 * c * c;
  return Y;
}

Eigen::VectorXd UnicycleModel::do_input_from_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                   const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  // u = J^{-T} tau with J from (17) (NOTES item 5).
  const double l = parameters_.head_offset;
  const double c = std::cos(x(2));
  const double s = std::sin(x(2));
  return Eigen::Vector2d(c * tau(0) + s * tau(1), l * (-s * tau(0) + c * tau(1)));
}

Eigen::VectorXd UnicycleModel::do_force_from_input(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                   const Eigen::Ref<const Eigen::VectorXd>& u) const {
  // (18): tau = J^T u, J = [cos phi, sin phi; -sin phi / l, cos phi / l] (17).
  const double l = parameters_.head_offset;
  const double c = std::cos(x(2));
  const double s = std::sin(x(2));
  return Eigen::Vector2d(c * u(0) - s * u(1) / l, s * u(0) + c * u(1) / l);
}

Eigen::VectorXd UnicycleModel::do_rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(5);
  x.head<3>() = pose;
  return x;
}

Eigen::VectorXd UnicycleModel::do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.head<3>();
}

Eigen::MatrixXd UnicycleModel::do_M(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::MatrixXd M(2, 2);
  do_M_into(x, M);
  return M;
}

void UnicycleModel::do_M_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::MatrixXd> out) const {
  // (19), written from m, I and l (not via the regressor).
  const double m = parameters_.mass;
  const double l = parameters_.head_offset;
  const double j = parameters_.inertia / (l * l);
  const double c = std::cos(x(2));
  const double s = std::sin(x(2));
  const double m12 = (m - j) * s * c;
  out(0, 0) = m * c * c + j * s * s;
  out(0, 1) = m12;
  out(1, 0) = m12;
  out(1, 1) = m * s * s + j * c * c;
}

Eigen::MatrixXd UnicycleModel::do_C(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  // (19)
  const double m = parameters_.mass;
  const double l = parameters_.head_offset;
  const double j = parameters_.inertia / (l * l);
  const double c = std::cos(x(2));
  const double s = std::sin(x(2));
  const double omega = x(4);
  Eigen::Matrix2d C;
  C << (j - m) * omega * s * c, m * omega * c * c + j * omega * s * s,  //
      -m * omega * s * s - j * omega * c * c, (m - j) * omega * s * c;
  return C;
}

Eigen::VectorXd UnicycleModel::do_G(const Eigen::Ref<const Eigen::VectorXd>& /*x*/) const {
  // Section IV: G_i = 0 (no resistance).
  return Eigen::Vector2d::Zero();
}

Eigen::VectorXd UnicycleModel::do_state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                   const Eigen::Ref<const Eigen::VectorXd>& u) const {
  const double phi = x(2);
  const double v = x(3);
  const double omega = x(4);
  Eigen::VectorXd xdot(5);
  // (9)
  xdot(0) = v * std::cos(phi);
  xdot(1) = v * std::sin(phi);
  xdot(2) = omega;
  // (10): Mbar eta_dot = u, Mbar = diag(m, I)
  xdot(3) = u(0) / parameters_.mass;
  xdot(4) = u(1) / parameters_.inertia;
  return xdot;
}

std::unique_ptr<RobotModel> UnicycleModel::do_with_theta(
    const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  require(theta(0) > 0.0, "UnicycleModel: theta[0] (m) must be positive, got ", theta(0));
  require(theta(1) > 0.0, "UnicycleModel: theta[1] (I/l^2) must be positive, got ", theta(1));
  UnicycleParameters p = parameters_;
  const double l = p.head_offset;
  p.mass = theta(0);
  p.inertia = theta(1) * l * l;
  return std::make_unique<UnicycleModel>(p);
}

}  // namespace rendezvous
