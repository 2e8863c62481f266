#include "rendezvous/sim/integrators.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

// Harmonic oscillator y'' = -y, exact solution (cos t, -sin t).
const OdeRhs kOscillator = [](double, const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
  dy[0] = y[1];
  dy[1] = -y[0];
};

double rk4_error(double h) {
  Rk4Stepper rk4;
  Eigen::VectorXd y(2), y_new(2);
  y << 1.0, 0.0;
  const int n = static_cast<int>(std::lround(2.0 / h));
  for (int k = 0; k < n; ++k) {
    rk4.step(kOscillator, k * h, y, h, y_new);
    y.swap(y_new);
  }
  return std::hypot(y[0] - std::cos(2.0), y[1] + std::sin(2.0));
}

TEST(Rk4Stepper, ConvergesAtFourthOrder) {
  const double e1 = rk4_error(0.02), e2 = rk4_error(0.01);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.1);
}

TEST(DormandPrince54Stepper, ReachesTheRequestedTolerance) {
  for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    DormandPrince54Stepper dp;
    Eigen::VectorXd y(2), y_new(2);
    y << 1.0, 0.0;
    double t = 0.0, h = 1e-3;
    int steps = 0;
    while (t < 10.0) {
      h = std::min(h, 10.0 - t);
      const double err = dp.step(kOscillator, t, y, h, y_new, rtol, rtol * 1e-3);
      if (err > 1.0) {
        h *= DormandPrince54Stepper::step_factor(err);
        continue;
      }
      dp.accept();
      t += h;
      y.swap(y_new);
      h *= DormandPrince54Stepper::step_factor(err);
      ++steps;
    }
    const double global = std::hypot(y[0] - std::cos(10.0), y[1] + std::sin(10.0));
    // Global error grows with the number of steps; 100x the local tolerance is ample
    // over 10 s and still fails for a wrong coefficient (which gives O(h^2) error).
    EXPECT_LT(global, 100.0 * rtol) << "rtol " << rtol << " steps " << steps;
  }
}

TEST(DormandPrince54Stepper, FifthOrderSolutionConvergesAtFifthOrder) {
  auto err = [](double h) {
    DormandPrince54Stepper dp;
    Eigen::VectorXd y(2), y_new(2);
    y << 1.0, 0.0;
    const int n = static_cast<int>(std::lround(2.0 / h));
    for (int k = 0; k < n; ++k) {
      dp.step(kOscillator, k * h, y, h, y_new, 1.0, 1.0);
      dp.accept();
      y.swap(y_new);
    }
    return std::hypot(y[0] - std::cos(2.0), y[1] + std::sin(2.0));
  };
  EXPECT_NEAR(std::log2(err(0.1) / err(0.05)), 5.0, 0.3);
}

}  // namespace
}  // namespace rendezvous
