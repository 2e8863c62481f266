#pragma once

// Values at the network boundary (docs/deployment.md, "Boundary checks"). Every
// sample a fleet process takes from DDS (a motion-capture pose, odometry, a bearing
// message, cmd_vel, a relocation) passes these checks before it can reach the
// bearing service's tracks, the law or the plant; what fails is counted per reason
// (RejectionCounter), logged and shown in the status messages, and changes nothing.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace rendezvous::deploy {

/// Why a sample was refused (kAccepted: it was not). One list for every process.
enum class SampleVerdict : std::uint8_t {
  kAccepted,
  kUnknownRobot,       ///< names no robot of the fleet
  kWrongRobot,         ///< addressed to another robot
  kWrongSize,          ///< neighbour count differs from the configured N_i
  kUnknownNeighbour,   ///< a neighbour name not in N_i (or one named twice)
  kNonFinite,          ///< NaN or infinity in a value or the stamp
  kNonUnitQuaternion,  ///< | |q| - 1 | above boundary.unit_tolerance
  kOutOfRange,         ///< a bearing not of unit length, a rate above boundary.max_rate
  kFutureStamp,        ///< stamp ahead of the receiver's clock by more than boundary.max_future
  kOldStamp,           ///< stamp behind the receiver's clock by more than boundary.max_age
  kDuplicate,          ///< stamp equal to the last accepted one
  kReordered,          ///< stamp older than the last accepted one
  kImpossibleJump,     ///< moved further than boundary.max_speed * dt + boundary.jump_slack
  kPoseInvalid,        ///< the motion-capture role marked our own pose stale
};
inline constexpr std::size_t kNumSampleVerdicts = 14;
const char* to_string(SampleVerdict v);

/// The thresholds (the fleet configuration's `boundary:` section).
struct BoundaryLimits {
  double unit_tolerance = 0.01;  ///< allowed | |q| - 1 | of an orientation, | |g| - 1 | of a bearing
  double max_rate = 100.0;       ///< [1/s] bound on a bearing rate's components and a turn rate
  double max_future = 0.5;       ///< [s] a stamp may be ahead of the receiver's wall clock
  double max_age = 5.0;          ///< [s] a stamp may be behind it
  double max_speed = 1.0;        ///< [m/s] no robot moves faster (a Burger: 0.22)
  double jump_slack = 0.05;      ///< [m] added to max_speed * dt (motion-capture noise)
};

/// A stamp [s, ROS time] against the receiver's wall clock `wall_now`: finite, at most
/// max_future ahead and at most max_age behind.
SampleVerdict check_stamp(const BoundaryLimits& limits, double stamp, double wall_now);

/// A stamp against the last accepted one of the same stream (duplicate or reordered).
SampleVerdict check_order(std::optional<double> last_stamp, double stamp);

/// An orientation quaternion (x, y, z, w): finite and | |q| - 1 | <= unit_tolerance.
SampleVerdict check_quaternion(const BoundaryLimits& limits, const Eigen::Vector4d& xyzw);

/// A position p at `stamp` after `last` at `last_stamp`: |p - last| <= max_speed * dt + jump_slack.
SampleVerdict check_jump(const BoundaryLimits& limits, const Eigen::Vector2d& last, double last_stamp,
                         const Eigen::Vector2d& p, double stamp);

/// One received bearing and its rate (22): finite and, when the law uses it (`used`:
/// valid and active), |g| within unit_tolerance of 1 and |g_dot| components within max_rate.
SampleVerdict check_bearing(const BoundaryLimits& limits, const Eigen::Vector2d& g,
                            const Eigen::Vector2d& g_dot, bool used);

/// A pose as it arrives (geometry_msgs/PoseStamped, nav_msgs/Odometry's pose).
struct PoseSample {
  double stamp = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d orientation{0.0, 0.0, 0.0, 1.0};  ///< x, y, z, w
  /// Rotation about z of the orientation (the planar heading).
  double yaw() const;
};

/// Yaw (rotation about z) of a quaternion (x, y, z, w).
double yaw_of(const Eigen::Vector4d& xyzw);

/// What the pose rules remember of one stream (one robot's motion capture or odometry).
struct PoseStream {
  bool seen = false;                                   ///< a pose was accepted
  double stamp = 0.0;                                  ///< of the last accepted pose
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< its x, y (the sample's, not a head point)
  /// The last pose refused as a jump since then, if any: a second pose that agrees
  /// with it re-acquires the stream there.
  bool has_candidate = false;
  double candidate_stamp = 0.0;
  Eigen::Vector2d candidate_position = Eigen::Vector2d::Zero();
};

struct PoseAdmission {
  SampleVerdict verdict = SampleVerdict::kAccepted;
  bool restarted = false;  ///< accepted as a new start: no finite difference with the previous pose
};

/// Every rule for one pose, in this order: finite values, unit quaternion, stamp
/// window, and, once the stream has an accepted pose, order and the jump rule.
/// The jump rule applies while the last accepted pose is `fresh`; a pose beyond its
/// reach is refused and kept as a candidate, and the next pose that is within reach
/// of that candidate (and not of the last accepted pose) is accepted as a restart:
/// a robot put down elsewhere (experiment 2's relocation) is re-acquired at its
/// second pose there, while a lone spoofed pose between a robot's own is refused.
/// A stream whose last pose went stale restarts at its next pose. Updates `stream`.
PoseAdmission admit_pose(const BoundaryLimits& limits, PoseStream& stream, const PoseSample& pose,
                         bool fresh, double wall_now);

/// A velocity command (geometry_msgs/Twist(Stamped): linear.x, angular.z): finite
/// and, when stamped, within the stamp window and newer than the last accepted one.
SampleVerdict check_command(const BoundaryLimits& limits, const Eigen::Vector2d& command,
                            std::optional<double> stamp, std::optional<double> last_stamp,
                            double wall_now);

/// A relocation (rendezvous_msgs/RelocateRobot): a robot of `robots` and a finite pose.
SampleVerdict check_relocate(const std::vector<std::string>& robots, const std::string& robot,
                             const Eigen::Vector3d& pose);

/// Rejections per reason, for the logs and status messages.
class RejectionCounter {
 public:
  /// Counts one sample with verdict `v` (kAccepted is not counted); returns the
  /// number of rejections for that reason so far.
  std::uint64_t add(SampleVerdict v);
  std::uint64_t count(SampleVerdict v) const { return counts_[static_cast<std::size_t>(v)]; }
  std::uint64_t total() const;
  /// "non_finite=3 future_stamp=1" (reasons with a count, in enum order); "" for none.
  std::string summary() const;
  /// Whether the n-th rejection of a reason goes to the log: the first 20, then every 100th.
  static bool worth_logging(std::uint64_t n) { return n <= 20 || n % 100 == 0; }

 private:
  std::array<std::uint64_t, kNumSampleVerdicts> counts_{};
};

}  // namespace rendezvous::deploy
