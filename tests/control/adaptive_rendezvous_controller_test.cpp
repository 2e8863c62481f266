#include "rendezvous/control/adaptive_rendezvous_controller.hpp"

#include <cmath>
#include <random>
#include <type_traits>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sensing/bearing.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using rendezvous::testing::throws_with;

// ---------------------------------------------------------------------------
// Information structure (Problem 1, Remark 1), enforced by the types.
// ---------------------------------------------------------------------------

// The controller is written against RobotStructure, which has no accessor for the
// true parameters. If someone added one, this would stop compiling.
template <typename T>
concept ExposesTrueParameters = requires(const T& t) {
  t.theta();
};
static_assert(!ExposesTrueParameters<RobotStructure>);
static_assert(ExposesTrueParameters<RobotModel>);  // the concept itself works

// A neighbour measurement holds exactly a_ij, g_ij and gd_ij: adding a field (a
// neighbour position, a distance) breaks this three-way structured binding.
TEST(AdaptiveRendezvousController, MeasurementHoldsOnlyWeightBearingAndRate) {
  auto [a_ij, g_ij, gd_ij] = NeighbourMeasurement{};  // compile-time arity check
  EXPECT_EQ(a_ij, 0.0);
  EXPECT_EQ(g_ij.size() + gd_ij.size(), 0);
}
template <typename T>
concept HasNeighbourPosition = requires(const T& t) {
  t.q_j;
}
|| requires(const T& t) { t.p_j; };
static_assert(!HasNeighbourPosition<NeighbourMeasurement>);

// compute() takes the own state, the measurement list and theta_hat; it cannot be
// handed neighbour positions as a matrix.
static_assert(!std::is_invocable_v<decltype(&AdaptiveRendezvousController::compute),
                                   const AdaptiveRendezvousController&, Eigen::VectorXd, Eigen::MatrixXd,
                                   Eigen::VectorXd>);

TEST(AdaptiveRendezvousController, OutputDoesNotDependOnTheTrueParameters) {
  const auto a = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  const auto b = std::shared_ptr<const RobotModel>(a->with_theta(Eigen::Vector2d(7.0, 0.3)));
  const AdaptiveRendezvousController ca(a, {5.0, 0.5}), cb(b, {5.0, 0.5});
  Eigen::VectorXd x(5);
  x << 0.1, -0.2, 0.7, 0.15, -0.4;
  const std::vector<NeighbourMeasurement> meas{{1.0, Eigen::Vector2d(0.6, 0.8),
                                                Eigen::Vector2d(0.08, -0.06)},
                                               {0.5, Eigen::Vector2d(-1.0, 0.0),
                                                Eigen::Vector2d(0.0, 0.2)}};
  const Eigen::Vector2d theta_hat(0.9, 0.4);
  const auto oa = ca.compute(x, meas, theta_hat);
  const auto ob = cb.compute(x, meas, theta_hat);
  EXPECT_EQ(oa.tau, ob.tau);
  EXPECT_EQ(oa.theta_hat_dot, ob.theta_hat_dot);
}

// ---------------------------------------------------------------------------
// Law (4)-(5) by hand for three planar point masses.
// ---------------------------------------------------------------------------
//
// q1 = (0,0), q2 = (3,0), q3 = (0,4), complete graph, a_ij = 1, k_c = 5, gamma = 0.5,
// qd1 = (1, 0.5), qd2 = (0, 0), qd3 = (0, 1), theta_hat = [2] for all.
// For a point mass without gravity Y(x; a, b) = a, so tau = -k_c s + qd_r + 2 qdd_r.
//
// Robot 1: g12 = (1,0), g13 = (0,1), qd_r = (1,1), s = (0,-0.5)
//   gd12 = (I - g g^T)(qd2 - qd1)/3 = (0, -1/6), gd13 = (I - g g^T)(qd3 - qd1)/4 = (-1/4, 0)
//   qdd_r = (-1/4, -1/6), tau = (0.5, 2.5 + 1 - 1/3), theta_hat_dot = -0.5 qdd_r.s = -1/24
// Robot 2: g21 = (-1,0), g23 = (-0.6,0.8), qd_r = (-1.6,0.8), s = (1.6,-0.8)
//   gd21 = (0, 1/6), gd23 = ((0,1) - 0.8 g23)/5 = (0.096, 0.072)
//   qdd_r = (0.096, 1/6 + 0.072), tau = (-8 - 1.6 + 0.192, 4 + 0.8 + 2 qdd_r_y)
//   theta_hat_dot = -0.5 (0.096 * 1.6 - 0.8 qdd_r_y)
TEST(AdaptiveRendezvousController, MatchesAHandComputedCaseForThreePointMasses) {
  const auto model = std::make_shared<PointMassModel>(PointMassParameters{});
  const AdaptiveRendezvousController ctrl(model, {5.0, 0.5});
  const Eigen::Vector2d q1(0, 0), q2(3, 0), q3(0, 4), v1(1, 0.5), v2(0, 0), v3(0, 1);
  auto meas = [&](const Eigen::Vector2d& qi, const Eigen::Vector2d& vi, const Eigen::Vector2d& qj,
                  const Eigen::Vector2d& vj) {
    const BearingReading r = sense_bearing(qi, qj, vi, vj, 0.0);
    return NeighbourMeasurement{1.0, r.g, r.gd};
  };
  auto state = [](const Eigen::Vector2d& q, const Eigen::Vector2d& v) {
    Eigen::VectorXd x(4);
    x << q, v;
    return x;
  };
  const Eigen::VectorXd theta_hat = Eigen::VectorXd::Constant(1, 2.0);

  const std::vector<NeighbourMeasurement> m1{meas(q1, v1, q2, v2), meas(q1, v1, q3, v3)};
  const ControllerOutput o1 = ctrl.compute(state(q1, v1), m1, theta_hat);
  EXPECT_NEAR(o1.qd_r[0], 1.0, 1e-15);
  EXPECT_NEAR(o1.qd_r[1], 1.0, 1e-15);
  EXPECT_NEAR(o1.qdd_r[0], -0.25, 1e-15);
  EXPECT_NEAR(o1.qdd_r[1], -1.0 / 6.0, 1e-15);
  EXPECT_NEAR(o1.tau[0], 0.5, 1e-14);
  EXPECT_NEAR(o1.tau[1], 3.5 - 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(o1.theta_hat_dot[0], -1.0 / 24.0, 1e-15);
  EXPECT_EQ(o1.active_bearings, 2);

  const std::vector<NeighbourMeasurement> m2{meas(q2, v2, q1, v1), meas(q2, v2, q3, v3)};
  const ControllerOutput o2 = ctrl.compute(state(q2, v2), m2, theta_hat);
  const double qddr_y = 1.0 / 6.0 + 0.072;
  EXPECT_NEAR(o2.qdd_r[0], 0.096, 1e-15);
  EXPECT_NEAR(o2.qdd_r[1], qddr_y, 1e-15);
  EXPECT_NEAR(o2.tau[0], -9.408, 1e-13);
  EXPECT_NEAR(o2.tau[1], 4.8 + 2.0 * qddr_y, 1e-13);
  EXPECT_NEAR(o2.theta_hat_dot[0], -0.5 * (0.096 * 1.6 - 0.8 * qddr_y), 1e-15);

  // Robot 3 by the same formula written out directly.
  const std::vector<NeighbourMeasurement> m3{meas(q3, v3, q1, v1), meas(q3, v3, q2, v2)};
  const ControllerOutput o3 = ctrl.compute(state(q3, v3), m3, theta_hat);
  const Eigen::Vector2d g31(0, -1), g32(0.6, -0.8);
  const Eigen::Vector2d qd_r = g31 + g32;
  const Eigen::Vector2d gd31 = (Eigen::Matrix2d::Identity() - g31 * g31.transpose()) * (v1 - v3) / 4;
  const Eigen::Vector2d gd32 = (Eigen::Matrix2d::Identity() - g32 * g32.transpose()) * (v2 - v3) / 5;
  const Eigen::Vector2d s = v3 - qd_r;
  const Eigen::Vector2d tau = -5.0 * s + qd_r + 2.0 * (gd31 + gd32);
  EXPECT_LT((o3.tau - tau).norm(), 1e-14);
  EXPECT_NEAR(o3.theta_hat_dot[0], -0.5 * (gd31 + gd32).dot(s), 1e-15);
}

// ---------------------------------------------------------------------------
// Law (21) for the unicycle against the law written in head coordinates with (20).
// ---------------------------------------------------------------------------
Eigen::Matrix2d paper_regressor_20(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a[2]), s = std::sin(a[2]);
  const double A = a[0] + b[1] * b[2], B = a[1] - b[0] * b[2];
  Eigen::Matrix2d Y;
  Y << A * c * c + B * s * c, A * s * s - B * s * c, A * s * c + B * s * s, -A * s * c + B * c * c;
  return Y;
}

TEST(AdaptiveRendezvousController, UnicycleLawIsCorollary1InHeadCoordinates) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  p.head_offset = 0.13;
  const auto model = std::make_shared<UnicycleModel>(p);
  const ControllerGains gains{4.0, 0.7};
  const AdaptiveRendezvousController ctrl(model, gains);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd x(5);
    x << U(rng), U(rng), 3 * U(rng), U(rng), 2 * U(rng);
    std::vector<NeighbourMeasurement> meas;
    Eigen::Vector2d pd_r = Eigen::Vector2d::Zero(), pdd_r = Eigen::Vector2d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d g = Eigen::Vector2d(U(rng), U(rng)).normalized();
      const Eigen::Vector2d gd = 0.5 * U(rng) * Eigen::Vector2d(-g[1], g[0]);
      const double a = 0.5 + std::abs(U(rng));
      meas.push_back({a, g, gd});
      pd_r += a * g;
      pdd_r += a * gd;
    }
    const Eigen::Vector2d theta_hat(1.0 + U(rng), 0.5 + U(rng));
    // Head velocity (12) written out.
    const double phi = x[2], v = x[3], w = x[4], l = p.head_offset;
    const Eigen::Vector2d pd(std::cos(phi) * v - l * std::sin(phi) * w,
                             std::sin(phi) * v + l * std::cos(phi) * w);
    const Eigen::Vector2d s = pd - pd_r;
    const Eigen::Matrix2d Y = paper_regressor_20(Eigen::Vector3d(pdd_r[0], pdd_r[1], phi),
                                                 Eigen::Vector3d(pd_r[0], pd_r[1], w));
    const Eigen::Vector2d tau = -gains.k_c * s + pd_r + Y * theta_hat;  // (21)
    const Eigen::Vector2d theta_hat_dot = -gains.gamma * Y.transpose() * s;
    const ControllerOutput out = ctrl.compute(x, meas, theta_hat);
    EXPECT_LT((out.tau - tau).norm(), 1e-12 * (1 + tau.norm()));
    EXPECT_LT((out.theta_hat_dot - theta_hat_dot).norm(), 1e-12 * (1 + theta_hat_dot.norm()));
    // Back to wheel-level inputs (NOTES item 5).
    const Eigen::Vector2d u(std::cos(phi) * tau[0] + std::sin(phi) * tau[1],
                            l * (-std::sin(phi) * tau[0] + std::cos(phi) * tau[1]));
    EXPECT_LT((model->input_from_force(x, out.tau) - u).norm(), 1e-12 * (1 + u.norm()));
  }
}

TEST(AdaptiveRendezvousController, IsolatedRobotPolicies) {
  const auto model = std::make_shared<PointMassModel>(PointMassParameters{});
  Eigen::VectorXd x(4);
  x << 0.0, 0.0, 0.3, -0.2;
  const std::vector<NeighbourMeasurement> none{{1.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()}};
  const Eigen::VectorXd theta_hat = Eigen::VectorXd::Constant(1, 1.0);
  // Default: law (4) as written damps the robot: tau = -k_c qd.
  const AdaptiveRendezvousController damp(model, {5.0, 0.5});
  const auto od = damp.compute(x, none, theta_hat);
  EXPECT_LT((od.tau - (-5.0 * x.tail(2))).norm(), 1e-15);
  EXPECT_EQ(od.active_bearings, 0);
  const AdaptiveRendezvousController zero(model, {5.0, 0.5}, IsolatedPolicy::kZeroForce);
  const auto oz = zero.compute(x, none, theta_hat);
  EXPECT_EQ(oz.tau, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(oz.theta_hat_dot, Eigen::VectorXd::Zero(1));
}

TEST(AdaptiveRendezvousController, RejectsBadInputWithAClearMessage) {
  const auto model = std::make_shared<PointMassModel>(PointMassParameters{});
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] {
        AdaptiveRendezvousController(model, {-1.0, 0.5});
      },
      "k_c must be > 0, got -1"));
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] {
        AdaptiveRendezvousController(model, {1.0, 0.0});
      },
      "gamma must be > 0, got 0"));
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] {
        AdaptiveRendezvousController(nullptr, {1.0, 1.0});
      },
      "robot structure is null"));
  const AdaptiveRendezvousController ctrl(model, {1.0, 1.0});
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  const Eigen::VectorXd th = Eigen::VectorXd::Zero(1);
  const std::vector<NeighbourMeasurement> wrong{{1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { ctrl.compute(x, wrong, th); },
                                           "neighbour 0 bearing must have 2 entries, got g: 3"));
  const std::vector<NeighbourMeasurement> nan{
      {1.0, Eigen::Vector2d(std::nan(""), 0.0), Eigen::Vector2d::Zero()}};
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { ctrl.compute(x, nan, th); },
                                           "neighbour 0 measurement must be finite"));
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { ctrl.compute(x, {}, Eigen::VectorXd::Zero(3)); },
                                           "theta_hat must have 1 entries, got 3"));
}

}  // namespace
}  // namespace rendezvous
