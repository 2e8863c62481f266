#include "rendezvous/sensing/bearing_noise.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(BearingNoise, ZeroSigmaReturnsTheBearingBitForBitAndDrawsNothing) {
  NoiseStream a(7), b(7);
  const Eigen::Vector2d g(0.6, 0.8);
  const Eigen::VectorXd out = perturb_bearing(g, 0.0, a);
  EXPECT_EQ(out[0], g[0]);
  EXPECT_EQ(out[1], g[1]);
  EXPECT_EQ(a.uniform(), b.uniform());  // the stream did not advance
}

TEST(BearingNoise, ZeroBearingStaysZero) {
  NoiseStream s(1);
  EXPECT_EQ(perturb_bearing(Eigen::Vector2d::Zero(), 0.1, s), Eigen::Vector2d::Zero());
}

TEST(BearingNoise, PlanarAngleErrorHasTheRequestedStdAndUnitLength) {
  for (double sigma_deg : {1.0, 5.0, 10.0}) {
    SCOPED_TRACE(sigma_deg);
    NoiseStream s(derive_seed(42, 1, 2, 3));
    const int n = 40000;
    double sum = 0.0, sum2 = 0.0, max_len_err = 0.0;
    for (int k = 0; k < n; ++k) {
      const double th = 0.001 * k;  // bearings all around the circle
      const Eigen::Vector2d g(std::cos(th), std::sin(th));
      const Eigen::VectorXd p = perturb_bearing(g, sigma_deg * kDeg, s);
      max_len_err = std::max(max_len_err, std::abs(p.norm() - 1.0));
      const double err = std::atan2(g[0] * p[1] - g[1] * p[0], g.dot(p));
      sum += err;
      sum2 += err * err;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_LT(max_len_err, 1e-14);
    // std of the sample std is sigma / sqrt(2n) ~ 0.35 %; allow 2 %.
    EXPECT_NEAR(sd / (sigma_deg * kDeg), 1.0, 0.02);
    EXPECT_NEAR(mean / (sigma_deg * kDeg), 0.0, 0.03);
  }
}

TEST(BearingNoise, SpatialNoiseStaysUnitAndTangentStdMatches) {
  NoiseStream s(9);
  const Eigen::Vector3d g = Eigen::Vector3d(1, 2, 2) / 3.0;
  const double sigma = 3.0 * kDeg;
  double sum2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd p = perturb_bearing(g, sigma, s);
    ASSERT_NEAR(p.norm(), 1.0, 1e-14);
    const double ang = std::acos(std::clamp(g.dot(p), -1.0, 1.0));
    sum2 += ang * ang;
  }
  // Two tangent directions of std sigma: E[angle^2] = 2 sigma^2.
  EXPECT_NEAR(std::sqrt(sum2 / n) / (std::sqrt(2.0) * sigma), 1.0, 0.02);
}

TEST(BearingNoise, StreamsAreDeterministicAndDistinct) {
  NoiseStream a(derive_seed(1, 2, 0, 1)), b(derive_seed(1, 2, 0, 1)), c(derive_seed(1, 2, 1, 0));
  for (int k = 0; k < 10; ++k) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    EXPECT_NE(x, c.normal());
  }
  // Golden values: the draws do not depend on the standard library.
  NoiseStream g(12345);
  EXPECT_EQ(g.uniform(), static_cast<double>(std::mt19937_64(12345)() >> 11) * 0x1.0p-53);
}

TEST(BearingNoise, NormalDrawHasUnitVariance) {
  NoiseStream s(3);
  double sum = 0, sum2 = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double x = s.normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
}

TEST(BearingNoise, RotateBearingIsAPlanarRotation) {
  const Eigen::VectorXd r = rotate_bearing(Eigen::Vector2d(1, 0), std::numbers::pi / 2);
  EXPECT_NEAR(r[0], 0.0, 1e-15);
  EXPECT_NEAR(r[1], 1.0, 1e-15);
  const Eigen::Vector3d g(0.0, 0.6, 0.8);
  const Eigen::VectorXd r3 = rotate_bearing(g, 0.3);
  EXPECT_NEAR(r3.norm(), 1.0, 1e-15);
  EXPECT_EQ(r3[2], 0.8);
}

}  // namespace
}  // namespace rendezvous
