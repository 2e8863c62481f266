#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/graph/sensing_graph.hpp"
#include "rendezvous/vehicle/velocity_limits.hpp"
#include "rendezvous_deploy/sample_guard.hpp"

namespace rendezvous::deploy {

/// A configuration file that cannot be used. The message names the file, the key
/// and what was expected, e.g. "fleet.yaml: graph.edges[3]: unknown robot 'tb3_9'".
class ConfigError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// Which ROS 2 message the agents publish on cmd_vel. TurtleBot3's bringup
/// subscribes to geometry_msgs/Twist unless its `enable_stamped_cmd_vel`
/// parameter is true, in which case it expects geometry_msgs/TwistStamped.
enum class CmdVelType { kTwist, kTwistStamped };

/// Where an agent takes its own heading and turn rate from.
enum class HeadingSource {
  kBearings,  ///< the motion-capture role sends them with the bearings (Section V)
  kOdometry,  ///< the robot's own nav_msgs/Odometry
};

/// Which velocity goes into the law's own state x = [., ., phi, v, omega].
enum class VelocitySource {
  kVirtual,   ///< the virtual dynamics' (v, omega): the system law (21) controls (default)
  kMeasured,  ///< v from the virtual dynamics, omega as measured (heading source)
};

enum class TransportKind {
  kSharedMemory,  ///< Fast DDS shared memory only: one host, nothing on any NIC
  kUdpLoopback,   ///< UDPv4 restricted to 127.0.0.1
  kUdp,           ///< UDPv4 on the listed interfaces, unicast to initial peers
};

struct TransportConfig {
  TransportKind kind = TransportKind::kSharedMemory;
  std::vector<std::string> interfaces;     ///< kUdp: allowed interface addresses
  std::vector<std::string> initial_peers;  ///< kUdp: unicast discovery peers
  /// How many participant IDs (ports) Fast DDS tries at each port-less initial peer
  /// (its maxInitialPeersRange). 0 = the default: for kUdpLoopback every ID Fast DDS
  /// can assign on one host (peer_range_for); for kUdp, robots + 4 per peer address.
  int participants_per_host = 0;
  /// DDS Security (docs/deployment.md, "A secure fleet"): an SROS2-style keystore
  /// (`rendezvous-fleet keystore create`) from the top-level `security: {keystore: DIR}`
  /// block; every process then authenticates as its enclave, is allowed only its own
  /// topics, and encrypts what it sends. Empty: security off.
  std::string keystore;
};

/// Topic name templates; "{robot}" is replaced by the robot name. ROS names
/// (leading '/'); the DDS topic is "rt" + name.
struct TopicConfig {
  std::string cmd_vel = "/{robot}/cmd_vel";
  CmdVelType cmd_vel_type = CmdVelType::kTwist;
  std::string mocap_pose = "/vrpn_mocap/{robot}/pose";
  std::string odom = "/{robot}/odom";
  std::string bearings = "/{robot}/bearings";
  std::string agent_status = "/{robot}/agent_status";
  std::string rendezvous_status = "/rendezvous/status";
  std::string relocate = "/fleet_sim/relocate";
  std::string scan = "/{robot}/scan";  ///< sensor_msgs/LaserScan, frame <robot>/base_scan
};

struct SensingConfig {
  double delta = 0.6;            ///< practical-bearing threshold of (22) [m]
  double stale_timeout = 0.3;    ///< a pose older than this is stale [s]
  double velocity_filter = 1.0;  ///< weight of the newest finite difference, (0, 1]
  double status_rate_hz = 20.0;  ///< rendezvous status and log rows
};

struct AgentConfig {
  ControllerGains gains{5.0, 0.5};
  IsolatedPolicy isolated = IsolatedPolicy::kDampToRest;
  double head_offset = 0.1;          ///< l [m] of the law's unicycle structure (11)
  double virtual_mass = 1.0;         ///< m_v of VirtualUnicycle
  double virtual_inertia = 2.45e-3;  ///< I_v of VirtualUnicycle
  VelocityLimits limits{0.22, 2.84};
  double input_timeout = 0.3;      ///< inputs older than this -> zero command + fault [s]
  double watchdog_rate_hz = 50.0;  ///< fixed rate of the watchdog / zero commands
  double max_step = 0.05;          ///< largest dt used for one step of the virtual dynamics [s]
  HeadingSource heading_source = HeadingSource::kBearings;
  VelocitySource velocity_source = VelocitySource::kVirtual;
  Eigen::Vector2d theta_hat0 = Eigen::Vector2d::Zero();
  bool persist_theta_hat = true;
  std::string state_dir = "fleet_state";
};

/// Loss and delay applied by a receiver to its own robot link, in user space
/// (for hosts without sch_netem; see docs/deployment.md).
struct ImpairmentConfig {
  double loss = 0.0;   ///< drop probability in [0, 1)
  double delay = 0.0;  ///< added delay [s], >= 0
  bool enabled() const { return loss > 0.0 || delay > 0.0; }
};

/// Scheduling of every fleet process (docs/deployment.md, "Latency"): SCHED_FIFO at
/// `priority` (1-99) when > 0, so DDS callbacks preempt ordinary jobs on a shared
/// core; with lock_memory, mlockall() keeps the pages resident. Needs CAP_SYS_NICE
/// (root, or a limits.conf rtprio entry); without it the process says so in one
/// line and runs with normal scheduling.
struct RealtimeConfig {
  int priority = 0;
  bool lock_memory = false;
};

/// The simulated LiDAR of every robot (rendezvous::LidarModel; docs/safety.md).
/// Defaults: a Burger's LDS-01.
struct LidarConfig {
  bool enabled = true;      ///< publish /<robot>/scan
  double rate_hz = 5.0;     ///< scans per second
  int num_beams = 360;      ///< over 360 degrees from angle 0
  double range_min = 0.12;  ///< [m]
  double range_max = 3.5;   ///< [m]
};

struct SimulatorConfig {
  bool enabled = true;
  double rate_hz = 200.0;        ///< integration rate (RK4)
  double mocap_rate_hz = 100.0;  ///< PoseStamped rate
  double odom_rate_hz = 50.0;
  double time_constant = 0.1;    ///< velocity-tracking lag [s]
  double command_timeout = 0.5;  ///< robot stops when cmd_vel is older [s]
  double head_offset = 0.1;
  VelocityLimits limits{0.22, 2.84};
  std::map<std::string, Eigen::Vector3d> initial;  ///< centroid pose per robot
  /// Radius [m] of every robot's disc footprint about its centroid (the axle centre),
  /// the body the other robots' LiDARs see. A Burger's 138 x 178 mm body reaches
  /// about 0.11 m from its centre.
  double footprint_radius = 0.11;
  LidarConfig lidar;
  /// What moves the robots: "kinematic" (VelocityTrackingUnicycle, the default) or
  /// "mujoco" (the MuJoCo world of Burgers of docs/physics.md, MujocoPlant).
  std::string plant = "kinematic";
  /// plant: mujoco only: the single-robot MJCF, "default" = the installed Burger.
  std::string plant_model = "default";
};

enum class SafetyFilterKind {
  kNone,  ///< cmd_vel is the law's command (default)
  kCbf,   ///< rendezvous::SafetyFilter on the robot's own /<robot>/scan
};

/// The agents' safety filter between the law and cmd_vel (docs/safety.md,
/// docs/deployment.md "LiDAR scans and the safety filter").
struct SafetyConfig {
  SafetyFilterKind filter = SafetyFilterKind::kNone;
  double margin = 0.05;       ///< clearance to keep [m], >= 0
  double alpha = 2.0;         ///< CBF gain [1/s]
  double body_radius = 0.11;  ///< own footprint radius [m]; default simulator.footprint_radius
  int num_sectors = 36;       ///< constraints: nearest scan point per sector
  double scan_timeout = 0.5;  ///< a scan older than this is no scan: zero command [s]
  /// [m] the LiDAR's origin in the robot's frame (x forward from the centroid); the
  /// simulator's is at the centroid, a real Burger's at (-0.032, 0).
  Eigen::Vector2d sensor_offset = Eigen::Vector2d::Zero();
};

struct RelocateEvent {
  double time = 0.0;
  std::string robot;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
};

struct FleetConfig {
  std::string source;  ///< file name, for messages
  std::string name = "fleet";
  std::vector<std::string> robots;
  std::vector<std::pair<int, int>> edges;  ///< robot indices
  double weight = 0.06;                    ///< a_ij on every edge
  TopicConfig topics;
  SensingConfig sensing;
  AgentConfig agent;
  SimulatorConfig simulator;
  TransportConfig transport;
  ImpairmentConfig impairment;
  RealtimeConfig realtime;
  SafetyConfig safety;
  BoundaryLimits boundary;  ///< checks on every sample taken from DDS (sample_guard.hpp)
  std::string log_dir = "fleet_logs";
  std::vector<RelocateEvent> events;

  int num_robots() const { return static_cast<int>(robots.size()); }
  /// Index of a robot name, or -1.
  int index_of(const std::string& robot) const;
  /// The sensing graph with a_ij = weight. Validated by load_fleet_config.
  SensingGraph graph() const;
  /// A topic template with {robot} substituted.
  static std::string topic_for(const std::string& pattern, const std::string& robot);
};

/// Parses and validates a fleet configuration. Throws ConfigError with a message
/// naming the file and key on a malformed file, unknown keys or robot names,
/// graphs naming robots that are not in `robots`, disconnected graphs and
/// out-of-range values.
FleetConfig load_fleet_config(const std::string& path);
FleetConfig parse_fleet_config(const std::string& yaml_text, const std::string& source);

/// ROS_DOMAIN_ID from the environment (0 when unset). Throws ConfigError when it
/// is set but not an integer in [0, 232].
int ros_domain_id();

}  // namespace rendezvous::deploy
