#include "rendezvous/safety/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "rendezvous/error.hpp"
#include "rendezvous/safety/qp2.hpp"

namespace rendezvous {
namespace {

/// The rigid transform taking body-frame points at `from` to body-frame points at `to`.
Eigen::Vector2d moved(const Eigen::Vector2d& point, const Pose2d& from, const Pose2d& to) {
  const Eigen::Rotation2Dd r_from(from.heading), r_to(to.heading);
  const Eigen::Vector2d world = Eigen::Vector2d(from.x, from.y) + r_from * point;
  return r_to.inverse() * (world - Eigen::Vector2d(to.x, to.y));
}

}  // namespace

SafetyFilter::SafetyFilter(const Parameters& parameters) : parameters_(parameters) {
  const Parameters& p = parameters_;
  require(std::isfinite(p.body_radius) && p.body_radius > 0.0,
          "SafetyFilter: body_radius must be > 0, got ", p.body_radius);
  require(std::isfinite(p.head_offset) && p.head_offset != 0.0,
          "SafetyFilter: head_offset must be non-zero, got ", p.head_offset);
  require(std::isfinite(p.margin) && p.margin >= 0.0, "SafetyFilter: margin must be >= 0, got ", p.margin);
  require(std::isfinite(p.alpha) && p.alpha > 0.0, "SafetyFilter: alpha must be > 0, got ", p.alpha);
  p.limits.validate();
  require(std::isfinite(p.limits.max_linear) && std::isfinite(p.limits.max_angular),
          "SafetyFilter: velocity limits must be finite");
  require(p.num_sectors > 0, "SafetyFilter: num_sectors must be > 0, got ", p.num_sectors);
  require(p.sensor_offset.allFinite(), "SafetyFilter: sensor_offset must be finite");
}

SafetyFilter::Result SafetyFilter::filter(const LaserScan& scan, const Eigen::Vector2d& command) const {
  const Pose2d here;
  return filter(scan, here, here, command);
}

SafetyFilter::Result SafetyFilter::filter(const LaserScan& scan, const Pose2d& scan_pose, const Pose2d& pose,
                                          const Eigen::Vector2d& command) const {
  const Parameters& p = parameters_;
  const double l = p.head_offset;
  const double rho = p.body_radius + std::abs(l) + p.margin;  // protected radius about p
  const Eigen::Vector2d head(l, 0.0);                         // p in the body frame

  // Nearest obstacle point per sector of directions seen from the head point.
  const int sectors = p.num_sectors;
  std::vector<double> nearest(static_cast<std::size_t>(sectors), std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector2d> offset(static_cast<std::size_t>(sectors));
  for (const ScanPoint& point : scan_points(scan)) {
    const Eigen::Vector2d o = moved(p.sensor_offset + point.position, scan_pose, pose) - head;
    const double distance = o.norm();
    if (!(distance > 1e-9)) continue;  // direction undefined (or NaN pose): no constraint
    const double turn = std::atan2(o.y(), o.x()) + std::numbers::pi;  // [0, 2 pi]
    const int s = std::min(sectors - 1, static_cast<int>(turn / (2.0 * std::numbers::pi) * sectors));
    if (distance < nearest[static_cast<std::size_t>(s)]) {
      nearest[static_cast<std::size_t>(s)] = distance;
      offset[static_cast<std::size_t>(s)] = o;
    }
  }

  // u = head-point velocity in the body frame = (v, l omega) (12); the CBF condition
  // dh/dt = -n^T u >= -alpha h is the half-plane n^T u <= alpha h.
  Result result;
  Report& report = result.report;
  report.min_barrier = std::numeric_limits<double>::infinity();
  std::vector<HalfPlane> constraints;
  for (int s = 0; s < sectors; ++s) {
    const double distance = nearest[static_cast<std::size_t>(s)];
    if (!std::isfinite(distance)) continue;
    const double h = distance - rho;
    report.min_barrier = std::min(report.min_barrier, h);
    constraints.push_back({offset[static_cast<std::size_t>(s)] / distance, p.alpha * h});
  }
  report.num_constraints = static_cast<int>(constraints.size());

  const Eigen::Vector2d clamped = p.limits.clamp(command);
  const Eigen::Vector2d desired(clamped[0], l * clamped[1]);
  const Eigen::Vector2d box(p.limits.max_linear, std::abs(l) * p.limits.max_angular);
  // 1e-6 m/s of slack: far below what a Burger can resolve, and above the 1e-8 tilt
  // that float beam angles give to barriers that are parallel in exact arithmetic.
  constexpr double kTolerance = 1e-6;
  Qp2Solution solution = solve_qp2(desired, constraints, box, kTolerance);
  if (!solution.feasible) {
    // Fallback: violated barriers (b < 0) only may not shrink further; u = 0 meets that.
    report.infeasible = true;
    for (HalfPlane& c : constraints) c.b = std::max(c.b, 0.0);
    solution = solve_qp2(desired, constraints, box, kTolerance);
  }
  const Eigen::Vector2d u = solution.u;
  report.num_active = solution.num_active;
  report.correction = (u - desired).norm();
  report.intervened = report.correction > 0.0;
  result.command = p.limits.clamp(Eigen::Vector2d(u[0], u[1] / l));
  if (!report.intervened) result.command = clamped;
  return result;
}

}  // namespace rendezvous
