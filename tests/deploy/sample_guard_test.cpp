// The boundary checks (sample_guard.hpp), rule by rule; cores_test.cpp has them in the cores.
#include "rendezvous_deploy/sample_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rd = rendezvous::deploy;
using V = rd::SampleVerdict;

namespace {
rd::PoseSample pose_at(double stamp, double x, double y, double yaw) {
  rd::PoseSample p;
  p.stamp = stamp;
  p.position = {x, y, 0.0};
  p.orientation = {0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)};
  return p;
}
}  // namespace

TEST(SampleGuard, StampWindowAroundTheReceiversClock) {
  rd::BoundaryLimits l;
  l.max_future = 0.5;
  l.max_age = 2.0;
  EXPECT_EQ(rd::check_stamp(l, 100.0, 100.0), V::kAccepted);
  EXPECT_EQ(rd::check_stamp(l, 100.5, 100.0), V::kAccepted);  // exactly max_future ahead
  EXPECT_EQ(rd::check_stamp(l, 100.51, 100.0), V::kFutureStamp);
  EXPECT_EQ(rd::check_stamp(l, 98.0, 100.0), V::kAccepted);  // exactly max_age behind
  EXPECT_EQ(rd::check_stamp(l, 97.99, 100.0), V::kOldStamp);
  EXPECT_EQ(rd::check_stamp(l, 0.0, 1.7e9), V::kOldStamp);  // an unset stamp (sec 0)
  EXPECT_EQ(rd::check_stamp(l, NAN, 100.0), V::kNonFinite);
  EXPECT_EQ(rd::check_stamp(l, INFINITY, 100.0), V::kNonFinite);
}

TEST(SampleGuard, OrderAgainstTheLastAcceptedStamp) {
  EXPECT_EQ(rd::check_order(std::nullopt, 5.0), V::kAccepted);
  EXPECT_EQ(rd::check_order(5.0, 5.0), V::kDuplicate);
  EXPECT_EQ(rd::check_order(5.0, 4.999), V::kReordered);
  EXPECT_EQ(rd::check_order(5.0, 5.001), V::kAccepted);
}

TEST(SampleGuard, QuaternionNormWithinTheTolerance) {
  rd::BoundaryLimits l;
  l.unit_tolerance = 0.01;
  const double s = std::sin(0.35), c = std::cos(0.35);
  EXPECT_EQ(rd::check_quaternion(l, {0, 0, s, c}), V::kAccepted);
  EXPECT_EQ(rd::check_quaternion(l, {0, 0, 1.009 * s, 1.009 * c}), V::kAccepted);  // |q| = 1.009
  EXPECT_EQ(rd::check_quaternion(l, {0, 0, 1.011 * s, 1.011 * c}), V::kNonUnitQuaternion);
  EXPECT_EQ(rd::check_quaternion(l, {0, 0, 0.98 * s, 0.98 * c}), V::kNonUnitQuaternion);
  EXPECT_EQ(rd::check_quaternion(l, {0, 0, 0, 0}), V::kNonUnitQuaternion);  // an unset orientation
  EXPECT_EQ(rd::check_quaternion(l, {0.5, 0.5, 0.5, 0.5}), V::kAccepted);   // unit, not planar
  EXPECT_EQ(rd::check_quaternion(l, {0, 0, NAN, 1}), V::kNonFinite);
}

TEST(SampleGuard, BearingsOfUnitLengthAndBoundedRates) {
  rd::BoundaryLimits l;
  l.unit_tolerance = 0.01;
  l.max_rate = 50.0;
  EXPECT_EQ(rd::check_bearing(l, {0.6, 0.8}, {0.8, -0.6}, true), V::kAccepted);
  EXPECT_EQ(rd::check_bearing(l, {0.6 * 1.02, 0.8 * 1.02}, {0, 0}, true), V::kOutOfRange);  // |g| = 1.02
  EXPECT_EQ(rd::check_bearing(l, {1e300, 0}, {0, 0}, true), V::kOutOfRange);
  EXPECT_EQ(rd::check_bearing(l, {1, 0}, {0, 50.0}, true), V::kAccepted);
  EXPECT_EQ(rd::check_bearing(l, {1, 0}, {0, 50.1}, true), V::kOutOfRange);
  EXPECT_EQ(rd::check_bearing(l, {0, 0}, {0, 0}, false), V::kAccepted);  // unused: only finite
  EXPECT_EQ(rd::check_bearing(l, {0, NAN}, {0, 0}, false), V::kNonFinite);
  EXPECT_EQ(rd::check_bearing(l, {1, 0}, {INFINITY, 0}, true), V::kNonFinite);
}

TEST(SampleGuard, JumpAboveMaxSpeedTimesDtPlusSlack) {
  rd::BoundaryLimits l;
  l.max_speed = 0.5;
  l.jump_slack = 0.05;
  // Reach after 0.1 s: 0.5 * 0.1 + 0.05 = 0.1 m.
  EXPECT_EQ(rd::check_jump(l, {1, 1}, 10.0, {1.059, 1.079}, 10.1), V::kAccepted);        // |d| = 0.0986
  EXPECT_EQ(rd::check_jump(l, {1, 1}, 10.0, {1.061, 1.081}, 10.1), V::kImpossibleJump);  // |d| = 0.1014
  EXPECT_EQ(rd::check_jump(l, {1, 1}, 10.0, {1.0, 1.0999}, 10.1), V::kAccepted);
  EXPECT_EQ(rd::check_jump(l, {1, 1}, 10.0, {1.0, 1.1001}, 10.1), V::kImpossibleJump);
  EXPECT_EQ(rd::check_jump(l, {0, 0}, 10.0, {2.0, 0.0}, 14.0), V::kAccepted);  // 2 m in 4 s
}

TEST(SampleGuard, YawOfAQuaternion) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.4, 2.5}) {
    EXPECT_NEAR(pose_at(0, 0, 0, yaw).yaw(), yaw, 1e-12);
  }
}

TEST(SampleGuard, PoseRulesInOrderAndARelocatedRobotIsReacquired) {
  const rd::BoundaryLimits l;  // max_speed 1 m/s, slack 0.05 m: 0.06 m in 10 ms
  rd::PoseStream st;
  auto admit = [&](const rd::PoseSample& p, bool fresh = true) {
    return rd::admit_pose(l, st, p, fresh, 10.0);
  };
  auto a = admit(pose_at(10.0, 0, 0, 0));
  EXPECT_EQ(a.verdict, V::kAccepted);
  EXPECT_TRUE(a.restarted);  // the first pose
  EXPECT_EQ(admit(pose_at(10.01, NAN, 0, 0)).verdict, V::kNonFinite);
  auto q = pose_at(10.01, 0, 0, 0);
  q.orientation *= 1.5;
  EXPECT_EQ(admit(q).verdict, V::kNonUnitQuaternion);
  EXPECT_EQ(admit(pose_at(20.0, 0, 0, 0)).verdict, V::kFutureStamp);
  EXPECT_EQ(admit(pose_at(10.0, 0, 0, 0)).verdict, V::kDuplicate);
  a = admit(pose_at(10.01, 0.001, 0, 0));
  EXPECT_EQ(a.verdict, V::kAccepted);
  EXPECT_FALSE(a.restarted);
  // A lone spoofed pose between the robot's own is refused each time.
  EXPECT_EQ(admit(pose_at(10.02, 3.0, 0, 0)).verdict, V::kImpossibleJump);
  EXPECT_EQ(admit(pose_at(10.03, 0.003, 0, 0)).verdict, V::kAccepted);
  EXPECT_EQ(admit(pose_at(10.04, 3.0, 0, 0)).verdict, V::kImpossibleJump);
  EXPECT_EQ(admit(pose_at(10.05, 0.005, 0, 0)).verdict, V::kAccepted);
  EXPECT_EQ(st.position[0], 0.005);
  // Put down 3 m away: refused at the first pose there, re-acquired at the second.
  EXPECT_EQ(admit(pose_at(10.06, 3.0, 0, 0)).verdict, V::kImpossibleJump);
  a = admit(pose_at(10.07, 3.001, 0, 0));
  EXPECT_EQ(a.verdict, V::kAccepted);
  EXPECT_TRUE(a.restarted);
  // After a stale gap the next pose starts the stream afresh; order still holds.
  EXPECT_EQ(admit(pose_at(9.0, 50.0, 0, 0), false).verdict, V::kReordered);
  a = admit(pose_at(10.5, 50.0, 0, 0), false);
  EXPECT_EQ(a.verdict, V::kAccepted);
  EXPECT_TRUE(a.restarted);
}

TEST(SampleGuard, CommandsAndRelocations) {
  const rd::BoundaryLimits l;
  EXPECT_EQ(rd::check_command(l, {0.1, 0.2}, std::nullopt, std::nullopt, 50.0), V::kAccepted);
  EXPECT_EQ(rd::check_command(l, {NAN, 0.2}, std::nullopt, std::nullopt, 50.0), V::kNonFinite);
  EXPECT_EQ(rd::check_command(l, {0.1, 0.2}, 50.0, 49.9, 50.0), V::kAccepted);
  EXPECT_EQ(rd::check_command(l, {0.1, 0.2}, 49.9, 49.9, 50.0), V::kDuplicate);
  EXPECT_EQ(rd::check_command(l, {0.1, 0.2}, 80.0, std::nullopt, 50.0), V::kFutureStamp);
  EXPECT_EQ(rd::check_command(l, {0.1, 0.2}, 10.0, std::nullopt, 50.0), V::kOldStamp);
  const std::vector<std::string> robots{"a", "b"};
  EXPECT_EQ(rd::check_relocate(robots, "b", {1, 2, 0.5}), V::kAccepted);
  EXPECT_EQ(rd::check_relocate(robots, "c", {1, 2, 0.5}), V::kUnknownRobot);
  EXPECT_EQ(rd::check_relocate(robots, "a", {1, INFINITY, 0.5}), V::kNonFinite);
}

TEST(SampleGuard, CounterPerReasonAndLogThrottle) {
  rd::RejectionCounter c;
  EXPECT_EQ(c.summary(), "");
  EXPECT_EQ(c.add(V::kAccepted), 0u);
  EXPECT_EQ(c.add(V::kNonFinite), 1u);
  EXPECT_EQ(c.add(V::kFutureStamp), 1u);
  EXPECT_EQ(c.add(V::kNonFinite), 2u);
  EXPECT_EQ(c.count(V::kNonFinite), 2u);
  EXPECT_EQ(c.total(), 3u);
  EXPECT_EQ(c.summary(), "non_finite=2 future_stamp=1");
  EXPECT_TRUE(rd::RejectionCounter::worth_logging(20));
  EXPECT_FALSE(rd::RejectionCounter::worth_logging(21));
  EXPECT_TRUE(rd::RejectionCounter::worth_logging(200));
}
