#include "rendezvous/vehicle/velocity_tracking_unicycle.hpp"

#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

VelocityTrackingUnicycle::VelocityTrackingUnicycle(const Parameters& parameters)
    : parameters_(parameters) {
  require(std::isfinite(parameters_.time_constant) && parameters_.time_constant >= 0.0,
          "VelocityTrackingUnicycle: time_constant must be >= 0, got ", parameters_.time_constant);
  require(std::isfinite(parameters_.head_offset) && parameters_.head_offset != 0.0,
          "VelocityTrackingUnicycle: head_offset (l) must be non-zero, got ", parameters_.head_offset);
  require(std::isfinite(parameters_.linear_offset) && std::isfinite(parameters_.angular_offset),
          "VelocityTrackingUnicycle: offsets must be finite");
  parameters_.limits.validate();
}

Eigen::Vector2d VelocityTrackingUnicycle::exact_velocity(const Eigen::Vector2d& command) const {
  return parameters_.limits.clamp(command) +
         Eigen::Vector2d(parameters_.linear_offset, parameters_.angular_offset);
}

Eigen::Matrix<double, 5, 1> VelocityTrackingUnicycle::derivative(const Eigen::Matrix<double, 5, 1>& x,
                                                                 const Eigen::Vector2d& command) const {
  Eigen::Matrix<double, 5, 1> dx;
  const double phi = x[2], v = x[3], omega = x[4];
  dx[0] = v * std::cos(phi);  // (9)
  dx[1] = v * std::sin(phi);
  dx[2] = omega;
  if (parameters_.time_constant > 0.0) {
    const Eigen::Vector2d target = exact_velocity(command);
    dx[3] = (target[0] - v) / parameters_.time_constant;
    dx[4] = (target[1] - omega) / parameters_.time_constant;
  } else {
    dx[3] = 0.0;
    dx[4] = 0.0;
  }
  return dx;
}

Eigen::Vector2d VelocityTrackingUnicycle::head_point(const Eigen::Matrix<double, 5, 1>& x) const {
  const double l = parameters_.head_offset;
  return {x[0] + l * std::cos(x[2]), x[1] + l * std::sin(x[2])};  // (11)
}

Eigen::Vector2d VelocityTrackingUnicycle::head_velocity(const Eigen::Matrix<double, 5, 1>& x) const {
  const double l = parameters_.head_offset, c = std::cos(x[2]), s = std::sin(x[2]);
  return {c * x[3] - l * s * x[4], s * x[3] + l * c * x[4]};  // (12)
}

}  // namespace rendezvous
