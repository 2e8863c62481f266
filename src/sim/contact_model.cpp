#include "rendezvous/sim/contact_model.hpp"

#include <algorithm>
#include <cmath>

namespace rendezvous {

const char* to_string(CollisionMode mode) { return mode == CollisionMode::kGhost ? "ghost" : "contact"; }

Eigen::VectorXd contact_force(const ContactParameters& k, const Eigen::Ref<const Eigen::VectorXd>& c_i,
                              const Eigen::Ref<const Eigen::VectorXd>& c_j,
                              const Eigen::Ref<const Eigen::VectorXd>& cd_i,
                              const Eigen::Ref<const Eigen::VectorXd>& cd_j, double r_i, double r_j) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(c_i.size());
  const Eigen::VectorXd diff = c_j - c_i;
  const double dist = diff.norm();
  const double p = r_i + r_j - dist;  // penetration
  if (!(p > 0.0) || dist == 0.0) return f;
  const Eigen::VectorXd n = diff / dist;
  const Eigen::VectorXd v = cd_j - cd_i;
  const double v_n = v.dot(n);
  const double f_n = std::max(0.0, k.stiffness * p - k.damping * v_n);
  const Eigen::VectorXd v_t = v - v_n * n;
  f = f_n * n - (k.friction * f_n / std::sqrt(v_t.squaredNorm() + k.slip_speed * k.slip_speed)) * v_t;
  return f;
}

}  // namespace rendezvous
