#pragma once

#include <Eigen/Dense>

namespace rendezvous {

/// Box bounds lower <= theta_hat <= upper for the standard projection
/// modification of the adaptation law (4) (Ioannou & Sun, "Robust Adaptive
/// Control", Sec. 8.5). Off by default in every scenario: with it the law is no
/// longer (4) as written, and the proof of Theorem 1 needs the usual extra step
/// (theta_tilde^T Proj(.) <= theta_tilde^T (.) when the true theta is inside the box).
struct ThetaBounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;

  /// Throws InvalidArgument unless both have num_params entries, no NaN, and
  /// lower <= upper component-wise. Infinite bounds are allowed.
  void validate(int num_params) const;
};

/// Proj(theta_hat, theta_hat_dot): a component of theta_hat_dot that would push
/// theta_hat beyond a bound it has reached (theta_hat_k >= upper_k and
/// theta_hat_dot_k > 0, or theta_hat_k <= lower_k and theta_hat_dot_k < 0) is set
/// to zero; every other component passes unchanged.
Eigen::VectorXd project_theta_rate(const ThetaBounds& bounds,
                                   const Eigen::Ref<const Eigen::VectorXd>& theta_hat,
                                   const Eigen::Ref<const Eigen::VectorXd>& theta_hat_dot);

/// Clamps theta_hat into the box in place (removes the overshoot of one
/// integration step across a bound).
void clamp_theta(const ThetaBounds& bounds, Eigen::Ref<Eigen::VectorXd> theta_hat);

}  // namespace rendezvous
