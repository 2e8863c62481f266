#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "rendezvous/safety/laser_scan.hpp"

namespace rendezvous {
namespace {

LaserScan four_beams() {
  LaserScan scan;
  scan.angle_min = 0.0f;
  scan.angle_increment = static_cast<float>(M_PI / 2.0);
  scan.angle_max = static_cast<float>(3.0 * M_PI / 2.0);
  scan.range_min = 0.12f;
  scan.range_max = 3.5f;
  const float inf = std::numeric_limits<float>::infinity();
  scan.ranges = {1.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN()};
  return scan;
}

TEST(LaserScan, MeasurementsFollowRep117) {
  LaserScan scan = four_beams();
  EXPECT_TRUE(scan.is_measurement(0));
  EXPECT_FALSE(scan.is_measurement(1));  // +inf: no return
  EXPECT_FALSE(scan.is_measurement(2));  // -inf: too close
  EXPECT_FALSE(scan.is_measurement(3));  // NaN
  scan.ranges[0] = 0.1f;                 // below range_min
  EXPECT_FALSE(scan.is_measurement(0));
  scan.ranges[0] = 3.6f;  // above range_max
  EXPECT_FALSE(scan.is_measurement(0));
  EXPECT_NEAR(scan.beam_angle(3), 3.0 * M_PI / 2.0, 1e-6);
}

TEST(LaserScan, PointsComeFromMeasurementsAndTooCloseReadings) {
  const auto points = scan_points(four_beams());
  ASSERT_EQ(points.size(), 2u);  // the +inf and NaN beams give none
  EXPECT_NEAR(points[0].position.x(), 1.0, 1e-7);
  EXPECT_NEAR(points[0].position.y(), 0.0, 1e-7);
  EXPECT_FALSE(points[0].too_close);
  // Beam 2 points backwards (pi); a -inf reading is placed at range_min.
  EXPECT_NEAR(points[1].position.x(), -0.12, 1e-7);
  EXPECT_NEAR(points[1].position.y(), 0.0, 1e-6);
  EXPECT_TRUE(points[1].too_close);
}

}  // namespace
}  // namespace rendezvous
