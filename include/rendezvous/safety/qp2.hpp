#pragma once

#include <span>

#include <Eigen/Dense>

namespace rendezvous {

/// The half-plane a^T u <= b of R^2.
struct HalfPlane {
  Eigen::Vector2d a;
  double b = 0.0;
};

/// Result of solve_qp2().
struct Qp2Solution {
  Eigen::Vector2d u =
      Eigen::Vector2d::Zero();  ///< the minimiser (target clamped to the box when infeasible)
  bool feasible = false;        ///< false: the half-planes and the box have no common point
  int num_active = 0;           ///< half-planes (not box sides) with a^T u = b at the minimiser
};

/// The exact minimiser of |u - target|^2 over the box |u_0| <= box[0], |u_1| <= box[1]
/// and the half-planes a_k^T u <= b_k (a_k != 0). A convex QP in two variables: its
/// minimiser is the target, the projection of the target onto one constraint line, or
/// the meeting point of two constraint lines, so the feasible candidate of least cost
/// among those is the answer (docs/safety.md, "Solver"). O(m^3) for m constraints;
/// half-planes that hold on the whole box are dropped first.
///
/// `tolerance` [same units as b] is the slack allowed in a^T u <= b when candidates are
/// checked and the margin within which a constraint counts as active.
Qp2Solution solve_qp2(const Eigen::Vector2d& target, std::span<const HalfPlane> constraints,
                      const Eigen::Vector2d& box, double tolerance = 1e-9);

}  // namespace rendezvous
