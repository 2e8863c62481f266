#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/control/lyapunov.hpp"

namespace rendezvous {

/// Expected outcomes of a run (not exceptions).
enum class RunStatus {
  kOk,           ///< ran to the end (or to the rendezvous stop condition)
  kDiverged,     ///< a state became non-finite or exceeded the divergence bound
  kCoincidence,  ///< delta = 0 with the kStop policy and two neighbours met
};

const char* to_string(RunStatus status);

/// One robot at one output sample.
struct RobotSample {
  Eigen::VectorXd q;                        ///< generalized position (the head point for a unicycle)
  Eigen::VectorXd qd;                       ///< generalized velocity
  Eigen::VectorXd x;                        ///< physical state
  Eigen::VectorXd tau;                      ///< generalized force applied
  Eigen::VectorXd u;                        ///< native input applied
  Eigen::VectorXd theta_hat;                ///< parameter estimate
  double speed = 0.0;                       ///< |qd|
  std::optional<double> heading, v, omega;  ///< when the model has states named phi, v, omega
};

/// The team at one output sample.
struct TeamSample {
  double t = 0.0;
  double total_distance = 0.0;  ///< sum over edges |q_i - q_j| (Figs. 5 and 10)
  bool rendezvous = false;      ///< Delta of (23)
  LyapunovValue V;              ///< (7)
  double V_dot = 0.0;           ///< (8) as corrected, -sum(k_c|s|^2 + |qd_r|^2)
  int active_edges = 0;         ///< edges with |q_i - q_j| > delta
  double spread = 0.0;          ///< largest pairwise distance
  /// Smallest gap between two robots' bodies, |c_i - c_j| - r_i - r_j over every pair
  /// (docs/bodies.md), negative when bodies overlap; null with one robot.
  std::optional<double> min_clearance;
  std::vector<RobotSample> robots;
};

struct EventOutcome {
  double time = 0.0;
  int robot = 0;
  bool lost = false;                    ///< Delta was 1 just before and 0 just after
  std::optional<double> regained_time;  ///< first time Delta = 1 at or after the event
};

/// Two robots whose bodies overlapped during a run (docs/bodies.md).
struct CollisionPair {
  int a = 0, b = 0;              ///< robot indices, a < b
  long onsets = 0;               ///< contact onsets (collisions) of this pair
  double first_time = 0.0;       ///< time of the first onset [s]
  double contact_time = 0.0;     ///< total time in contact [s]
  double max_penetration = 0.0;  ///< largest overlap r_a + r_b - |c_a - c_b| [m]
};

struct RunSummary {
  RunStatus status = RunStatus::kOk;
  std::string message;  ///< why the run stopped early, empty if it did not
  std::optional<int> failed_robot;
  std::optional<double> failed_time;
  double end_time = 0.0;
  bool rendezvous_reached = false;        ///< Delta = 1 at some time
  std::optional<double> rendezvous_time;  ///< first time Delta = 1
  bool rendezvous_at_end = false;
  std::vector<EventOutcome> events;
  double final_total_distance = 0.0;
  double final_spread = 0.0;
  std::vector<double> peak_speed;          ///< per robot, max |qd| over all steps
  std::vector<double> max_theta_hat_norm;  ///< per robot
  std::vector<double> peak_linear_speed;   ///< per robot, max |v| (models with a state "v"), else 0
  std::vector<double> peak_angular_speed;  ///< per robot, max |omega| (state "omega"), else 0
  /// per robot, component-wise max |u| applied at step ends (a sampled law or realism;
  /// empty vectors otherwise); empty on the optimised engine's force path with a
  /// continuous law (not computed)
  std::vector<Eigen::VectorXd> peak_input;
  /// Control effort: integral over the run of sum_i |tau_i|^2 [N^2 s for a unicycle's
  /// head point], tau_i the generalized force of the input applied (right-endpoint rule
  /// over the integrator steps; docs/simulator.md gives the engines' agreement). Null
  /// when a robot's law outputs no force (LawOutput::kVelocity).
  std::optional<double> control_effort;
  /// Sensing limits (range, field of view): the sensed graph split into several
  /// components at some sample (docs/realism.md).
  bool sensing_disconnected = false;
  std::optional<double> first_disconnected_time;
  double disconnected_duration = 0.0;  ///< total time over samples with > 1 component [s]
  int max_sensing_components = 1;
  long sensor_samples = 0;             ///< samples taken by the sensor pipeline (0 = ideal sensing)
  bool lyapunov_nonincreasing = true;  ///< V non-increasing over every step with no edge switch
  double lyapunov_max_increase = 0.0;  ///< largest V(t+h) - V(t) over steps with no edge switch
  // Bodies (docs/bodies.md), from CollisionMonitor: every pair of robots, at every step.
  long collisions = 0;                         ///< contact onsets over all pairs
  std::optional<double> first_collision_time;  ///< first onset
  std::vector<CollisionPair> collision_pairs;  ///< pairs that touched, by (a, b)
  double contact_time = 0.0;                   ///< time with at least one pair in contact [s]
  double max_penetration = 0.0;                ///< largest overlap of any pair [m]
  std::optional<double> min_clearance;         ///< smallest gap over the run [m]; null with one robot
  std::optional<double> min_clearance_time;    ///< when it occurred
  std::optional<std::pair<int, int>> min_clearance_pair;  ///< which pair
  // The safety filter (docs/safety.md): one command = one robot's (v, omega) at one
  // control update.
  long safety_commands = 0;             ///< commands the filter saw
  long safety_interventions = 0;        ///< of those, changed by it
  long safety_infeasible = 0;           ///< of those, with no command meeting every constraint
  double safety_max_correction = 0.0;   ///< largest |u - u_des| [m/s] (head-point velocity)
  double safety_mean_correction = 0.0;  ///< mean |u - u_des| over the interventions [m/s]
  double safety_intervention_time =
      0.0;               ///< time over which an intervened command was applied, summed over robots [s]
  long lidar_scans = 0;  ///< scans taken (robots x scan times)
  long edge_switches = 0;
  std::optional<double> first_switch_off_time;  ///< first time an edge came within delta
  long steps = 0;
  long rejected_steps = 0;
  double wall_time_s = 0.0;
};

struct RunResult {
  RunSummary summary;
  std::vector<TeamSample> samples;  ///< empty when OutputSettings::record is false
  std::string engine;               ///< the engine that ran: "optimised" or "reference"
  std::string engine_note;          ///< empty, or one line: why the optimised engine did not run it
};

}  // namespace rendezvous
