#include "rendezvous/safety/lidar.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "rendezvous/error.hpp"

namespace rendezvous {

LidarModel::LidarModel(const Parameters& parameters) : parameters_(parameters) {
  const Parameters& p = parameters_;
  require(p.num_beams > 0, "LidarModel: num_beams must be > 0, got ", p.num_beams);
  require(std::isfinite(p.angle_min), "LidarModel: angle_min must be finite, got ", p.angle_min);
  require(std::isfinite(p.range_min) && p.range_min >= 0.0, "LidarModel: range_min must be >= 0, got ",
          p.range_min);
  require(std::isfinite(p.range_max) && p.range_max > p.range_min,
          "LidarModel: range_max must be finite and > range_min (", p.range_min, "), got ", p.range_max);
  require(std::isfinite(p.scan_time) && p.scan_time > 0.0, "LidarModel: scan_time must be > 0, got ",
          p.scan_time);
}

double LidarModel::angle_increment() const {
  return 2.0 * std::numbers::pi / static_cast<double>(parameters_.num_beams);
}

LaserScan LidarModel::empty_scan() const {
  const Parameters& p = parameters_;
  LaserScan scan;
  scan.angle_min = static_cast<float>(p.angle_min);
  scan.angle_increment = static_cast<float>(angle_increment());
  scan.angle_max = static_cast<float>(p.angle_min + (p.num_beams - 1) * angle_increment());
  scan.time_increment = 0.0f;  // every beam of a simulated scan is taken at one instant
  scan.scan_time = static_cast<float>(p.scan_time);
  scan.range_min = static_cast<float>(p.range_min);
  scan.range_max = static_cast<float>(p.range_max);
  scan.ranges.assign(static_cast<std::size_t>(p.num_beams), std::numeric_limits<float>::infinity());
  return scan;
}

LaserScan LidarModel::scan(const Pose2d& pose, std::span<const Disc> discs) const {
  const Parameters& p = parameters_;
  const int n = p.num_beams;
  const double increment = angle_increment();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> nearest(static_cast<std::size_t>(n), inf);
  for (const Disc& disc : discs) {
    require(std::isfinite(disc.radius) && disc.radius > 0.0,
            "LidarModel::scan: disc radius must be > 0, got ", disc.radius);
    require(disc.centre.allFinite(), "LidarModel::scan: disc centre must be finite");
    const Eigen::Vector2d d = disc.centre - Eigen::Vector2d(pose.x, pose.y);
    const double distance = d.norm();
    if (distance - disc.radius > p.range_max) continue;  // culled: out of range
    if (distance <= disc.radius) {                       // the sensor is inside the body
      for (double& r : nearest) r = 0.0;
      continue;
    }
    // Beams within the disc's angular half-width of its bearing can hit it; the index
    // range may run past either end and wraps modulo n.
    const double bearing = std::atan2(d.y(), d.x()) - pose.heading - p.angle_min;
    const double half_width = std::asin(disc.radius / distance);
    const long first = static_cast<long>(std::ceil((bearing - half_width) / increment));
    const long last = static_cast<long>(std::floor((bearing + half_width) / increment));
    for (long k = first; k <= last; ++k) {
      const long i = ((k % n) + n) % n;
      const double angle = pose.heading + p.angle_min + static_cast<double>(i) * increment;
      const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
      // Ray s + t u meets |x - c| = r where t = d.u -/+ sqrt(r^2 - |d|^2 + (d.u)^2).
      const double along = d.dot(u);
      const double discriminant = disc.radius * disc.radius - distance * distance + along * along;
      if (along <= 0.0 || discriminant < 0.0) continue;
      // Near root in the cancellation-free form t = (|d|^2 - r^2) / (d.u + sqrt(disc)).
      const double t =
          (distance * distance - disc.radius * disc.radius) / (along + std::sqrt(discriminant));
      if (t < nearest[static_cast<std::size_t>(i)]) nearest[static_cast<std::size_t>(i)] = t;
    }
  }
  LaserScan out = empty_scan();
  for (int i = 0; i < n; ++i) {
    // Compared in float, the message's type, so that every stored range passes
    // LaserScan::is_measurement. REP 117: +inf for no return within range_max (left
    // from empty_scan()), -inf for closer than range_min.
    const float t = static_cast<float>(nearest[static_cast<std::size_t>(i)]);
    if (t > out.range_max) continue;
    out.ranges[static_cast<std::size_t>(i)] =
        t < out.range_min ? -std::numeric_limits<float>::infinity() : t;
  }
  return out;
}

}  // namespace rendezvous
