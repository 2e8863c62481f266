#include "rendezvous/safety/qp2.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace rendezvous {
namespace {

bool satisfies_all(const Eigen::Vector2d& u, const std::vector<HalfPlane>& planes, double tolerance) {
  for (const HalfPlane& h : planes)
    if (h.a.dot(u) > h.b + tolerance * (1.0 + std::abs(h.b))) return false;
  return true;
}

}  // namespace

Qp2Solution solve_qp2(const Eigen::Vector2d& target, std::span<const HalfPlane> constraints,
                      const Eigen::Vector2d& box, double tolerance) {
  // The box as four half-planes first, then the caller's constraints that can bind
  // somewhere on the box (max over the box of a^T u is |a_0| box_0 + |a_1| box_1).
  std::vector<HalfPlane> planes = {{{1.0, 0.0}, box[0]},
                                   {{-1.0, 0.0}, box[0]},
                                   {{0.0, 1.0}, box[1]},
                                   {{0.0, -1.0}, box[1]}};
  for (std::size_t k = 0; k < constraints.size(); ++k) {
    const HalfPlane& h = constraints[k];
    if (std::abs(h.a[0]) * box[0] + std::abs(h.a[1]) * box[1] <= h.b) continue;
    planes.push_back(h);
  }

  Qp2Solution best;
  double best_cost = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Eigen::Vector2d& u) {
    const double cost = (u - target).squaredNorm();
    if (u.allFinite() && cost < best_cost && satisfies_all(u, planes, tolerance)) {
      best_cost = cost;
      best.u = u;
      best.feasible = true;
    }
  };
  // The minimiser of a convex QP is the projection of the target onto the affine hull
  // of its active constraints; in R^2 that is the target itself, a projection onto one
  // line, or the intersection of two lines.
  consider(target);
  const std::size_t m = planes.size();
  for (std::size_t i = 0; i < m; ++i) {
    const HalfPlane& h = planes[i];
    if (h.a.squaredNorm() == 0.0) continue;  // 0 <= b: no line (0 > b: infeasible, caught by the checks)
    consider(target - (h.a.dot(target) - h.b) / h.a.squaredNorm() * h.a);
  }
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      Eigen::Matrix2d a;
      a.row(0) = planes[i].a.transpose();
      a.row(1) = planes[j].a.transpose();
      const double det = a.determinant();
      if (std::abs(det) <= 1e-12 * planes[i].a.norm() * planes[j].a.norm()) continue;  // parallel
      consider(a.inverse() * Eigen::Vector2d(planes[i].b, planes[j].b));
    }
  }
  if (!best.feasible) {
    best.u = target.cwiseMax(-box).cwiseMin(box);
    return best;
  }
  for (std::size_t k = 4; k < m; ++k)
    if (std::abs(planes[k].a.dot(best.u) - planes[k].b) <= tolerance * (1.0 + std::abs(planes[k].b)))
      ++best.num_active;
  return best;
}

}  // namespace rendezvous
