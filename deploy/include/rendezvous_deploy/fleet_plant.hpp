#pragma once

#include <vector>

#include <Eigen/Dense>

#include "rendezvous/vehicle/velocity_tracking_unicycle.hpp"
#include "rendezvous_deploy/config.hpp"

namespace rendezvous::deploy {

/// N TurtleBot3 Burgers as the fleet simulator runs them: VelocityTrackingUnicycle
/// (kinematics (9), first-order lag, hardware limits) integrated with RK4, each
/// driven by its newest cmd_vel. Like the robot's firmware, a robot whose
/// commands are older than command_timeout is given a zero command.
class FleetPlant {
 public:
  using State = Eigen::Matrix<double, 5, 1>;  // [x_o, y_o, phi, v, omega]

  explicit FleetPlant(const FleetConfig& config);

  int num_robots() const { return static_cast<int>(x_.size()); }
  const State& state(int i) const { return x_.at(i); }
  /// True when robot i's command has timed out (or never arrived).
  bool stopped(int i, double now) const;
  double command_age(int i, double now) const { return now - cmd_time_.at(i); }

  void set_command(int i, const Eigen::Vector2d& cmd, double now);
  /// Experiment 2's disturbance: robot i picked up and put down at rest.
  void relocate(int i, const Eigen::Vector3d& pose);
  /// Advances every robot by dt with one RK4 step at steady time `now`.
  void step(double dt, double now);

 private:
  VelocityTrackingUnicycle robot_;
  double command_timeout_;
  std::vector<State> x_;
  std::vector<Eigen::Vector2d> cmd_;
  std::vector<double> cmd_time_;
};

}  // namespace rendezvous::deploy
