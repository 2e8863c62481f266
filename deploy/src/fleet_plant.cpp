#include "rendezvous_deploy/fleet_plant.hpp"

#ifdef RENDEZVOUS_WITH_MUJOCO
#include "rendezvous/mujoco/mujoco_plant.hpp"
#endif

namespace rendezvous::deploy {

namespace {
VelocityTrackingUnicycle::Parameters plant_parameters(const SimulatorConfig& s) {
  VelocityTrackingUnicycle::Parameters p;
  p.time_constant = s.time_constant;
  p.head_offset = s.head_offset;
  p.limits = s.limits;
  return p;
}

/// simulator.plant: mujoco (docs/physics.md): the Burgers as a MuJoCo world, built
/// from the default or the configured MJCF (config.cpp refuses mujoco in a build
/// without it).
std::shared_ptr<const Plant> physics_plant(const FleetConfig& config) {
#ifdef RENDEZVOUS_WITH_MUJOCO
  if (config.simulator.plant == "mujoco") {
    MujocoPlantSettings s;
    s.model_file = config.simulator.plant_model == "default" ? MujocoPlant::default_model_file()
                                                             : config.simulator.plant_model;
    return std::make_shared<const MujocoPlant>(s, config.num_robots());
  }
#endif
  (void)config;
  return nullptr;
}
}  // namespace

FleetPlant::FleetPlant(const FleetConfig& config)
    : robot_(plant_parameters(config.simulator)),
      physics_(physics_plant(config)),
      command_timeout_(config.simulator.command_timeout),
      x_(config.num_robots(), State::Zero()),
      cmd_(config.num_robots(), Eigen::Vector2d::Zero()),
      cmd_time_(config.num_robots(), -1e300) {
  if (physics_) {
    physics_state_ = physics_->make_state(std::vector<UnicycleState>(x_.begin(), x_.end()));
    physics_cmd_.assign(x_.size(), Eigen::Vector2d::Zero());
  }
  for (int i = 0; i < config.num_robots(); ++i) {
    const auto it = config.simulator.initial.find(config.robots[i]);
    if (it != config.simulator.initial.end()) relocate(i, it->second);
  }
}

bool FleetPlant::stopped(int i, double now) const { return command_age(i, now) > command_timeout_; }

void FleetPlant::set_command(int i, const Eigen::Vector2d& cmd, double now) {
  cmd_.at(i) = cmd;
  cmd_time_.at(i) = now;
}

void FleetPlant::relocate(int i, const Eigen::Vector3d& pose) {
  x_.at(i) << pose[0], pose[1], pose[2], 0.0, 0.0;
  if (physics_) physics_->place(*physics_state_, i, x_[i]);
}

void FleetPlant::step(double dt, double now) {
  if (physics_) {
    for (int i = 0; i < num_robots(); ++i)
      physics_cmd_[i] =
          stopped(i, now) ? Eigen::Vector2d::Zero() : robot_.parameters().limits.clamp(cmd_[i]);
    physics_->step(*physics_state_, now, dt, physics_cmd_);
    for (int i = 0; i < num_robots(); ++i) x_[i] = physics_->robot_state(*physics_state_, i);
    return;
  }
  for (int i = 0; i < num_robots(); ++i) {
    const Eigen::Vector2d u = stopped(i, now) ? Eigen::Vector2d::Zero() : cmd_[i];
    State& x = x_[i];
    if (robot_.parameters().time_constant == 0.0) {
      const Eigen::Vector2d v = robot_.exact_velocity(u);
      x[3] = v[0];
      x[4] = v[1];
    }
    const State k1 = robot_.derivative(x, u);
    const State k2 = robot_.derivative(x + 0.5 * dt * k1, u);
    const State k3 = robot_.derivative(x + 0.5 * dt * k2, u);
    const State k4 = robot_.derivative(x + dt * k3, u);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

}  // namespace rendezvous::deploy
