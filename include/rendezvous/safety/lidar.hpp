#pragma once

#include <span>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/safety/laser_scan.hpp"

namespace rendezvous {

/// A body seen by a planar LiDAR: a disc (a robot's footprint).
struct Disc {
  Eigen::Vector2d centre;  ///< [m] world frame
  double radius = 0.0;     ///< [m], > 0
};

/// A planar pose in the world (or odometry) frame: of the LiDAR in scan(), of the
/// robot's axle centre in SafetyFilter.
struct Pose2d {
  double x = 0.0;        ///< [m]
  double y = 0.0;        ///< [m]
  double heading = 0.0;  ///< [rad] of the body's x axis
};

/// A 360-degree planar LiDAR that sees discs, simulated exactly: each beam is a ray
/// intersected with every disc; the nearest hit is the range. No noise (a measured
/// LDS-01 has about 1 cm of it; see docs/safety.md).
///
/// Immutable. scan() is a pure function of the pose and the discs.
class LidarModel {
 public:
  struct Parameters {
    int num_beams = 360;      ///< > 0, evenly spaced over 360 degrees
    double angle_min = 0.0;   ///< [rad] angle of beam 0 in the sensor frame
    double range_min = 0.12;  ///< [m], >= 0
    double range_max = 3.5;   ///< [m], > range_min
    double scan_time = 0.2;   ///< [s] between scans, > 0 (5 Hz)
  };

  /// The TurtleBot3 Burger's LDS-01 (ROBOTIS e-Manual, "LDS-01" appendix; the
  /// turtlebot3_gazebo Burger model uses the same numbers): 360 beams at 1 degree
  /// from angle 0, 0.12 to 3.5 m, 5 Hz.
  static Parameters lds01() { return {}; }

  /// Throws InvalidArgument naming the bad field.
  explicit LidarModel(const Parameters& parameters);

  const Parameters& parameters() const { return parameters_; }
  double angle_increment() const;

  /// One scan from `pose`, seeing `discs` (the caller leaves out the robot's own
  /// body). Discs farther than range_max are culled; a disc is intersected only with
  /// the beams that can reach it, so the cost is that of the beams that hit something.
  /// A sensor inside a disc reads -inf on every beam. Throws InvalidArgument for a
  /// disc with a radius that is not > 0 or a non-finite value.
  LaserScan scan(const Pose2d& pose, std::span<const Disc> discs) const;

  /// The scan's geometry with every range +inf (nothing in view).
  LaserScan empty_scan() const;

 private:
  Parameters parameters_;
};

}  // namespace rendezvous
