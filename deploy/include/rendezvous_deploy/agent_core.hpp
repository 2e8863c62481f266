#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/safety/safety_filter.hpp"
#include "rendezvous/vehicle/virtual_controller.hpp"
#include "rendezvous_deploy/config.hpp"
#include "rendezvous_deploy/sample_guard.hpp"

namespace rendezvous::deploy {

/// The virtual unicycle (Section V) an agent runs law (21) on: the Burger's geometry
/// with agent.virtual_mass, agent.virtual_inertia and agent.head_offset.
std::shared_ptr<const UnicycleModel> agent_structure(const AgentConfig& agent);

/// The agent's safety filter (config `safety:`): the law's head point (agent.head_offset)
/// and limits (agent.limits), the body radius, margin, alpha, sectors and sensor
/// offset of `safety:`.
SafetyFilter::Parameters safety_filter_parameters(const FleetConfig& config);

/// One neighbour entry as the agent receives it (decoded from the wire).
struct ReceivedBearing {
  std::string neighbour;
  bool valid = false;
  bool active = false;
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  Eigen::Vector2d g_dot = Eigen::Vector2d::Zero();
};

/// A decoded bearing message for one robot.
struct ReceivedMeasurements {
  std::string robot;
  double stamp = 0.0;
  bool pose_valid = false;
  double heading = 0.0;
  double turn_rate = 0.0;
  std::vector<ReceivedBearing> neighbours;
};

/// What happened to one bearing message (the boundary checks' verdicts).
using InputVerdict = SampleVerdict;

/// The state an agent owns (drake-style Context): virtual velocity eta = (v, omega)
/// of VirtualUnicycle, theta_hat of (21), and the newest accepted stamp.
struct AgentState {
  Eigen::Vector2d eta = Eigen::Vector2d::Zero();
  Eigen::Vector2d theta_hat = Eigen::Vector2d::Zero();
  bool has_stamp = false;
  double last_stamp = 0.0;
};

struct AgentStep {
  InputVerdict verdict = InputVerdict::kAccepted;
  Eigen::Vector2d command = Eigen::Vector2d::Zero();  ///< saturated (v, omega)
  double dt = 0.0;
  int active_bearings = 0;
};

/// Robot i's controller without the middleware: checks one bearing message
/// against the configuration, then runs Section V's command path (VirtualController,
/// the simulator's too): law (21) on x = [0, 0, phi, v, omega], u = J^{-T} tau (NOTES
/// item 5), the virtual dynamics (10) with saturation, and explicit Euler of
/// theta_hat_dot. Immutable; the state is passed in.
class AgentCore {
 public:
  AgentCore(const FleetConfig& config, const std::string& robot);

  const std::string& robot() const { return robot_; }
  const std::vector<std::string>& neighbour_names() const { return neighbour_names_; }
  AgentState initial_state() const;

  /// Validates `in` and, when accepted, advances `state` by dt = stamp - last
  /// stamp (clamped to [0, max_step]; the first accepted sample only sets the
  /// stamp). The checks: addressed to this robot, exactly its neighbours, finite
  /// values, the stamp within the boundary window of the receiver's wall clock
  /// `wall_now` (check_stamp) and newer than the last accepted one (check_order).
  /// `measured_heading_rate` overrides the message's heading and turn rate when the
  /// heading comes from odometry. Rejections leave `state` unchanged; an accepted
  /// message with pose_valid false is a kPoseInvalid rejection.
  AgentStep step(AgentState& state, const ReceivedMeasurements& in, double wall_now,
                 std::optional<Eigen::Vector2d> measured_heading_rate = std::nullopt) const;

  /// Resets the virtual velocity after a fault (the robot is stopped).
  static void stop(AgentState& state) {
    state.eta.setZero();
    state.has_stamp = false;
  }

 private:
  std::string robot_;
  std::vector<std::string> robots_;  ///< the fleet's, to tell a foreign robot from an unknown one
  std::vector<std::string> neighbour_names_;
  std::vector<double> a_ij_;
  AgentConfig cfg_;
  BoundaryLimits limits_;
  VirtualController controller_;  ///< law (21) on the virtual unicycle (10), Section V
};

/// theta_hat state file: "robot <name>\ntheta_hat <m> <I/l^2>\n". Written to a
/// temporary file and renamed, so a crash never leaves a torn file.
void save_theta_hat(const std::string& path, const std::string& robot, const Eigen::Vector2d& theta_hat);
/// The persisted theta_hat, or nullopt with `why` set (missing file, other robot,
/// malformed or non-finite content).
std::optional<Eigen::Vector2d> load_theta_hat(const std::string& path, const std::string& robot,
                                              std::string& why);

}  // namespace rendezvous::deploy
