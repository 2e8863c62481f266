#include "rendezvous/sim/integrators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rendezvous {

void Rk4Stepper::step(const OdeRhs& f, double t, const Eigen::VectorXd& y, double h,
                      Eigen::VectorXd& y_out) {
  const auto n = y.size();
  k1_.resize(n);
  k2_.resize(n);
  k3_.resize(n);
  k4_.resize(n);
  tmp_.resize(n);
  f(t, y, k1_);
  tmp_ = y + 0.5 * h * k1_;
  f(t + 0.5 * h, tmp_, k2_);
  tmp_ = y + 0.5 * h * k2_;
  f(t + 0.5 * h, tmp_, k3_);
  tmp_ = y + h * k3_;
  f(t + h, tmp_, k4_);
  y_out = y + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
}

namespace {
// Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae".
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                 b6 = 11.0 / 84;
// e = b(5th) - b(4th)
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
}  // namespace

double DormandPrince54Stepper::step(const OdeRhs& f, double t, const Eigen::VectorXd& y, double h,
                                    Eigen::VectorXd& y_out, double rtol, double atol) {
  const auto n = y.size();
  if (k1_.size() != n) {
    k1_.resize(n);
    fsal_valid_ = false;
  }
  k2_.resize(n);
  k3_.resize(n);
  k4_.resize(n);
  k5_.resize(n);
  k6_.resize(n);
  k7_.resize(n);
  tmp_.resize(n);
  if (!fsal_valid_) f(t, y, k1_);
  tmp_ = y + h * a21 * k1_;
  f(t + c2 * h, tmp_, k2_);
  tmp_ = y + h * (a31 * k1_ + a32 * k2_);
  f(t + c3 * h, tmp_, k3_);
  tmp_ = y + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
  f(t + c4 * h, tmp_, k4_);
  tmp_ = y + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
  f(t + c5 * h, tmp_, k5_);
  tmp_ = y + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
  f(t + h, tmp_, k6_);
  y_out = y + h * (b1 * k1_ + b3 * k3_ + b4 * k4_ + b5 * k5_ + b6 * k6_);
  f(t + h, y_out, k7_);
  tmp_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double scale = atol + rtol * std::max(std::abs(y[i]), std::abs(y_out[i]));
    const double r = tmp_[i] / scale;
    sum += r * r;
  }
  const double norm = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  return std::isfinite(norm) ? norm : std::numeric_limits<double>::infinity();
}

double DormandPrince54Stepper::step_factor(double error_norm) {
  if (error_norm <= 0.0) return 5.0;
  if (!std::isfinite(error_norm)) return 0.2;
  return std::clamp(0.9 * std::pow(error_norm, -0.2), 0.2, 5.0);
}

}  // namespace rendezvous
