#pragma once

#include <Eigen/Dense>

namespace rendezvous {

/// (2): ideal bearing g_ij = (q_j - q_i) / |q_j - q_i|, and g_ij = 0 when q_j = q_i.
/// Works in R^d for any d >= 2 (the caller's vectors set d).
Eigen::VectorXd ideal_bearing(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                              const Eigen::Ref<const Eigen::VectorXd>& q_j);

/// (22) with the sign corrected (NOTES item 6): g_ij = (p_j - p_i) / |p_j - p_i| when
/// |p_j - p_i| > delta, and 0 otherwise. delta = 0 reduces to the ideal bearing (2).
Eigen::VectorXd practical_bearing(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                                  const Eigen::Ref<const Eigen::VectorXd>& q_j, double delta);

/// Bearing rate (NOTES item 3): gd_ij = (I - g_ij g_ij^T)(qd_j - qd_i) / |q_j - q_i|,
/// the exact time derivative of (2) away from coincidence; 0 where q_j = q_i.
Eigen::VectorXd bearing_rate(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                             const Eigen::Ref<const Eigen::VectorXd>& q_j,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_i,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_j);

/// What robot i's sensor returns about neighbour j: the practical bearing (22), its
/// rate (the time derivative of (22), zero while the edge is switched off), and
/// whether the edge is active (|q_j - q_i| > delta).
struct BearingReading {
  Eigen::VectorXd g;
  Eigen::VectorXd gd;
  bool active = false;
};

/// Ideal sensing of one edge with threshold delta >= 0: the world's side of the
/// information structure (Problem 1). The simulator calls it with true positions and
/// velocities; the controller only ever sees the resulting BearingReading.
BearingReading sense_bearing(const Eigen::Ref<const Eigen::VectorXd>& q_i,
                             const Eigen::Ref<const Eigen::VectorXd>& q_j,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_i,
                             const Eigen::Ref<const Eigen::VectorXd>& qd_j, double delta);

}  // namespace rendezvous
