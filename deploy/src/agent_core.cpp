#include "rendezvous_deploy/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "rendezvous/control/adaptive_law.hpp"

namespace rendezvous::deploy {

std::shared_ptr<const UnicycleModel> agent_structure(const AgentConfig& a) {
  auto p = UnicycleParameters::turtlebot3_burger();
  p.head_offset = a.head_offset;
  p.mass = a.virtual_mass;
  p.inertia = a.virtual_inertia;
  return std::make_shared<const UnicycleModel>(p);
}

SafetyFilter::Parameters safety_filter_parameters(const FleetConfig& config) {
  SafetyFilter::Parameters p;
  p.body_radius = config.safety.body_radius;
  p.head_offset = config.agent.head_offset;
  p.margin = config.safety.margin;
  p.alpha = config.safety.alpha;
  p.limits = config.agent.limits;
  p.num_sectors = config.safety.num_sectors;
  p.sensor_offset = config.safety.sensor_offset;
  return p;
}

namespace {
int robot_index(const FleetConfig& c, const std::string& robot) {
  const int i = c.index_of(robot);
  if (i < 0) {
    std::string list;
    for (const auto& r : c.robots) list += (list.empty() ? "" : ", ") + r;
    throw ConfigError(c.source + ": unknown robot '" + robot + "' (configured: " + list + ")");
  }
  return i;
}

/// Law (21) on the virtual unicycle (Section V) with the agent's inertia, head point and limits.
VirtualController agent_controller(const AgentConfig& a) {
  const auto structure = agent_structure(a);
  VirtualController::Parameters p;
  p.dynamics = {a.virtual_mass, a.virtual_inertia, a.limits};
  p.head_offset = a.head_offset;
  return VirtualController(std::make_shared<const AdaptiveLaw>(structure, a.gains, a.isolated),
                           structure, p);
}
}  // namespace

AgentCore::AgentCore(const FleetConfig& config, const std::string& robot)
    : robot_(robot),
      robots_(config.robots),
      cfg_(config.agent),
      limits_(config.boundary),
      controller_(agent_controller(config.agent)) {
  const int i = robot_index(config, robot);
  const auto graph = config.graph();
  for (const auto& nb : graph.neighbours(i)) {
    neighbour_names_.push_back(config.robots[nb.j]);
    a_ij_.push_back(nb.a_ij);
  }
}

AgentState AgentCore::initial_state() const {
  AgentState s;
  s.theta_hat = cfg_.theta_hat0;
  return s;
}

AgentStep AgentCore::step(AgentState& state, const ReceivedMeasurements& in, double wall_now,
                          std::optional<Eigen::Vector2d> measured) const {
  AgentStep out;
  out.command = state.eta;
  auto reject = [&](InputVerdict v) {
    out.verdict = v;
    return out;
  };
  if (in.robot != robot_) {
    const bool known = std::find(robots_.begin(), robots_.end(), in.robot) != robots_.end();
    return reject(known ? InputVerdict::kWrongRobot : InputVerdict::kUnknownRobot);
  }
  if (in.neighbours.size() != neighbour_names_.size()) return reject(InputVerdict::kWrongSize);
  std::vector<NeighbourMeasurement> nbs(neighbour_names_.size());
  std::vector<bool> filled(neighbour_names_.size(), false);
  for (const auto& r : in.neighbours) {
    const auto it = std::find(neighbour_names_.begin(), neighbour_names_.end(), r.neighbour);
    if (it == neighbour_names_.end()) return reject(InputVerdict::kUnknownNeighbour);
    const auto k = static_cast<std::size_t>(it - neighbour_names_.begin());
    if (filled[k]) return reject(InputVerdict::kUnknownNeighbour);
    // A neighbour whose pose is stale, or within delta, contributes no bearing (22).
    const bool use = r.valid && r.active;
    if (const auto v = check_bearing(limits_, r.g, r.g_dot, use); v != InputVerdict::kAccepted)
      return reject(v);
    filled[k] = true;
    nbs[k].a_ij = a_ij_[k];
    nbs[k].g_ij = use ? Eigen::VectorXd(r.g) : Eigen::VectorXd::Zero(2);
    nbs[k].gd_ij = use ? Eigen::VectorXd(r.g_dot) : Eigen::VectorXd::Zero(2);
  }
  double heading = in.heading, turn_rate = in.turn_rate;
  if (measured) {
    heading = (*measured)[0];
    turn_rate = (*measured)[1];
  }
  if (!std::isfinite(heading) || !std::isfinite(turn_rate)) return reject(InputVerdict::kNonFinite);
  if (!(std::abs(turn_rate) <= limits_.max_rate)) return reject(InputVerdict::kOutOfRange);
  if (const auto v = check_stamp(limits_, in.stamp, wall_now); v != InputVerdict::kAccepted)
    return reject(v);
  const auto last = state.has_stamp ? std::optional<double>(state.last_stamp) : std::nullopt;
  if (const auto v = check_order(last, in.stamp); v != InputVerdict::kAccepted) return reject(v);
  if (!in.pose_valid) return reject(InputVerdict::kPoseInvalid);

  const double dt = state.has_stamp ? std::clamp(in.stamp - state.last_stamp, 0.0, cfg_.max_step) : 0.0;
  out.dt = dt;
  if (dt <= 0.0) {
    state.has_stamp = true;
    state.last_stamp = in.stamp;
    out.command = state.eta;
    return out;
  }
  // Section V's command path on the virtual unicycle (VirtualController): (21), u = J^{-T} tau
  // (NOTES item 5), (10) with saturation; then explicit Euler of theta_hat_dot.
  const std::optional<double> measured_rate = cfg_.velocity_source == VelocitySource::kMeasured
                                                  ? std::optional<double>(turn_rate)
                                                  : std::nullopt;
  const VirtualController::Step next = controller_.step(Eigen::Vector3d(0.0, 0.0, heading), state.eta,
                                                        nbs, state.theta_hat, dt, measured_rate);
  const Eigen::Vector2d eta = next.eta;
  const Eigen::Vector2d theta_hat = VirtualController::euler_theta_hat(state.theta_hat, next, dt);
  // Always on: whatever passed the checks, a non-finite result never leaves the agent.
  if (!eta.allFinite() || !theta_hat.allFinite()) return reject(InputVerdict::kNonFinite);
  state.has_stamp = true;
  state.last_stamp = in.stamp;
  state.eta = eta;
  state.theta_hat = theta_hat;
  out.command = state.eta;
  out.active_bearings = next.law.active_bearings;
  return out;
}

void save_theta_hat(const std::string& path, const std::string& robot,
                    const Eigen::Vector2d& theta_hat) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out.precision(17);
    out << "robot " << robot << "\ntheta_hat " << theta_hat[0] << " " << theta_hat[1] << "\n";
    out.flush();
    if (!out) return;
  }
  std::rename(tmp.c_str(), path.c_str());
}

std::optional<Eigen::Vector2d> load_theta_hat(const std::string& path, const std::string& robot,
                                              std::string& why) {
  std::ifstream in(path);
  if (!in) {
    why = "no state file " + path;
    return std::nullopt;
  }
  std::string k1, name, k2;
  double a = NAN, b = NAN;
  in >> k1 >> name >> k2 >> a >> b;
  if (!in || k1 != "robot" || k2 != "theta_hat") {
    why = "malformed state file " + path;
    return std::nullopt;
  }
  if (name != robot) {
    why = "state file " + path + " belongs to robot '" + name + "'";
    return std::nullopt;
  }
  if (!std::isfinite(a) || !std::isfinite(b)) {
    why = "non-finite theta_hat in " + path;
    return std::nullopt;
  }
  return Eigen::Vector2d(a, b);
}

}  // namespace rendezvous::deploy
