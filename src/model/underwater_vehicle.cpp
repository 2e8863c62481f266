#include "rendezvous/model/underwater_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "rendezvous/error.hpp"
#include "rendezvous/model/underwater_vehicle_terms.hpp"

namespace rendezvous {

UnderwaterVehicleParameters UnderwaterVehicleParameters::bluerov2_heavy() {
  // von Benzon et al. 2022, Table A1 (see the header); W and B with g = 9.82 m/s^2.
  UnderwaterVehicleParameters p;
  p.mass = 13.5;
  p.added_mass = Eigen::Vector3d(6.36, 7.12, 18.68);
  p.linear_damping = Eigen::Vector3d(13.7, 0.0, 33.0);
  p.quadratic_damping = Eigen::Vector3d(141.0, 217.0, 190.0);
  p.weight = 13.5 * 9.82;               // 132.57 N
  p.buoyancy = 1000.0 * 9.82 * 0.0134;  // 131.588 N
  return p;
}

namespace {

bool finite_nonnegative(const Eigen::Vector3d& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

}  // namespace

UnderwaterVehicleModel::UnderwaterVehicleModel(const UnderwaterVehicleParameters& p) : parameters_(p) {
  require(std::isfinite(p.mass) && p.mass > 0.0,
          "UnderwaterVehicleModel: mass (m) must be positive and finite, got ", p.mass);
  require(finite_nonnegative(p.added_mass),
          "UnderwaterVehicleModel: added_mass must be finite and >= 0 on each axis");
  require(finite_nonnegative(p.linear_damping),
          "UnderwaterVehicleModel: linear_damping must be finite and >= 0 on each axis");
  require(finite_nonnegative(p.quadratic_damping),
          "UnderwaterVehicleModel: quadratic_damping must be finite and >= 0 on each axis");
  require(std::isfinite(p.weight) && std::isfinite(p.buoyancy),
          "UnderwaterVehicleModel: weight and buoyancy must be finite");
  theta_.resize(10);
  theta_ << (p.mass + p.added_mass.array()).matrix(), p.linear_damping, p.quadratic_damping,
      p.weight - p.buoyancy;
  require(theta_.allFinite(), "UnderwaterVehicleModel: m + added_mass or W - B overflows");
}

std::vector<std::string> UnderwaterVehicleModel::do_param_names() const {
  return {"m_x", "m_y", "m_z", "d_x", "d_y", "d_z", "dq_x", "dq_y", "dq_z", "W-B"};
}

Eigen::VectorXd UnderwaterVehicleModel::do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.head<3>();
}

Eigen::VectorXd UnderwaterVehicleModel::do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.tail<3>();
}

Eigen::MatrixXd UnderwaterVehicleModel::do_regressor(
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& a,
    const Eigen::Ref<const Eigen::VectorXd>& /*b*/) const {
  // Property 3: M a + G(x) = [diag(a), diag(qd), diag(|qd| o qd), e_z] theta. C = 0, so
  // the velocity argument does not enter; the damping columns take qd from x
  // (underwater_vehicle_terms.hpp, shared with the optimised engine's kernel).
  const double qd[3] = {x(3), x(4), x(5)}, av[3] = {a(0), a(1), a(2)};
  double y[3][10];
  underwater_vehicle::regressor(qd, av, y);
  Eigen::MatrixXd Y(3, 10);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 10; ++c) Y(r, c) = y[r][c];
  return Y;
}

Eigen::VectorXd UnderwaterVehicleModel::do_input_from_force(
    const Eigen::Ref<const Eigen::VectorXd>& /*x*/, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  return tau;  // fully actuated in translation: u = tau
}

Eigen::VectorXd UnderwaterVehicleModel::do_force_from_input(
    const Eigen::Ref<const Eigen::VectorXd>& /*x*/, const Eigen::Ref<const Eigen::VectorXd>& u) const {
  return u;
}

Eigen::VectorXd UnderwaterVehicleModel::do_rest_state(
    const Eigen::Ref<const Eigen::VectorXd>& pose) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x.head<3>() = pose;
  return x;
}

Eigen::VectorXd UnderwaterVehicleModel::do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.head<3>();
}

Eigen::MatrixXd UnderwaterVehicleModel::do_M(const Eigen::Ref<const Eigen::VectorXd>& /*x*/) const {
  return (parameters_.mass + parameters_.added_mass.array()).matrix().asDiagonal();
}

Eigen::MatrixXd UnderwaterVehicleModel::do_C(const Eigen::Ref<const Eigen::VectorXd>& /*x*/) const {
  return Eigen::MatrixXd::Zero(3, 3);
}

Eigen::VectorXd UnderwaterVehicleModel::do_G(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  // G = D qd + D_q (|qd| o qd) + (W - B) e_z, written from the parameters (not theta),
  // so that the regressor test of Property 3 compares two computations.
  const Eigen::Vector3d qd = x.tail<3>();
  Eigen::Vector3d G = parameters_.linear_damping.cwiseProduct(qd) +
                      parameters_.quadratic_damping.cwiseProduct(qd.cwiseAbs().cwiseProduct(qd));
  G(2) += parameters_.weight - parameters_.buoyancy;
  return G;
}

Eigen::VectorXd UnderwaterVehicleModel::do_state_derivative(
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u) const {
  // (1) with M diagonal and C = 0: qdd = M^{-1} (u - G).
  Eigen::VectorXd xdot(6);
  xdot.head<3>() = x.tail<3>();
  xdot.tail<3>() =
      (u - do_G(x)).cwiseQuotient((parameters_.mass + parameters_.added_mass.array()).matrix());
  return xdot;
}

std::unique_ptr<RobotModel> UnderwaterVehicleModel::do_with_theta(
    const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  // theta fixes m + a per axis, not m and a apart: the same mass keeps m, the rest is
  // added mass. A theta[k] below m becomes a smaller m with zero added mass on that axis.
  for (int k = 0; k < 3; ++k) {
    require(theta(k) > 0.0, "UnderwaterVehicleModel: theta[", k,
            "] (m + added mass) must be positive, got ", theta(k));
  }
  for (int k = 3; k < 9; ++k) {
    require(theta(k) >= 0.0, "UnderwaterVehicleModel: theta[", k, "] (damping) must be >= 0, got ",
            theta(k));
  }
  UnderwaterVehicleParameters p = parameters_;
  p.mass = std::min({parameters_.mass, theta(0), theta(1), theta(2)});
  for (int k = 0; k < 3; ++k) p.added_mass(k) = theta(k) - p.mass;
  p.linear_damping = theta.segment<3>(3);
  p.quadratic_damping = theta.segment<3>(6);
  p.buoyancy = p.weight - theta(9);
  return std::make_unique<UnderwaterVehicleModel>(p);
}

}  // namespace rendezvous
