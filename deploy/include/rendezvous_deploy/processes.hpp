#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "rendezvous_deploy/config.hpp"

namespace rendezvous::deploy {

/// Common options of every fleet process.
struct ProcessOptions {
  double duration = 0.0;                   ///< stop after this many seconds; 0 = until SIGINT/SIGTERM
  std::optional<int> domain;               ///< overrides ROS_DOMAIN_ID
  bool quiet = false;                      ///< `up`: no progress lines
  std::string record;                      ///< `up`: record every topic into this MCAP file (empty: no)
  int live_port = -1;                      ///< `up`: serve the live view on this port (-1: no; 0: any)
  std::string live_address = "127.0.0.1";  ///< `up`: the live view's address
  int domain_id() const;
};

/// The motion-capture role: subscribes to every robot's PoseStamped, publishes
/// each robot's BearingMeasurements on each of its poses, the RendezvousStatus
/// at sensing.status_rate_hz, and writes <log_dir>/bearing_service.csv (one row
/// per status) and <log_dir>/bearing_service.events.log. Returns the exit code.
int run_bearing_service(const FleetConfig& config, const ProcessOptions& options);

/// One robot agent (Section V's on-board virtual controller).
int run_agent(const FleetConfig& config, const std::string& robot, const ProcessOptions& options);

/// The fleet simulator (N Burgers + motion capture + odometry).
int run_simulator(const FleetConfig& config, const ProcessOptions& options);

/// `rendezvous-fleet record`: subscribes to every topic of the fleet (per robot the
/// mocap pose, bearings, cmd_vel, odometry and agent status; the rendezvous status
/// and the relocation topic) and writes each sample, CDR-encoded with its ros2msg
/// schema, into the MCAP file recorder.mcap (closed on SIGINT/SIGTERM or after the
/// duration; written as `<file>.partial` until then), and/or serves the samples
/// live over the Foxglove WebSocket protocol (FoxgloveServer). Returns the exit code.
struct RecorderOptions {
  std::string mcap;                        ///< MCAP file to write (empty: none)
  int live_port = -1;                      ///< Foxglove WebSocket port (-1: none, 0: any free)
  std::string live_address = "127.0.0.1";  ///< its address; anything but loopback exposes the data
};
int run_recorder(const FleetConfig& config, const ProcessOptions& options,
                 const RecorderOptions& recorder);

/// Publishes one RelocateRobot command (reliable) and waits for the simulator to
/// acknowledge it (up to `wait` seconds). Returns 0 when delivered, and then sets
/// `acknowledged_at` (when given) to the steady_seconds() of the acknowledgement.
int send_relocate(const FleetConfig& config, const std::string& robot, const Eigen::Vector3d& pose,
                  const ProcessOptions& options, double wait = 5.0, double* acknowledged_at = nullptr);

/// `rendezvous-fleet up CONFIG`: starts the simulator (when enabled), the bearing
/// service and one agent per robot as child processes of `self_exe`, runs the
/// configured relocation events, and stops everything on SIGINT/SIGTERM or after
/// the duration. With options.record, a recorder (run_recorder) is started first and
/// stopped last. Child output goes to <log_dir>/<process>.out. Prints progress
/// (time, total distance, flag (23)) on stderr unless options.quiet, writes the run
/// output (summary.json, timeseries.csv, robots.csv) into log_dir at the end and a
/// final line saying whether and when rendezvous was reached.
int run_fleet_up(const std::string& config_path, const FleetConfig& config,
                 const ProcessOptions& options, const std::string& self_exe);

/// Latency benchmark: mocap pose in -> cmd_vel out through a real bearing service
/// and one agent process per robot (TwistStamped carries the pose stamp).
int run_latency_bench(const std::string& config_path, const FleetConfig& config,
                      const ProcessOptions& options, const std::string& self_exe, double rate_hz);

}  // namespace rendezvous::deploy
