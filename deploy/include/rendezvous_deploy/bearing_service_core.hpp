#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/graph/sensing_graph.hpp"
#include "rendezvous_deploy/config.hpp"
#include "rendezvous_deploy/sample_guard.hpp"

namespace rendezvous::deploy {

/// What happened to one motion-capture pose (the boundary checks' verdicts).
using PoseVerdict = SampleVerdict;

/// One neighbour entry of robot i's measurement set.
struct NeighbourReading {
  int j = -1;
  bool valid = false;   ///< the neighbour's pose is fresh
  bool active = false;  ///< |p_j - p_i| > delta, (22)
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  Eigen::Vector2d g_dot = Eigen::Vector2d::Zero();
};

/// Robot i's measurement set: what the motion-capture role sends it (Section V):
/// its heading and turn rate, and bearings and bearing rates to its neighbours.
struct MeasurementSet {
  double stamp = 0.0;  ///< stamp of robot i's own newest pose [s, ROS time]
  bool pose_valid = false;
  double heading = 0.0;
  double turn_rate = 0.0;
  std::vector<NeighbourReading> neighbours;  ///< in the order of graph.neighbours(i)
};

/// Rendezvous flag (23) and total neighbour distance sum_E |p_i - p_j|.
struct FleetStatus {
  bool rendezvous = false;  ///< every edge within delta and every pose fresh
  double total_distance = 0.0;
  int active_edges = 0;  ///< edges longer than delta
  int stale_robots = 0;  ///< robots with no fresh pose (never seen counts as stale)
};

/// The motion-capture role without the middleware: per-robot pose tracks (ordered
/// by stamp, velocity by finite differences of the stamps), practical bearings
/// (22) and their rates on the configured graph. Pure and single-threaded; the
/// process wraps it in a mutex.
class BearingServiceCore {
 public:
  explicit BearingServiceCore(const FleetConfig& config);

  int num_robots() const { return static_cast<int>(tracks_.size()); }
  const SensingGraph& graph() const { return graph_; }

  /// A centroid pose of robot i (stamp in ROS time), received at steady time `now`
  /// and wall time `wall_now` (the clock its stamp is checked against). It must pass
  /// admit_pose (sample_guard.hpp: finite, unit quaternion, stamp window, newer than
  /// the last accepted one, no impossible jump); a rejected sample leaves the track
  /// alone.
  PoseVerdict on_pose(int i, const PoseSample& pose, double now, double wall_now);

  bool fresh(int i, double now) const;
  /// Head point (11) of robot i's newest pose (zero before the first pose).
  Eigen::Vector2d head_point(int i) const { return tracks_[i].p; }
  MeasurementSet measurement(int i, double now) const;
  FleetStatus status(double now) const;

 private:
  struct Track {
    bool seen = false;
    double stamp = 0.0;
    double received = -1e300;  // steady time
    PoseStream stream;         // what the boundary rules keep (sample_guard.hpp)
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    Eigen::Vector2d pd = Eigen::Vector2d::Zero();
    double yaw = 0.0;
    double omega = 0.0;
  };
  SensingGraph graph_;
  double delta_;
  double stale_timeout_;
  double filter_;
  double head_offset_;
  BoundaryLimits limits_;
  std::vector<Track> tracks_;
};

}  // namespace rendezvous::deploy
