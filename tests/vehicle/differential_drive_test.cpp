// DifferentialDrive (include/rendezvous/vehicle/differential_drive.hpp).

#include "rendezvous/vehicle/differential_drive.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace rendezvous {
namespace {

TEST(DifferentialDrive, WheelSpeedsOfTheBurger) {
  const DifferentialDrive d;  // r = 0.033 m, L = 0.160 m
  const Eigen::Vector2d w = d.wheel_speeds(Eigen::Vector2d(0.22, 0.0));
  EXPECT_DOUBLE_EQ(w[0], 0.22 / 0.033);
  EXPECT_DOUBLE_EQ(w[1], 0.22 / 0.033);
  // A turn on the spot at 2.84 rad/s: each wheel at omega L / (2 r).
  const Eigen::Vector2d s = d.wheel_speeds(Eigen::Vector2d(0.0, 2.84));
  EXPECT_DOUBLE_EQ(s[1], 2.84 * 0.160 / (2 * 0.033));
  EXPECT_DOUBLE_EQ(s[0], -s[1]);
}

TEST(DifferentialDrive, BodyVelocityInvertsWheelSpeeds) {
  const DifferentialDrive d{0.05, 0.3};
  for (const Eigen::Vector2d eta : {Eigen::Vector2d(0.1, 0.5), Eigen::Vector2d(-0.2, 1.3)}) {
    EXPECT_TRUE(d.body_velocity(d.wheel_speeds(eta)).isApprox(eta, 1e-14));
  }
}

TEST(DifferentialDrive, RejectsNonPositiveGeometry) {
  EXPECT_EQ(testing::error_of([] {
              DifferentialDrive{0.0, 0.16}.validate();
            }),
            "DifferentialDrive: wheel_radius must be finite and > 0, got 0");
}

}  // namespace
}  // namespace rendezvous
