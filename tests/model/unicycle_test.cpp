#include "rendezvous/model/unicycle.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using ::testing::HasSubstr;

using rendezvous::testing::error_of;

UnicycleParameters hetero() {
  UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  p.mass = 2.3;
  p.inertia = 0.07;
  p.head_offset = 0.25;
  return p;
}

TEST(UnicycleModel, ZeroHeadOffsetIsRejected) {
  UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  p.head_offset = 0.0;
  EXPECT_THROW(UnicycleModel{p}, InvalidArgument);
  EXPECT_THAT(error_of([&] { UnicycleModel m(p); }),
              HasSubstr("UnicycleModel: head_offset (l) must be non-zero, got 0"));
}

TEST(UnicycleModel, BadParametersAreRejectedWithTheValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    void (*edit)(UnicycleParameters&, double);
    double value;
    const char* expected;
  };
  const Case cases[] = {
      {[](UnicycleParameters& p, double v) { p.mass = v; }, 0.0,
       "mass (m) must be positive and finite, got 0"},
      {[](UnicycleParameters& p, double v) { p.mass = v; }, nan,
       "mass (m) must be positive and finite, got nan"},
      {[](UnicycleParameters& p, double v) { p.inertia = v; }, -0.5,
       "inertia (I) must be positive and finite, got -0.5"},
      {[](UnicycleParameters& p, double v) { p.head_offset = v; }, inf,
       "head_offset (l) must be finite, got inf"},
      {[](UnicycleParameters& p, double v) { p.wheel_radius = v; }, 0.0,
       "wheel_radius must be positive and finite, got 0"},
      {[](UnicycleParameters& p, double v) { p.wheel_separation = v; }, -1.0,
       "wheel_separation must be positive and finite, got -1"},
      {[](UnicycleParameters& p, double v) { p.max_linear_speed = v; }, 0.0,
       "max_linear_speed must be positive and finite, got 0"},
      {[](UnicycleParameters& p, double v) { p.max_angular_speed = v; }, -2.0,
       "max_angular_speed must be positive and finite, got -2"},
  };
  for (const Case& c : cases) {
    UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
    c.edit(p, c.value);
    EXPECT_THAT(error_of([&] { UnicycleModel m(p); }), HasSubstr(c.expected));
  }
}

TEST(UnicycleModel, TinyHeadOffsetOverflowingThetaIsRejected) {
  UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  p.head_offset = 1e-200;
  EXPECT_THAT(error_of([&] { UnicycleModel m(p); }), HasSubstr("I/l^2 must be finite"));
}

TEST(UnicycleModel, NegativeHeadOffsetIsAllowed) {
  UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  p.head_offset = -0.1;  // head behind the axle: (17) is still invertible
  const UnicycleModel m(p);
  EXPECT_DOUBLE_EQ(m.theta()(1), p.inertia / 0.01);
}

TEST(UnicycleModel, BurgerDefaults) {
  const UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  EXPECT_DOUBLE_EQ(p.mass, 1.0);
  EXPECT_DOUBLE_EQ(p.wheel_separation, 0.160);
  EXPECT_DOUBLE_EQ(p.wheel_radius, 0.033);
  EXPECT_DOUBLE_EQ(p.max_linear_speed, 0.22);
  EXPECT_DOUBLE_EQ(p.max_angular_speed, 2.84);
  EXPECT_DOUBLE_EQ(p.head_offset, 0.1);
  EXPECT_DOUBLE_EQ(p.inertia, 0.5 * 1.0 * 0.07 * 0.07);  // solid cylinder, r = 0.07 m
  const UnicycleModel m(p);
  EXPECT_EQ(m.name(), "unicycle");
  EXPECT_EQ(m.position_unit(), "m");
  EXPECT_EQ(m.num_dofs(), 2);
  EXPECT_EQ(m.num_states(), 5);
  EXPECT_EQ(m.num_inputs(), 2);
  EXPECT_EQ(m.num_pose(), 3);
  EXPECT_EQ(m.param_names(), (std::vector<std::string>{"m", "I/l^2"}));
  EXPECT_EQ(m.state_names(), (std::vector<std::string>{"x_o", "y_o", "phi", "v", "omega"}));
  EXPECT_DOUBLE_EQ(m.theta()(0), 1.0);
  EXPECT_DOUBLE_EQ(m.theta()(1), 0.245);
  EXPECT_DOUBLE_EQ(m.max_linear_speed(), 0.22);
  EXPECT_DOUBLE_EQ(m.max_angular_speed(), 2.84);
}

TEST(UnicycleModel, HeadPointAndVelocityMatchHandComputation) {
  const UnicycleModel m(UnicycleParameters::turtlebot3_burger());  // l = 0.1
  Eigen::VectorXd x(5);
  x << 1.0, 2.0, std::numbers::pi / 6.0, 0.3, 0.5;
  const double c = std::sqrt(3.0) / 2.0;
  const double s = 0.5;
  // (11)
  EXPECT_NEAR(m.q(x)(0), 1.0 + 0.1 * c, 1e-15);
  EXPECT_NEAR(m.q(x)(1), 2.0 + 0.1 * s, 1e-15);
  // (12): [c v - l s w; s v + l c w]
  EXPECT_NEAR(m.qd(x)(0), c * 0.3 - 0.1 * s * 0.5, 1e-15);
  EXPECT_NEAR(m.qd(x)(1), s * 0.3 + 0.1 * c * 0.5, 1e-15);
}

TEST(UnicycleModel, RegressorIsEquation20) {
  const UnicycleModel m(hetero());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> dist(-3.0, 3.0);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd x(5);
    for (int i = 0; i < 5; ++i) x(i) = dist(rng);
    const double a1 = dist(rng), a2 = dist(rng), a3 = x(2);
    const double b1 = dist(rng), b2 = dist(rng), b3 = x(4);
    // (20), typed literally from the paper.
    Eigen::Matrix2d Y20;
    Y20(0, 0) =
        (a1 + b2 * b3) * std::cos(a3) * std::cos(a3) + (a2 - b1 * b3) * std::sin(a3) * std::cos(a3);
    Y20(0, 1) =
        (a1 + b2 * b3) * std::sin(a3) * std::sin(a3) + (-a2 + b1 * b3) * std::sin(a3) * std::cos(a3);
    Y20(1, 0) =
        (a1 + b2 * b3) * std::sin(a3) * std::cos(a3) + (a2 - b1 * b3) * std::sin(a3) * std::sin(a3);
    Y20(1, 1) =
        -(a1 + b2 * b3) * std::sin(a3) * std::cos(a3) + (a2 - b1 * b3) * std::cos(a3) * std::cos(a3);
    const Eigen::MatrixXd Y = m.regressor(x, Eigen::Vector2d(a1, a2), Eigen::Vector2d(b1, b2));
    EXPECT_LE((Y - Y20).norm(), 1e-13 * (Y20.norm() + 1.0)) << "sample " << k;
  }
}

// J of (17), typed from the paper.
Eigen::Matrix2d jacobian17(double phi, double l) {
  Eigen::Matrix2d J;
  J << std::cos(phi), std::sin(phi), -std::sin(phi) / l, std::cos(phi) / l;
  return J;
}

TEST(UnicycleModel, InertiaAndCoriolisAreMbarPulledBackThroughJ) {
  // (18)-(19) follow from eta = J pd (16): M = J^T Mbar J, C = J^T Mbar Jdot.
  const UnicycleParameters p = hetero();
  const UnicycleModel m(p);
  const Eigen::Matrix2d Mbar = Eigen::Vector2d(p.mass, p.inertia).asDiagonal();
  Eigen::VectorXd x(5);
  x << 0.4, -0.2, 1.1, 0.7, -1.3;
  const double phi = x(2), w = x(4), l = p.head_offset;
  const Eigen::Matrix2d J = jacobian17(phi, l);
  Eigen::Matrix2d Jdot;
  Jdot << -std::sin(phi) * w, std::cos(phi) * w, -std::cos(phi) * w / l, -std::sin(phi) * w / l;
  EXPECT_LE((m.M(x) - J.transpose() * Mbar * J).norm(), 1e-13);
  EXPECT_LE((m.C(x) - J.transpose() * Mbar * Jdot).norm(), 1e-13);
  EXPECT_EQ(m.G(x), Eigen::VectorXd::Zero(2));
}

TEST(UnicycleModel, InputFromForceIsJInverseTranspose) {
  const UnicycleParameters p = hetero();
  const UnicycleModel m(p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> dist(-3.0, 3.0);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd x(5);
    for (int i = 0; i < 5; ++i) x(i) = dist(rng);
    const Eigen::Vector2d tau(dist(rng), dist(rng));
    const Eigen::Matrix2d J = jacobian17(x(2), p.head_offset);
    const Eigen::VectorXd u = m.input_from_force(x, tau);
    // NOTES item 5: u = [c t1 + s t2; l (-s t1 + c t2)]
    const double c = std::cos(x(2)), s = std::sin(x(2));
    EXPECT_NEAR(u(0), c * tau(0) + s * tau(1), 1e-14);
    EXPECT_NEAR(u(1), p.head_offset * (-s * tau(0) + c * tau(1)), 1e-14);
    // (18): tau = J^T u
    EXPECT_LE((J.transpose() * u - tau).norm(), 1e-13);
    EXPECT_LE((m.force_from_input(x, u) - tau).norm(), 1e-13);
  }
}

TEST(UnicycleModel, StateDerivativeIsEquations9And10) {
  const UnicycleParameters p = hetero();
  const UnicycleModel m(p);
  Eigen::VectorXd x(5);
  x << 1.0, -1.0, 0.3, 0.8, -0.4;
  const Eigen::Vector2d u(0.5, -0.02);
  const Eigen::VectorXd xdot = m.state_derivative(x, u);
  EXPECT_DOUBLE_EQ(xdot(0), 0.8 * std::cos(0.3));  // (9)
  EXPECT_DOUBLE_EQ(xdot(1), 0.8 * std::sin(0.3));
  EXPECT_DOUBLE_EQ(xdot(2), -0.4);
  EXPECT_DOUBLE_EQ(xdot(3), 0.5 / p.mass);  // (10), Mbar = diag(m, I)
  EXPECT_DOUBLE_EQ(xdot(4), -0.02 / p.inertia);
}

TEST(UnicycleModel, RestStateAndPose) {
  const UnicycleModel m(UnicycleParameters::turtlebot3_burger());
  const Eigen::Vector3d pose(0.5, -0.7, 2.0);
  const Eigen::VectorXd x = m.rest_state(pose);
  ASSERT_EQ(x.size(), 5);
  EXPECT_EQ(x.head<3>(), pose);
  EXPECT_EQ(x(3), 0.0);
  EXPECT_EQ(x(4), 0.0);
  EXPECT_THAT(error_of([&] { m.rest_state(Eigen::Vector2d(1.0, 2.0)); }),
              HasSubstr("pose must have 3 entries, got 2"));
}

TEST(UnicycleModel, WithThetaKeepsGeometryAndChecksSigns) {
  const UnicycleParameters p = hetero();
  const UnicycleModel m(p);
  const auto other = m.with_theta(Eigen::Vector2d(3.0, 2.0));
  const auto& q = dynamic_cast<const UnicycleModel&>(*other).parameters();
  EXPECT_DOUBLE_EQ(q.mass, 3.0);
  EXPECT_DOUBLE_EQ(q.inertia, 2.0 * p.head_offset * p.head_offset);
  EXPECT_DOUBLE_EQ(q.head_offset, p.head_offset);
  EXPECT_DOUBLE_EQ(q.max_linear_speed, p.max_linear_speed);
  EXPECT_THAT(error_of([&] { m.with_theta(Eigen::Vector2d(3.0, 0.0)); }),
              HasSubstr("theta[1] (I/l^2) must be positive, got 0"));
  EXPECT_THAT(error_of([&] { m.with_theta(Eigen::Vector2d(-1.0, 1.0)); }),
              HasSubstr("theta[0] (m) must be positive, got -1"));
  EXPECT_THAT(error_of([&] { m.with_theta(Eigen::Vector3d(1.0, 1.0, 1.0)); }),
              HasSubstr("theta must have 2 entries, got 3"));
}

}  // namespace
}  // namespace rendezvous
