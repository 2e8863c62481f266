#pragma once

#include <Eigen/Dense>

namespace rendezvous {

/// What a collision between two robots' bodies does (docs/bodies.md).
enum class CollisionMode {
  kGhost,    ///< bodies overlap freely; contacts are only reported (default)
  kContact,  ///< rigid discs push each other through the penalty force below
};

/// "ghost", "contact".
const char* to_string(CollisionMode mode);

/// The penalty contact between two discs (spheres in 3-D), docs/bodies.md:
///
///   p = r_i + r_j - |c_j - c_i| > 0,   n = (c_j - c_i) / |c_j - c_i|,
///   v = cd_j - cd_i,  v_n = v . n,  v_t = v - v_n n,
///   F_n = max(0, k p - c v_n)                        (Kelvin-Voigt, never pulling),
///   F_t = -mu F_n v_t / sqrt(|v_t|^2 + v_s^2)        (regularised Coulomb friction),
///   force on j: F_n n + F_t;  force on i: its opposite (momentum is conserved).
///
/// Defaults are for 1 kg robots at the integrator's default 1 ms step: the contact
/// period 2 pi sqrt(m_eff / k) = 0.099 s for m_eff = 0.5 kg is about 100 steps
/// (SimulationSetup::validate requires sqrt(k / m_eff) h <= 0.5 and c h / m_eff <= 0.5).
struct ContactParameters {
  double stiffness = 2000.0;  ///< k [N/m], > 0
  double damping = 20.0;      ///< c [N s/m], >= 0
  double friction = 0.5;      ///< mu, >= 0
  double slip_speed = 0.05;   ///< v_s [m/s], > 0: below it friction fades out linearly

  bool operator==(const ContactParameters&) const = default;
};

struct BodySettings {
  CollisionMode collision = CollisionMode::kGhost;
  ContactParameters contact;

  bool operator==(const BodySettings&) const = default;
};

/// The force on body j from body i (the one on i is its opposite) for bodies of radii
/// r_i, r_j centred at c_i, c_j moving with cd_i, cd_j: zero unless they overlap or
/// when the centres coincide (no normal is defined there). All vectors have one size d.
Eigen::VectorXd contact_force(const ContactParameters& parameters,
                              const Eigen::Ref<const Eigen::VectorXd>& c_i,
                              const Eigen::Ref<const Eigen::VectorXd>& c_j,
                              const Eigen::Ref<const Eigen::VectorXd>& cd_i,
                              const Eigen::Ref<const Eigen::VectorXd>& cd_j, double r_i, double r_j);

}  // namespace rendezvous
