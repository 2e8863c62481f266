#include "rendezvous/sensing/bearing_rate_estimator.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

Eigen::Vector2d unit(double a) { return {std::cos(a), std::sin(a)}; }

TEST(BearingRateEstimator, UnfilteredDifferenceOfARotatingBearingApproachesTheRate) {
  const double T = 1e-3, w = 0.5;
  const BearingRateEstimator est(T, 0.0);
  BearingRateState st;
  EXPECT_EQ(est.update(st, unit(0.0)), Eigen::Vector2d::Zero());  // first sample
  Eigen::VectorXd gd;
  for (int k = 1; k <= 100; ++k) gd = est.update(st, unit(w * k * T));
  // exact rate w * perp(g); backward difference error O(T)
  const Eigen::Vector2d exact = w * Eigen::Vector2d(-std::sin(w * 0.1), std::cos(w * 0.1));
  EXPECT_NEAR((gd - exact).norm(), 0.0, w * w * T);
}

TEST(BearingRateEstimator, LowPassConvergesToAConstantRateWithTheDocumentedCoefficient) {
  const double T = 0.02, fc = 2.0;
  const BearingRateEstimator est(T, fc);
  EXPECT_NEAR(est.smoothing(), T / (T + 1.0 / (2.0 * M_PI * fc)), 1e-15);
  BearingRateState st;
  const double w = 0.3;
  Eigen::VectorXd gd;
  for (int k = 0; k <= 500; ++k) gd = est.update(st, unit(w * k * T));
  const double a = w * 500 * T;
  // difference quotient of a unit rotation: chord length 2 sin(wT/2)/T
  const double mag = 2.0 * std::sin(w * T / 2) / T;
  // a rotating input: the filter's gain |H(e^{jwT})| = a / |1 - (1 - a) e^{-jwT}|
  const double al = est.smoothing();
  const double gain = al / std::hypot(1.0 - (1.0 - al) * std::cos(w * T), (1.0 - al) * std::sin(w * T));
  EXPECT_NEAR(gd.norm(), mag * gain, 1e-6);
  EXPECT_NEAR(gd.normalized().dot(Eigen::Vector2d(-std::sin(a), std::cos(a))), 1.0, 1e-3);
}

TEST(BearingRateEstimator, ZeroBearingResets) {
  const BearingRateEstimator est(0.01, 0.0);
  BearingRateState st;
  est.update(st, unit(0.0));
  est.update(st, unit(0.1));
  EXPECT_GT(st.gd.norm(), 0.0);
  EXPECT_EQ(est.update(st, Eigen::Vector2d::Zero()), Eigen::Vector2d::Zero());
  EXPECT_FALSE(st.has_prev);
  EXPECT_EQ(est.update(st, unit(0.5)), Eigen::Vector2d::Zero());
}

TEST(BearingRateEstimator, RejectsBadSettings) {
  try {
    BearingRateEstimator(0.0, 1.0);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "BearingRateEstimator: period must be > 0, got 0");
  }
  EXPECT_THROW(BearingRateEstimator(0.01, -1.0), InvalidArgument);
}

}  // namespace
}  // namespace rendezvous
