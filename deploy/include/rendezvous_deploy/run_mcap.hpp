#pragma once

#include <string>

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

}  // namespace rendezvous::deploy
