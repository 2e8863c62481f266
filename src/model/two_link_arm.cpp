#include "rendezvous/model/two_link_arm.hpp"

#include <cmath>

#include "rendezvous/error.hpp"
#include "rendezvous/model/two_link_arm_terms.hpp"

namespace rendezvous {

namespace {

void require_positive(const char* what, double value) {
  require(std::isfinite(value) && value > 0.0, "TwoLinkArmModel: ", what,
          " must be positive and finite, got ", value);
}

void require_non_negative(const char* what, double value) {
  require(std::isfinite(value) && value >= 0.0, "TwoLinkArmModel: ", what,
          " must be non-negative and finite, got ", value);
}

void require_gravity(double gravity) {
  require(std::isfinite(gravity), "TwoLinkArmModel: gravity must be finite, got ", gravity);
}

// Checks that theta is admissible: every entry positive and M positive
// definite for all q2, i.e. t2 > 0 and t1 t2 - t3^2 > 0 (det M = t1 t2 - t3^2 c2^2).
void check_theta(const Eigen::Ref<const Eigen::VectorXd>& theta) {
  require(theta.size() == 5, "TwoLinkArmModel: theta must have 5 entries, got ", theta.size());
  require(theta.allFinite(), "TwoLinkArmModel: theta must be finite");
  for (int k = 0; k < 5; ++k) {
    require(theta(k) > 0.0, "TwoLinkArmModel: theta[", k, "] must be positive, got ", theta(k));
  }
  const double margin = theta(0) * theta(1) - theta(2) * theta(2);
  require(margin > 0.0,
          "TwoLinkArmModel: theta must satisfy t1 t2 > t3^2 (M positive definite for all q2), got "
          "t1 t2 - t3^2 = ",
          margin, " (t1 = ", theta(0), ", t2 = ", theta(1), ", t3 = ", theta(2), ")");
}

Eigen::VectorXd theta_from(const TwoLinkArmParameters& p) {
  Eigen::VectorXd theta(5);
  theta << p.m1 * p.lc1 * p.lc1 + p.m2 * p.l1 * p.l1 + p.I1,  //
      p.m2 * p.lc2 * p.lc2 + p.I2,                            //
      p.m2 * p.l1 * p.lc2,                                    //
      p.m1 * p.lc1 + p.m2 * p.l1,                             //
      p.m2 * p.lc2;
  return theta;
}

}  // namespace

TwoLinkArmModel::TwoLinkArmModel(const TwoLinkArmParameters& p)
    : parameters_(p), l1_(p.l1), gravity_(p.gravity) {
  require_positive("m1", p.m1);
  require_positive("m2", p.m2);
  require_positive("l1", p.l1);
  require_positive("l2", p.l2);
  require_positive("lc1", p.lc1);
  require_positive("lc2", p.lc2);
  require(p.lc1 <= p.l1, "TwoLinkArmModel: lc1 must not exceed l1 = ", p.l1, ", got ", p.lc1);
  require(p.lc2 <= p.l2, "TwoLinkArmModel: lc2 must not exceed l2 = ", p.l2, ", got ", p.lc2);
  require_non_negative("I1", p.I1);
  require_non_negative("I2", p.I2);
  require_gravity(p.gravity);
  theta_ = theta_from(p);
  check_theta(theta_);  // holds for every admissible physical parameter set
}

TwoLinkArmModel::TwoLinkArmModel(const Eigen::Ref<const Eigen::VectorXd>& theta, double l1,
                                 double gravity)
    : theta_(theta), l1_(l1), gravity_(gravity) {
  check_theta(theta);
  require_positive("l1", l1);
  require_gravity(gravity);
}

TwoLinkArmModel TwoLinkArmModel::from_theta(const Eigen::Ref<const Eigen::VectorXd>& theta, double l1,
                                            double gravity) {
  return TwoLinkArmModel(theta, l1, gravity);
}

std::vector<std::string> TwoLinkArmModel::do_param_names() const {
  return {"m1 lc1^2 + m2 l1^2 + I1", "m2 lc2^2 + I2", "m2 l1 lc2", "m1 lc1 + m2 l1", "m2 lc2"};
}

Eigen::VectorXd TwoLinkArmModel::do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.head<2>();
}

Eigen::VectorXd TwoLinkArmModel::do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.tail<2>();
}

Eigen::MatrixXd TwoLinkArmModel::do_regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& a,
                                              const Eigen::Ref<const Eigen::VectorXd>& b) const {
  // Property 3 (two_link_arm_terms.hpp, shared with the optimised engine's kernel).
  const double av[2] = {a(0), a(1)}, bv[2] = {b(0), b(1)};
  double y[2][5];
  two_link_arm::regressor(two_link_arm::trig(x(0), x(1)), x(2), x(3), av, bv, gravity_, y);
  Eigen::MatrixXd Y(2, 5);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 5; ++c) Y(r, c) = y[r][c];
  return Y;
}

Eigen::VectorXd TwoLinkArmModel::do_input_from_force(
    const Eigen::Ref<const Eigen::VectorXd>& /*x*/, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  return tau;  // fully actuated: u = tau
}

Eigen::VectorXd TwoLinkArmModel::do_force_from_input(const Eigen::Ref<const Eigen::VectorXd>& /*x*/,
                                                     const Eigen::Ref<const Eigen::VectorXd>& u) const {
  return u;
}

Eigen::VectorXd TwoLinkArmModel::do_rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  x.head<2>() = pose;
  return x;
}

Eigen::VectorXd TwoLinkArmModel::do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return x.head<2>();
}

Eigen::MatrixXd TwoLinkArmModel::do_M(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double m[2][2];
  two_link_arm::inertia(theta_.data(), std::cos(x(1)), m);
  Eigen::Matrix2d M;
  M << m[0][0], m[0][1],  //
      m[1][0], m[1][1];
  return M;
}

Eigen::MatrixXd TwoLinkArmModel::do_C(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  // Christoffel-symbol form, so that Mdot - 2C is skew (Property 2).
  double c[2][2];
  two_link_arm::coriolis(theta_.data(), std::sin(x(1)), x(2), x(3), c);
  Eigen::Matrix2d C;
  C << c[0][0], c[0][1],  //
      c[1][0], c[1][1];
  return C;
}

Eigen::VectorXd TwoLinkArmModel::do_G(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double g[2];
  two_link_arm::gravity(theta_.data(), gravity_, std::cos(x(0)), std::cos(x(0) + x(1)), g);
  return Eigen::Vector2d(g[0], g[1]);
}

Eigen::VectorXd TwoLinkArmModel::do_state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                     const Eigen::Ref<const Eigen::VectorXd>& u) const {
  // (1): qdd = M^{-1}(u - C qd - G)
  const Eigen::Vector2d qd = x.tail<2>();
  const Eigen::Matrix2d M = do_M(x);
  const Eigen::Vector2d rhs = u - do_C(x) * qd - do_G(x);
  Eigen::VectorXd xdot(4);
  xdot.head<2>() = qd;
  xdot.tail<2>() = M.ldlt().solve(rhs);
  return xdot;
}

std::unique_ptr<RobotModel> TwoLinkArmModel::do_with_theta(
    const Eigen::Ref<const Eigen::VectorXd>& theta) const {
  return std::unique_ptr<RobotModel>(new TwoLinkArmModel(theta, l1_, gravity_));
}

}  // namespace rendezvous
