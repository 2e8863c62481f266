#include "rendezvous/sensing/bearing.hpp"

#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

void check_pair(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                const char* what) {
  require(a.size() >= 2, "bearing: dimension must be >= 2, got ", a.size());
  require(a.size() == b.size(), "bearing: ", what, " have different dimensions (", a.size(), " and ",
          b.size(), ")");
  require_finite(a.allFinite() && b.allFinite(), "bearing: ", what, " must be finite");
}

}  // namespace

Eigen::VectorXd ideal_bearing(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                              const Eigen::Ref<const Eigen::VectorXd>& q_j) {
  return practical_bearing(q_i, q_j, 0.0);
}

Eigen::VectorXd practical_bearing(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                                  const Eigen::Ref<const Eigen::VectorXd>& q_j, double delta) {
  check_pair(q_i, q_j, "positions");
  require(std::isfinite(delta) && delta >= 0.0, "bearing: delta must be >= 0, got ", delta);
  const Eigen::VectorXd diff = q_j - q_i;
  const double dist = diff.norm();
  // (2) and (22): zero when coincident or within delta.
  if (dist <= delta || dist == 0.0) return Eigen::VectorXd::Zero(q_i.size());
  return diff / dist;
}

Eigen::VectorXd bearing_rate(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                             const Eigen::Ref<const Eigen::VectorXd>& q_j,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_i,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_j) {
  return sense_bearing(q_i, q_j, qd_i, qd_j, 0.0).gd;
}

BearingReading sense_bearing(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                             const Eigen::Ref<const Eigen::VectorXd>& q_j,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_i,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_j, double delta) {
  check_pair(q_i, q_j, "positions");
  check_pair(qd_i, qd_j, "velocities");
  require(q_i.size() == qd_i.size(), "bearing: position and velocity dimensions differ (", q_i.size(),
          " and ", qd_i.size(), ")");
  require(std::isfinite(delta) && delta >= 0.0, "bearing: delta must be >= 0, got ", delta);
  const int d = static_cast<int>(q_i.size());
  BearingReading r{Eigen::VectorXd::Zero(d), Eigen::VectorXd::Zero(d), false};
  const Eigen::VectorXd diff = q_j - q_i;
  const double dist = diff.norm();
  if (dist == 0.0 || dist <= delta) return r;
  r.active = true;
  r.g = diff / dist;  // (2) / (22)
  // d/dt (diff/|diff|) = (I - g g^T) diff_dot / |diff|
  const Eigen::VectorXd rel = qd_j - qd_i;
  r.gd = (rel - r.g * r.g.dot(rel)) / dist;
  return r;
}

}  // namespace rendezvous
