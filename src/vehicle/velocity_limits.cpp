#include "rendezvous/vehicle/velocity_limits.hpp"

#include <algorithm>
#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

void VelocityLimits::validate() const {
  require(!std::isnan(max_linear) && max_linear > 0.0, "VelocityLimits: max_linear must be > 0, got ",
          max_linear);
  require(!std::isnan(max_angular) && max_angular > 0.0, "VelocityLimits: max_angular must be > 0, got ",
          max_angular);
}

Eigen::Vector2d VelocityLimits::clamp(const Eigen::Vector2d& eta) const {
  return {std::clamp(eta[0], -max_linear, max_linear), std::clamp(eta[1], -max_angular, max_angular)};
}

bool VelocityLimits::contains(const Eigen::Vector2d& eta, double tolerance) const {
  return std::abs(eta[0]) <= max_linear + tolerance && std::abs(eta[1]) <= max_angular + tolerance;
}

}  // namespace rendezvous
