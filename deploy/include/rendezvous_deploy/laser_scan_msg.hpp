#pragma once

#include <string>

#include "rendezvous/safety/laser_scan.hpp"
#include "ros2_std.h"

namespace rendezvous::deploy {

/// rendezvous::LaserScan <-> sensor_msgs/msg/LaserScan: the same fields (the
/// message's intensities stay empty), plus the header.
sensor_msgs::msg::LaserScan to_message(const LaserScan& scan, const builtin_interfaces::msg::Time& stamp,
                                       const std::string& frame_id);
LaserScan from_message(const sensor_msgs::msg::LaserScan& message);

/// True when a received scan's geometry can be used: finite angles with a positive
/// increment, 0 <= range_min < range_max, at least one range.
bool usable(const sensor_msgs::msg::LaserScan& message);

}  // namespace rendezvous::deploy
