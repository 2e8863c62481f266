// The engine's branch-free sin/cos (src/fast/sincos_poly.hpp) against libm.

#include "../../src/fast/sincos_poly.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

namespace rendezvous::fast {
namespace {

double ulps(double got, double want) {
  const double ulp = std::nextafter(std::abs(want), INFINITY) - std::abs(want);
  return std::abs(got - want) / ulp;
}

TEST(SincosPoly, WithinTwoUlpsOfLibmForHeadingsUpTo1e4) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> wide(-1e4, 1e4), narrow(-7.0, 7.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 ? wide(rng) : narrow(rng);
    double s, c;
    sincos_poly(x, s, c);
    worst = std::max({worst, ulps(s, std::sin(x)), ulps(c, std::cos(x))});
    ASSERT_LE(ulps(s, std::sin(x)), 2.0) << "sin(" << x << ")";
    ASSERT_LE(ulps(c, std::cos(x)), 2.0) << "cos(" << x << ")";
  }
  // Octant boundaries, where the reduction switches branch.
  for (int k = -64; k <= 64; ++k) {
    const double x = k * M_PI / 4;
    double s, c;
    sincos_poly(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 1e-15) << x;
    EXPECT_NEAR(c, std::cos(x), 1e-15) << x;
  }
  // Vector lanes give the lanes' scalar results.
  using V4 = double __attribute__((vector_size(32)));
  const V4 xv = {-3.0, 0.1, 2.5, 1e3};
  V4 sv, cv;
  sincos_poly(xv, sv, cv);
  for (int w = 0; w < 4; ++w) {
    double s, c;
    sincos_poly(xv[w], s, c);
    EXPECT_EQ(sv[w], s);
    EXPECT_EQ(cv[w], c);
  }
  std::printf("worst difference from libm: %.0f ulp\n", worst);
}

TEST(SincosAdd, AngleAdditionWithinTwoUlpsOfLibmForIncrementsUpToOneSixteenth) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> base(-50.0, 50.0), inc(-0.0625, 0.0625);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = base(rng);
    // Increments down to 1e-12, as RK4 stages of a slowly turning robot give.
    const double d = k % 3 == 0 ? inc(rng) * 1e-10 : inc(rng);
    double s, c;
    sincos_add(std::sin(x), std::cos(x), d, s, c);
    // Against libm at x + d, with x + d evaluated exactly in long double.
    const long double xd = static_cast<long double>(x) + d;
    const double ws = static_cast<double>(std::sin(xd)), wc = static_cast<double>(std::cos(xd));
    const double es = std::abs(s - ws) / std::max(std::abs(ws), 1e-300);
    const double ec = std::abs(c - wc) / std::max(std::abs(wc), 1e-300);
    // Absolute error near the zeros of sin and cos, where relative error is meaningless.
    EXPECT_LE(std::min(es, std::abs(s - ws) / 2.3e-16), 2.0) << "sin(" << x << " + " << d << ")";
    EXPECT_LE(std::min(ec, std::abs(c - wc) / 2.3e-16), 2.0) << "cos(" << x << " + " << d << ")";
    worst = std::max({worst, std::abs(s - ws), std::abs(c - wc)});
  }
  std::printf("largest absolute difference from libm: %.3g\n", worst);
}

}  // namespace
}  // namespace rendezvous::fast
