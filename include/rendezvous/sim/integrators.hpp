#pragma once

#include <functional>

#include <Eigen/Dense>

namespace rendezvous {

/// Right-hand side of an ODE y' = f(t, y), written into dy (already sized).
using OdeRhs = std::function<void(double t, const Eigen::VectorXd& y, Eigen::VectorXd& dy)>;

/// Classical fixed-step fourth-order Runge-Kutta. Holds only scratch space.
class Rk4Stepper {
 public:
  /// y_out = y(t + h) by one RK4 step. y_out may not alias y.
  void step(const OdeRhs& f, double t, const Eigen::VectorXd& y, double h, Eigen::VectorXd& y_out);

 private:
  Eigen::VectorXd k1_, k2_, k3_, k4_, tmp_;
};

/// Dormand-Prince 5(4) embedded pair (the method of MATLAB's ode45 and SciPy's
/// RK45) with local extrapolation: the 5th-order solution is propagated, the
/// 4th-order one estimates the error. First-same-as-last is used while valid.
class DormandPrince54Stepper {
 public:
  /// One trial step of size h. Writes the 5th-order y(t + h) to y_out and returns
  /// the scaled RMS error norm: a value <= 1 means the step meets
  /// |err_i| <= atol + rtol * max(|y_i|, |y_out_i|).
  double step(const OdeRhs& f, double t, const Eigen::VectorXd& y, double h, Eigen::VectorXd& y_out,
              double rtol, double atol);

  /// Call after an accepted step: the last stage becomes the next first stage.
  void accept() {
    fsal_valid_ = true;
    k1_.swap(k7_);
  }
  /// Call whenever y or f changes outside the stepper (events, mode switches).
  void invalidate() { fsal_valid_ = false; }

  /// Step-size factor suggested by an error norm (safety 0.9, bounded to [0.2, 5]).
  static double step_factor(double error_norm);

 private:
  Eigen::VectorXd k1_, k2_, k3_, k4_, k5_, k6_, k7_, tmp_;
  bool fsal_valid_ = false;
};

}  // namespace rendezvous
