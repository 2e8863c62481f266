#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/safety/lidar.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using rendezvous::testing::throws_with;
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;

/// Range to a disc along a ray at angle theta from a sensor at the origin, for a disc
/// at distance d on the ray's axis theta = 0: d cos(theta) - sqrt(r^2 - d^2 sin^2(theta)).
double axial_range(double d, double r, double theta) {
  return d * std::cos(theta) - std::sqrt(r * r - d * d * std::sin(theta) * std::sin(theta));
}

/// Independent oracle: march along the ray until inside some disc, then bisect.
double marched_range(const Pose2d& pose, double angle, const std::vector<Disc>& discs,
                     double range_max) {
  const Eigen::Vector2d s(pose.x, pose.y),
      u(std::cos(pose.heading + angle), std::sin(pose.heading + angle));
  const auto inside = [&](double t) {
    for (const Disc& d : discs)
      if ((s + t * u - d.centre).norm() < d.radius) return true;
    return false;
  };
  const double step = 1e-3;
  for (double t = step; t <= range_max + step; t += step) {
    if (!inside(t)) continue;
    double lo = t - step, hi = t;
    for (int k = 0; k < 60; ++k) ((inside(0.5 * (lo + hi))) ? hi : lo) = 0.5 * (lo + hi);
    return hi;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(LidarModel, Lds01GeometryMapsOntoLaserScan) {
  const LidarModel lidar(LidarModel::lds01());
  const LaserScan scan = lidar.empty_scan();
  EXPECT_EQ(scan.num_beams(), 360u);
  EXPECT_FLOAT_EQ(scan.angle_min, 0.0f);
  EXPECT_FLOAT_EQ(scan.angle_increment, static_cast<float>(kDegree));
  EXPECT_FLOAT_EQ(scan.angle_max, static_cast<float>(359.0 * kDegree));
  EXPECT_FLOAT_EQ(scan.range_min, 0.12f);
  EXPECT_FLOAT_EQ(scan.range_max, 3.5f);
  EXPECT_FLOAT_EQ(scan.scan_time, 0.2f);
  for (float r : scan.ranges) EXPECT_EQ(r, std::numeric_limits<float>::infinity());
}

TEST(LidarModel, RangesToOneDiscMatchTheChordFormula) {
  const LidarModel lidar(LidarModel::lds01());
  // Disc 1.2 m straight ahead of a sensor at (0.5, -0.3) looking along +y.
  const Pose2d pose{0.5, -0.3, kPi / 2.0};
  const std::vector<Disc> discs = {{{0.5, 0.9}, 0.2}};
  const LaserScan scan = lidar.scan(pose, discs);
  const double half_width = std::asin(0.2 / 1.2);
  int hits = 0;
  for (int i = 0; i < 360; ++i) {
    const double theta = std::remainder(i * kDegree, 2.0 * kPi);  // wraps at beam 0
    if (std::abs(theta) < half_width) {
      ++hits;
      EXPECT_NEAR(scan.ranges[i], axial_range(1.2, 0.2, theta), 1e-6) << "beam " << i;
    } else {
      EXPECT_EQ(scan.ranges[i], std::numeric_limits<float>::infinity()) << "beam " << i;
    }
  }
  // Beams -9..9 degrees (half-width 9.59 degrees), straddling the wrap at beam 0.
  EXPECT_EQ(hits, 19);
  EXPECT_GT(scan.ranges[359], 1.0f);
  EXPECT_NEAR(scan.ranges[0], 1.0, 1e-6);
}

TEST(LidarModel, ANearDiscOccludesAFarOne) {
  const LidarModel lidar(LidarModel::lds01());
  const std::vector<Disc> discs = {{{1.5, 0.0}, 0.5}, {{0.5, 0.0}, 0.1}};
  const LaserScan scan = lidar.scan({}, discs);
  EXPECT_NEAR(scan.ranges[0], 0.4, 1e-6);                                   // near disc
  EXPECT_NEAR(scan.ranges[11], axial_range(0.5, 0.1, 11 * kDegree), 1e-6);  // still the near one
  EXPECT_NEAR(scan.ranges[15], axial_range(1.5, 0.5, 15 * kDegree), 1e-6);  // past it: the far one
  EXPECT_NEAR(scan.ranges[345], axial_range(1.5, 0.5, 15 * kDegree), 1e-6);
}

TEST(LidarModel, OutOfRangeAndTooCloseFollowRep117) {
  const LidarModel lidar(LidarModel::lds01());
  const float inf = std::numeric_limits<float>::infinity();
  // Surface at 3.6 m: beyond range_max, no return.
  std::vector<Disc> far = {{{3.7, 0.0}, 0.1}};
  for (float r : lidar.scan({}, far).ranges) EXPECT_EQ(r, inf);
  // Surface at 3.4 m: a return.
  far[0].centre.x() = 3.5;
  EXPECT_NEAR(lidar.scan({}, far).ranges[0], 3.4, 1e-6);
  // Surface at 0.05 m: closer than range_min, -inf on the beams that hit it.
  const std::vector<Disc> near = {{{0.15, 0.0}, 0.1}};
  const LaserScan close = lidar.scan({}, near);
  EXPECT_EQ(close.ranges[0], -inf);
  EXPECT_EQ(close.ranges[180], inf);
  // Sensor inside a body: -inf everywhere.
  const std::vector<Disc> around = {{{0.05, 0.0}, 0.1}};
  for (float r : lidar.scan({}, around).ranges) EXPECT_EQ(r, -inf);
}

TEST(LidarModel, RandomScenesMatchARayMarchingOracle) {
  LidarModel::Parameters p = LidarModel::lds01();
  p.angle_min = -kPi;  // a second beam layout: the wrap is behind the sensor
  const LidarModel lidar(p);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> xy(-2.5, 2.5), radius(0.05, 0.3), angle(-kPi, kPi);
  for (int scene = 0; scene < 8; ++scene) {
    std::vector<Disc> discs;
    for (int k = 0; k < 6; ++k) discs.push_back({{xy(rng), xy(rng)}, radius(rng)});
    const Pose2d pose{0.3 * xy(rng), 0.3 * xy(rng), angle(rng)};
    bool inside = false;
    for (const Disc& d : discs)
      inside |= (d.centre - Eigen::Vector2d(pose.x, pose.y)).norm() <= d.radius;
    if (inside) continue;
    const LaserScan scan = lidar.scan(pose, discs);
    for (int i = 0; i < 360; ++i) {
      const double oracle = marched_range(pose, scan.beam_angle(i), discs, p.range_max);
      const float r = scan.ranges[i];
      if (oracle > p.range_max) {
        EXPECT_EQ(r, std::numeric_limits<float>::infinity()) << "scene " << scene << " beam " << i;
      } else if (oracle < p.range_min) {
        EXPECT_EQ(r, -std::numeric_limits<float>::infinity()) << "scene " << scene << " beam " << i;
      } else {
        EXPECT_NEAR(r, oracle, 1e-5) << "scene " << scene << " beam " << i;
      }
    }
  }
}

TEST(LidarModel, BadParametersAndDiscsAreNamed) {
  LidarModel::Parameters p = LidarModel::lds01();
  p.range_max = 0.1;
  EXPECT_TRUE(
      throws_with<InvalidArgument>([&] { LidarModel{p}; }, "range_max must be finite and > range_min"));
  p = LidarModel::lds01();
  p.num_beams = 0;
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { LidarModel{p}; }, "num_beams must be > 0, got 0"));
  const LidarModel lidar(LidarModel::lds01());
  const std::vector<Disc> bad = {{{1.0, 0.0}, 0.0}};
  EXPECT_TRUE(
      throws_with<InvalidArgument>([&] { lidar.scan({}, bad); }, "disc radius must be > 0, got 0"));
}

}  // namespace
}  // namespace rendezvous
