#include "rendezvous_deploy/sample_guard.hpp"

#include <algorithm>
#include <cmath>

namespace rendezvous::deploy {

const char* to_string(SampleVerdict v) {
  switch (v) {
    case SampleVerdict::kAccepted: return "accepted";
    case SampleVerdict::kUnknownRobot: return "unknown_robot";
    case SampleVerdict::kWrongRobot: return "wrong_robot";
    case SampleVerdict::kWrongSize: return "wrong_size";
    case SampleVerdict::kUnknownNeighbour: return "unknown_neighbour";
    case SampleVerdict::kNonFinite: return "non_finite";
    case SampleVerdict::kNonUnitQuaternion: return "non_unit_quaternion";
    case SampleVerdict::kOutOfRange: return "out_of_range";
    case SampleVerdict::kFutureStamp: return "future_stamp";
    case SampleVerdict::kOldStamp: return "old_stamp";
    case SampleVerdict::kDuplicate: return "duplicate";
    case SampleVerdict::kReordered: return "reordered";
    case SampleVerdict::kImpossibleJump: return "impossible_jump";
    case SampleVerdict::kPoseInvalid: return "pose_invalid";
  }
  return "?";
}

SampleVerdict check_stamp(const BoundaryLimits& limits, double stamp, double wall_now) {
  if (!std::isfinite(stamp)) return SampleVerdict::kNonFinite;
  if (stamp - wall_now > limits.max_future) return SampleVerdict::kFutureStamp;
  if (wall_now - stamp > limits.max_age) return SampleVerdict::kOldStamp;
  return SampleVerdict::kAccepted;
}

SampleVerdict check_order(std::optional<double> last_stamp, double stamp) {
  if (last_stamp && stamp == *last_stamp) return SampleVerdict::kDuplicate;
  if (last_stamp && stamp < *last_stamp) return SampleVerdict::kReordered;
  return SampleVerdict::kAccepted;
}

SampleVerdict check_quaternion(const BoundaryLimits& limits, const Eigen::Vector4d& q) {
  if (!q.allFinite()) return SampleVerdict::kNonFinite;
  if (!(std::abs(q.norm() - 1.0) <= limits.unit_tolerance)) return SampleVerdict::kNonUnitQuaternion;
  return SampleVerdict::kAccepted;
}

SampleVerdict check_bearing(const BoundaryLimits& limits, const Eigen::Vector2d& g,
                            const Eigen::Vector2d& g_dot, bool used) {
  if (!g.allFinite() || !g_dot.allFinite()) return SampleVerdict::kNonFinite;
  if (!used) return SampleVerdict::kAccepted;
  if (!(std::abs(g.norm() - 1.0) <= limits.unit_tolerance)) return SampleVerdict::kOutOfRange;
  if (!(g_dot.cwiseAbs().maxCoeff() <= limits.max_rate)) return SampleVerdict::kOutOfRange;
  return SampleVerdict::kAccepted;
}

SampleVerdict check_jump(const BoundaryLimits& limits, const Eigen::Vector2d& last, double last_stamp,
                         const Eigen::Vector2d& p, double stamp) {
  const double reach = limits.max_speed * std::max(stamp - last_stamp, 0.0) + limits.jump_slack;
  return (p - last).norm() <= reach ? SampleVerdict::kAccepted : SampleVerdict::kImpossibleJump;
}

double yaw_of(const Eigen::Vector4d& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

double PoseSample::yaw() const { return yaw_of(orientation); }

PoseAdmission admit_pose(const BoundaryLimits& limits, PoseStream& stream, const PoseSample& pose,
                         bool fresh, double wall_now) {
  auto refuse = [](SampleVerdict v) { return PoseAdmission{v, false}; };
  if (!pose.position.allFinite() || !std::isfinite(pose.stamp)) return refuse(SampleVerdict::kNonFinite);
  if (const auto v = check_quaternion(limits, pose.orientation); v != SampleVerdict::kAccepted)
    return refuse(v);
  if (const auto v = check_stamp(limits, pose.stamp, wall_now); v != SampleVerdict::kAccepted)
    return refuse(v);
  const Eigen::Vector2d p = pose.position.head<2>();
  bool restart = !stream.seen || !fresh;
  if (stream.seen) {
    if (const auto v = check_order(stream.stamp, pose.stamp); v != SampleVerdict::kAccepted)
      return refuse(v);
    if (fresh &&
        check_jump(limits, stream.position, stream.stamp, p, pose.stamp) != SampleVerdict::kAccepted) {
      const bool agrees = stream.has_candidate && pose.stamp > stream.candidate_stamp &&
                          check_jump(limits, stream.candidate_position, stream.candidate_stamp, p,
                                     pose.stamp) == SampleVerdict::kAccepted;
      if (!agrees) {
        stream.has_candidate = true;
        stream.candidate_stamp = pose.stamp;
        stream.candidate_position = p;
        return refuse(SampleVerdict::kImpossibleJump);
      }
      restart = true;
    }
  }
  stream.seen = true;
  stream.stamp = pose.stamp;
  stream.position = p;
  stream.has_candidate = false;
  return {SampleVerdict::kAccepted, restart};
}

SampleVerdict check_command(const BoundaryLimits& limits, const Eigen::Vector2d& command,
                            std::optional<double> stamp, std::optional<double> last_stamp,
                            double wall_now) {
  if (!command.allFinite()) return SampleVerdict::kNonFinite;
  if (!stamp) return SampleVerdict::kAccepted;
  if (const auto v = check_stamp(limits, *stamp, wall_now); v != SampleVerdict::kAccepted) return v;
  return check_order(last_stamp, *stamp);
}

SampleVerdict check_relocate(const std::vector<std::string>& robots, const std::string& robot,
                             const Eigen::Vector3d& pose) {
  if (std::find(robots.begin(), robots.end(), robot) == robots.end())
    return SampleVerdict::kUnknownRobot;
  return pose.allFinite() ? SampleVerdict::kAccepted : SampleVerdict::kNonFinite;
}

std::uint64_t RejectionCounter::add(SampleVerdict v) {
  if (v == SampleVerdict::kAccepted) return 0;
  return ++counts_[static_cast<std::size_t>(v)];
}

std::uint64_t RejectionCounter::total() const {
  std::uint64_t t = 0;
  for (const auto c : counts_) t += c;
  return t;
}

std::string RejectionCounter::summary() const {
  std::string out;
  for (std::size_t k = 1; k < kNumSampleVerdicts; ++k) {
    if (counts_[k] == 0) continue;
    out += (out.empty() ? "" : " ") + std::string(to_string(static_cast<SampleVerdict>(k))) + "=" +
           std::to_string(counts_[k]);
  }
  return out;
}

}  // namespace rendezvous::deploy
