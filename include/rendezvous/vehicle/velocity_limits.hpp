#pragma once

#include <Eigen/Dense>

namespace rendezvous {

/// Hardware limits on a unicycle's velocity command eta = (v, omega).
/// TurtleBot3 Burger: 0.22 m/s and 2.84 rad/s (UnicycleParameters::turtlebot3_burger()).
struct VelocityLimits {
  double max_linear = 0.22;   ///< |v| <= max_linear [m/s], > 0 (infinity allowed)
  double max_angular = 2.84;  ///< |omega| <= max_angular [rad/s], > 0 (infinity allowed)

  /// Throws InvalidArgument unless both limits are > 0 (not NaN).
  void validate() const;
  /// Component-wise clamp of eta = (v, omega) to the limits.
  Eigen::Vector2d clamp(const Eigen::Vector2d& eta) const;
  bool contains(const Eigen::Vector2d& eta, double tolerance = 0.0) const;
};

}  // namespace rendezvous
