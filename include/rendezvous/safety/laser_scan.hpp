#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace rendezvous {

/// One planar LiDAR scan, field for field as sensor_msgs/msg/LaserScan (less the
/// header and the intensities), so that it maps 1:1 onto the ROS 2 message.
///
/// Beam i points at angle_min + i angle_increment in the sensor frame (REP 103:
/// x forward, y left, angles counter-clockwise from x). Range values follow REP 117:
///   - a return r with range_min <= r <= range_max is a measurement;
///   - +inf: no return within range_max ("nothing there");
///   - -inf: something closer than range_min (too close to measure);
///   - NaN : an erroneous reading (the simulator never produces one; a real driver may).
/// docs/safety.md, "LiDAR model".
struct LaserScan {
  float angle_min = 0.0f;        ///< [rad] angle of beam 0
  float angle_max = 0.0f;        ///< [rad] angle of the last beam
  float angle_increment = 0.0f;  ///< [rad] between beams
  float time_increment = 0.0f;   ///< [s] between beams (0: all beams at one instant)
  float scan_time = 0.0f;        ///< [s] between scans
  float range_min = 0.0f;        ///< [m]
  float range_max = 0.0f;        ///< [m]
  std::vector<float> ranges;     ///< [m], one per beam, REP 117 values as above

  std::size_t num_beams() const { return ranges.size(); }
  /// angle_min + i angle_increment, computed in double.
  double beam_angle(std::size_t i) const;
  /// True when ranges[i] is a measurement (finite and within [range_min, range_max]).
  bool is_measurement(std::size_t i) const;
};

/// An obstacle point of a scan in the sensor frame.
struct ScanPoint {
  Eigen::Vector2d position;  ///< [m] in the sensor frame
  bool too_close = false;    ///< from a -inf reading: placed at range_min along its beam
};

/// The obstacle points of a scan in the sensor frame: one per measurement, plus one at
/// range_min for each -inf ("closer than range_min") reading, since the body that
/// caused it is at most that far. +inf and NaN readings give no point.
std::vector<ScanPoint> scan_points(const LaserScan& scan);

}  // namespace rendezvous
