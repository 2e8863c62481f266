#include "rendezvous/vehicle/virtual_unicycle.hpp"

#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

VirtualUnicycle::VirtualUnicycle(const Parameters& parameters) : parameters_(parameters) {
  require(std::isfinite(parameters_.mass) && parameters_.mass > 0.0,
          "VirtualUnicycle: mass must be > 0, got ", parameters_.mass);
  require(std::isfinite(parameters_.inertia) && parameters_.inertia > 0.0,
          "VirtualUnicycle: inertia must be > 0, got ", parameters_.inertia);
  parameters_.limits.validate();
}

Eigen::Vector2d VirtualUnicycle::acceleration(const Eigen::Vector2d& u) const {
  // (10): Mbar eta_dot = u, Mbar = diag(m, I)
  return {u[0] / parameters_.mass, u[1] / parameters_.inertia};
}

Eigen::Vector2d VirtualUnicycle::step(const Eigen::Vector2d& eta, const Eigen::Vector2d& u,
                                      double dt) const {
  require(std::isfinite(dt) && dt > 0.0, "VirtualUnicycle: dt must be > 0, got ", dt);
  return parameters_.limits.clamp(eta + dt * acceleration(u));
}

}  // namespace rendezvous
