#include "rendezvous_deploy/laser_scan_msg.hpp"

#include <cmath>

namespace rendezvous::deploy {

sensor_msgs::msg::LaserScan to_message(const LaserScan& scan, const builtin_interfaces::msg::Time& stamp,
                                       const std::string& frame_id) {
  sensor_msgs::msg::LaserScan m;
  m.header().stamp(stamp);
  m.header().frame_id(frame_id);
  m.angle_min(scan.angle_min);
  m.angle_max(scan.angle_max);
  m.angle_increment(scan.angle_increment);
  m.time_increment(scan.time_increment);
  m.scan_time(scan.scan_time);
  m.range_min(scan.range_min);
  m.range_max(scan.range_max);
  m.ranges(scan.ranges);
  return m;
}

LaserScan from_message(const sensor_msgs::msg::LaserScan& m) {
  LaserScan scan;
  scan.angle_min = m.angle_min();
  scan.angle_max = m.angle_max();
  scan.angle_increment = m.angle_increment();
  scan.time_increment = m.time_increment();
  scan.scan_time = m.scan_time();
  scan.range_min = m.range_min();
  scan.range_max = m.range_max();
  scan.ranges = m.ranges();
  return scan;
}

bool usable(const sensor_msgs::msg::LaserScan& m) {
  return std::isfinite(m.angle_min()) && std::isfinite(m.angle_increment()) &&
         m.angle_increment() > 0.0f && std::isfinite(m.range_min()) && std::isfinite(m.range_max()) &&
         m.range_min() >= 0.0f && m.range_min() < m.range_max() && !m.ranges().empty();
}

}  // namespace rendezvous::deploy
