#include <cmath>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/vehicle/velocity_limits.hpp"
#include "rendezvous/vehicle/velocity_tracking_unicycle.hpp"
#include "rendezvous/vehicle/virtual_unicycle.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using rendezvous::testing::throws_with;

TEST(VelocityLimits, ClampsEachComponentToTheBurgerLimits) {
  const VelocityLimits burger;
  EXPECT_EQ(burger.clamp({1.0, -5.0}), Eigen::Vector2d(0.22, -2.84));
  EXPECT_EQ(burger.clamp({0.1, 0.2}), Eigen::Vector2d(0.1, 0.2));
  EXPECT_TRUE(burger.contains({0.22, -2.84}));
  EXPECT_FALSE(burger.contains({0.2201, 0.0}));
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [] {
        VelocityLimits{-1.0, 1.0}.validate();
      },
      "max_linear must be > 0, got -1"));
}

TEST(VirtualUnicycle, StepIsEulerOfEquation10ThenSaturation) {
  const VirtualUnicycle vu({2.0, 0.5, {0.22, 2.84}});
  const Eigen::Vector2d eta(0.1, 0.0), u(1.0, 0.25);
  const Eigen::Vector2d next = vu.step(eta, u, 0.01);
  EXPECT_NEAR(next[0], 0.1 + 0.01 * 1.0 / 2.0, 1e-15);
  EXPECT_NEAR(next[1], 0.01 * 0.25 / 0.5, 1e-15);
  const Eigen::Vector2d saturated = vu.step(eta, Eigen::Vector2d(1e3, -1e3), 0.01);
  EXPECT_EQ(saturated, Eigen::Vector2d(0.22, -2.84));
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { vu.step(eta, u, 0.0); }, "dt must be > 0, got 0"));
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [] {
        VirtualUnicycle({0.0, 1.0, {}});
      },
      "mass must be > 0, got 0"));
}

TEST(VelocityTrackingUnicycle, LagTracksTheClampedCommand) {
  VelocityTrackingUnicycle::Parameters p;
  p.time_constant = 0.2;
  const VelocityTrackingUnicycle robot(p);
  Eigen::Matrix<double, 5, 1> x;
  x << 0.0, 0.0, 0.3, 0.1, 0.0;
  const auto dx = robot.derivative(x, Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(dx[0], 0.1 * std::cos(0.3), 1e-15);  // (9)
  EXPECT_NEAR(dx[1], 0.1 * std::sin(0.3), 1e-15);
  EXPECT_NEAR(dx[3], (0.22 - 0.1) / 0.2, 1e-15);  // towards the clamped command
  EXPECT_NEAR(dx[4], (1.0 - 0.0) / 0.2, 1e-15);
}

TEST(VelocityTrackingUnicycle, HeadPointMatchesTheUnicycleModel) {
  const UnicycleModel model(UnicycleParameters::turtlebot3_burger());
  VelocityTrackingUnicycle::Parameters p;
  p.head_offset = model.parameters().head_offset;
  const VelocityTrackingUnicycle robot(p);
  Eigen::Matrix<double, 5, 1> x;
  x << 0.4, -1.0, 2.1, 0.15, -0.7;
  EXPECT_LT((robot.head_point(x) - model.q(x)).norm(), 1e-15);
  EXPECT_LT((robot.head_velocity(x) - model.qd(x)).norm(), 1e-15);
}

TEST(VelocityTrackingUnicycle, OffsetsModelAWheelSpeedBias) {
  VelocityTrackingUnicycle::Parameters p;
  p.time_constant = 0.0;
  p.linear_offset = 0.01;
  const VelocityTrackingUnicycle robot(p);
  EXPECT_NEAR(robot.exact_velocity({0.5, 0.0})[0], 0.23, 1e-15);
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [] {
        VelocityTrackingUnicycle::Parameters bad;
        bad.head_offset = 0.0;
        VelocityTrackingUnicycle{bad};
      },
      "head_offset (l) must be non-zero, got 0"));
}

}  // namespace
}  // namespace rendezvous
