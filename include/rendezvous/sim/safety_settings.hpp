#pragma once

namespace rendezvous {

/// The safety filter between the law and the robot (docs/safety.md): off by default.
enum class SafetyFilterKind {
  kNone,  ///< the command goes to the robot as the law made it
  kCbf,   ///< SafetyFilter's CBF-QP on each robot's own LDS-01 scan (Section V's velocity path)
};

/// "none", "cbf".
const char* to_string(SafetyFilterKind kind);

/// Each robot filters its velocity command (v, omega) with a CBF-QP fed only by its
/// own LiDAR scan of the other robots' footprints (ranges without identities), taken
/// at lidar_rate_hz and carried to the current pose by the robot's own odometry.
struct SafetySettings {
  SafetyFilterKind filter = SafetyFilterKind::kNone;
  double margin = 0.05;        ///< clearance to keep between bodies [m], >= 0
  double alpha = 2.0;          ///< CBF class-K gain [1/s], > 0
  int sectors = 36;            ///< constraints: the nearest scan point per sector, > 0
  double lidar_rate_hz = 5.0;  ///< scans per second (LDS-01: 5 Hz), > 0
  int beams = 360;             ///< beams over 360 degrees (LDS-01: 360), > 0
  double range_min = 0.12;     ///< [m] (LDS-01: 0.12), >= 0
  double range_max = 3.5;      ///< [m] (LDS-01: 3.5), > range_min

  bool active() const { return filter != SafetyFilterKind::kNone; }
  bool operator==(const SafetySettings&) const = default;
};

}  // namespace rendezvous
