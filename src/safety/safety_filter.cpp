#include "rendezvous/safety/safety_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "rendezvous/error.hpp"
#include "rendezvous/safety/qp2.hpp"

namespace rendezvous {

SafetyFilter::SafetyFilter(const Parameters& parameters) : parameters_(parameters) {
  const Parameters& p = parameters_;
  require(std::isfinite(p.body_radius) && p.body_radius > 0.0,
          "SafetyFilter: body_radius must be > 0, got ", p.body_radius);
  require(std::isfinite(p.head_offset) && p.head_offset != 0.0,
          "SafetyFilter: head_offset must be non-zero, got ", p.head_offset);
  require(std::isfinite(p.margin) && p.margin >= 0.0, "SafetyFilter: margin must be >= 0, got ",
          p.margin);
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

SafetyFilter::Obstacles SafetyFilter::obstacles(const LaserScan& scan, const Pose2d& scan_pose) const {
  const Eigen::Rotation2Dd r(scan_pose.heading);
  const Eigen::Vector2d origin(scan_pose.x, scan_pose.y);
  Obstacles out;
  for (const ScanPoint& point : scan_points(scan))
    out.points.push_back(origin + r * (parameters_.sensor_offset + point.position));
  return out;
}

SafetyFilter::Result SafetyFilter::filter(const LaserScan& scan, const Pose2d& scan_pose,
                                          const Pose2d& pose, const Eigen::Vector2d& command) const {
  return filter(obstacles(scan, scan_pose), pose, command);
}

SafetyFilter::Result SafetyFilter::filter(const Obstacles& obstacles, const Pose2d& pose,
                                          const Eigen::Vector2d& command) const {
  const Parameters& p = parameters_;
  const double l = p.head_offset;
  const double rho = p.body_radius + std::abs(l) + p.margin;  // protected radius about p
  const Eigen::Vector2d box(p.limits.max_linear, std::abs(l) * p.limits.max_angular);
  // A barrier binds somewhere in the box only if alpha h_k < |n_0| box_0 + |n_1| box_1
  // <= box_0 + box_1 (solve_qp2 drops the others): points at least `reach` from p give
  // no constraint, and their direction is not needed.
  const double reach = rho + (box[0] + box[1]) / p.alpha;
  // The head point (11) in the odometry frame, and the rotation into the body frame.
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  const Eigen::Vector2d head(pose.x + l * c, pose.y + l * s);

  // Nearest obstacle point per sector of directions seen from the head point.
  const int sectors = p.num_sectors;
  std::vector<double> nearest(static_cast<std::size_t>(sectors),
                              std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector2d> offset(static_cast<std::size_t>(sectors));
  double min_distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& w : obstacles.points) {
    const Eigen::Vector2d d = w - head;
    const Eigen::Vector2d o(c * d.x() + s * d.y(), c * d.y() - s * d.x());  // body frame
    const double distance = o.norm();
    if (!(distance > 1e-9)) continue;  // direction undefined (or NaN pose): no constraint
    min_distance = std::min(min_distance, distance);
    if (distance >= reach) continue;
    const double turn = std::atan2(o.y(), o.x()) + std::numbers::pi;  // [0, 2 pi]
    const int k = std::min(sectors - 1, static_cast<int>(turn / (2.0 * std::numbers::pi) * sectors));
    if (distance < nearest[static_cast<std::size_t>(k)]) {
      nearest[static_cast<std::size_t>(k)] = distance;
      offset[static_cast<std::size_t>(k)] = o;
    }
  }

  // u = head-point velocity in the body frame = (v, l omega) (12); the CBF condition
  // dh/dt = -n^T u >= -alpha h is the half-plane n^T u <= alpha h.
  Result result;
  Report& report = result.report;
  report.min_barrier = min_distance - rho;  // +inf when nothing is in view
  std::vector<HalfPlane> constraints;
  for (int k = 0; k < sectors; ++k) {
    const double distance = nearest[static_cast<std::size_t>(k)];
    if (!std::isfinite(distance)) continue;
    constraints.push_back({offset[static_cast<std::size_t>(k)] / distance, p.alpha * (distance - rho)});
  }
  report.num_constraints = static_cast<int>(constraints.size());

  if (!command.allFinite()) {  // no command to stay close to: stop
    result.command.setZero();
    report.intervened = true;
    report.correction = std::numeric_limits<double>::infinity();
    return result;
  }
  const Eigen::Vector2d clamped = p.limits.clamp(command);
  const Eigen::Vector2d desired(clamped[0], l * clamped[1]);
  // 1e-6 m/s of slack: far below what a Burger can resolve, and above the 1e-8 tilt
  // that float beam angles give to barriers that are parallel in exact arithmetic.
  constexpr double kTolerance = 1e-6;
  Qp2Solution solution = solve_qp2(desired, constraints, box, kTolerance);
  if (!solution.feasible) {
    // Fallback: violated barriers (b < 0) only may not shrink further; u = 0 meets that.
    report.infeasible = true;
    for (HalfPlane& h : constraints) h.b = std::max(h.b, 0.0);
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
