#include "rendezvous/control/bearing_references.hpp"

#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

BearingReferences bearing_references(const RobotStructure& structure,
                                     const Eigen::Ref<const Eigen::VectorXd>& own_state,
                                     std::span<const NeighbourMeasurement> neighbours,
                                     const Eigen::Ref<const Eigen::VectorXd>& theta_hat,
                                     std::string_view label) {
  BearingReferences r;
  bearing_references_into(structure, own_state, neighbours, theta_hat, label, r);
  return r;
}

void bearing_references_into(const RobotStructure& structure,
                             const Eigen::Ref<const Eigen::VectorXd>& own_state,
                             std::span<const NeighbourMeasurement> neighbours,
                             const Eigen::Ref<const Eigen::VectorXd>& theta_hat, std::string_view label,
                             BearingReferences& r) {
  const int d = structure.num_dofs();
  const int p = structure.num_params();
  require(theta_hat.size() == p, label, ": theta_hat must have ", p, " entries, got ", theta_hat.size());
  require_finite(theta_hat.allFinite(), label, ": theta_hat must be finite");

  r.qd_r.setZero(d);
  r.qdd_r.setZero(d);
  r.active_bearings = 0;
  for (std::size_t k = 0; k < neighbours.size(); ++k) {
    const NeighbourMeasurement& n = neighbours[k];
    require(n.g_ij.size() == d && n.gd_ij.size() == d, label, ": neighbour ", k, " bearing must have ",
            d, " entries, got g: ", n.g_ij.size(), ", gd: ", n.gd_ij.size());
    require_finite(n.g_ij.allFinite() && n.gd_ij.allFinite() && std::isfinite(n.a_ij), label,
                   ": neighbour ", k, " measurement must be finite");
    require(n.a_ij >= 0.0, label, ": neighbour ", k, " weight a_ij must be >= 0, got ", n.a_ij);
    r.qd_r += n.a_ij * n.g_ij;    // (5): qd_r = sum_j a_ij g_ij
    r.qdd_r += n.a_ij * n.gd_ij;  // qdd_r = sum_j a_ij gd_ij (NOTES item 3)
    if (n.g_ij.squaredNorm() > 0.0) ++r.active_bearings;
  }
  structure.qd_into(own_state, r.s);
  r.s -= r.qd_r;  // (5): s = qd - qd_r
}

}  // namespace rendezvous
