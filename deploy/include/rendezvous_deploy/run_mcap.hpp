#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "rendezvous/sim/run_result.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous::deploy {

/// Writes a simulated run as an MCAP recording with the fleet's topics and ROS 2
/// types (docs/file-formats.md, "run.mcap"), so one viewer opens a simulation and a
/// fleet recording alike. Per output sample, at its simulated time (t = 0 is the
/// epoch; header stamps and log times agree):
///   /vrpn_mocap/<r>/pose  geometry_msgs/PoseStamped  q (z = 0 in 2-D), yaw = heading
///   /<r>/odom             nav_msgs/Odometry          the same pose; twist (v, omega) when
///                                                    the model has them, else qd as linear
///   /<r>/bearings         rendezvous_msgs/BearingMeasurements  (22) and its rate on the
///                                                    setup's graph with its delta (g and
///                                                    g_dot zero unless d = 2)
///   /rendezvous/status    rendezvous_msgs/RendezvousStatus     flag (23), total distance
/// Throws OutputError on I/O failure; the file is complete only once renamed into place.
void write_run_mcap(const std::string& path, const SimulationSetup& setup, const RunResult& result);

/// The messages of write_run_mcap, one sample at a time: the MCAP file and the live
/// view of `rendezvous run --foxglove` (FoxgloveServer) both encode with this.
class RunMessages {
 public:
  struct Topic {
    std::string topic;  ///< ROS name
    std::string type;   ///< e.g. "geometry_msgs/msg/PoseStamped"
  };
  using Emit =
      std::function<void(std::size_t topic, std::uint64_t t_ns, std::span<const std::uint8_t> cdr)>;

  explicit RunMessages(const SimulationSetup& setup);
  const std::vector<Topic>& topics() const { return topics_; }
  /// Calls emit for every message of `sample` (topic: an index into topics()), CDR
  /// bytes with their encapsulation header, at t_ns = the sample's time.
  void encode(const TeamSample& sample, const Emit& emit);

 private:
  const SimulationSetup& setup_;
  std::vector<Topic> topics_;
  std::uint64_t sequence_ = 0;
};

}  // namespace rendezvous::deploy
