#include "rendezvous/safety/laser_scan.hpp"

#include <cmath>

namespace rendezvous {

double LaserScan::beam_angle(std::size_t i) const {
  return static_cast<double>(angle_min) + static_cast<double>(i) * static_cast<double>(angle_increment);
}

bool LaserScan::is_measurement(std::size_t i) const {
  const float r = ranges[i];
  return std::isfinite(r) && r >= range_min && r <= range_max;
}

std::vector<ScanPoint> scan_points(const LaserScan& scan) {
  std::vector<ScanPoint> points;
  for (std::size_t i = 0; i < scan.num_beams(); ++i) {
    const float r = scan.ranges[i];
    const bool too_close = std::isinf(r) && r < 0.0f;
    if (!too_close && !scan.is_measurement(i)) continue;
    const double range = too_close ? static_cast<double>(scan.range_min) : static_cast<double>(r);
    const double angle = scan.beam_angle(i);
    points.push_back({range * Eigen::Vector2d(std::cos(angle), std::sin(angle)), too_close});
  }
  return points;
}

}  // namespace rendezvous
