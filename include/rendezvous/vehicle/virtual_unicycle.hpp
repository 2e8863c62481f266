#pragma once

#include <Eigen/Dense>

#include "rendezvous/vehicle/velocity_limits.hpp"

namespace rendezvous {

/// Section V's "virtual controller": a velocity-commanded robot runs law (21)
/// against a virtual copy of the unicycle dynamics (10), Mbar_v eta_dot = u, and
/// sends the virtual velocity eta = (v, omega) to the robot as its command.
///
/// The virtual inertia (m_v, I_v) is a design choice of the controller, not the
/// robot's unknown mass: law (21) still adapts theta_hat to it, so it stays
/// unknown to the law as Problem 1 requires. Saturating eta to the hardware limits
/// is what keeps the command feasible (NOTES: the paper's gains exceed a Burger's
/// limits).
///
/// Immutable; the virtual velocity is state the caller owns.
class VirtualUnicycle {
 public:
  struct Parameters {
    double mass = 1.0;         ///< m_v [kg], > 0
    double inertia = 2.45e-3;  ///< I_v [kg m^2], > 0
    VelocityLimits limits;     ///< applied to eta after every step
  };

  explicit VirtualUnicycle(const Parameters& parameters);

  const Parameters& parameters() const { return parameters_; }

  /// eta_dot = Mbar_v^{-1} u of (10).
  Eigen::Vector2d acceleration(const Eigen::Vector2d& u) const;

  /// One explicit-Euler step of (10) over dt > 0 followed by saturation:
  /// eta_next = clamp(eta + dt Mbar_v^{-1} u).
  Eigen::Vector2d step(const Eigen::Vector2d& eta, const Eigen::Vector2d& u, double dt) const;

 private:
  Parameters parameters_;
};

}  // namespace rendezvous
