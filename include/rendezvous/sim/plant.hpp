#pragma once

#include <memory>
#include <span>
#include <string>

#include <Eigen/Dense>

namespace rendezvous {

/// One robot's state as a plant reports it: the unicycle state [x_o, y_o, phi, v, omega]
/// of (9)-(10), p_o the wheel-axle centre.
using UnicycleState = Eigen::Matrix<double, 5, 1>;

/// The mutable part of a plant during one run (a physics engine's data). Owned by the
/// run that made it with Plant::make_state(); the Plant itself stays immutable.
class PlantState {
 public:
  virtual ~PlantState() = default;
};

/// A team of velocity-commanded differential-drive robots that the simulator steps in
/// lockstep with the controller (docs/physics.md). Section V's velocity path sends each
/// robot a command (v, omega) once per controller step; the plant holds it over the
/// step, advances, and reports every robot's state, from which the head point (11) and
/// the bearings are computed as for the model's own dynamics.
///
/// A SimulationSetup without a plant integrates VelocityTrackingUnicycle (the EL model's
/// velocity path) inside the run's RK4 step; a MujocoPlant (rendezvous/mujoco) is the
/// physics-engine implementation. Non-virtual public methods check their arguments and
/// call the private do_ methods (NVI).
class Plant {
 public:
  virtual ~Plant() = default;

  /// "mujoco", ...: what the run's engine note and the resolved scenario call it.
  std::string name() const { return do_name(); }
  int num_robots() const { return do_num_robots(); }

  /// A fresh run state with robot i at `initial[i]`. Throws InvalidArgument unless
  /// there is one finite state per robot.
  std::unique_ptr<PlantState> make_state(std::span<const UnicycleState> initial) const;

  /// Advances `state` from time t by dt > 0; robot i tracks commands[i] = (v, omega),
  /// held over the step. Not checked beyond debug asserts (the hot path).
  void step(PlantState& state, double t, double dt, std::span<const Eigen::Vector2d> commands) const {
    do_step(state, t, dt, commands);
  }

  /// Robot i's state; NaN entries once the plant has failed (the run then diverges).
  UnicycleState robot_state(const PlantState& state, int i) const { return do_robot_state(state, i); }

  /// Puts robot i at `x` (Experiment 2's relocation: a pose at rest).
  void place(PlantState& state, int i, const UnicycleState& x) const;

 private:
  virtual std::string do_name() const = 0;
  virtual int do_num_robots() const = 0;
  virtual std::unique_ptr<PlantState> do_make_state(std::span<const UnicycleState> initial) const = 0;
  virtual void do_step(PlantState& state, double t, double dt,
                       std::span<const Eigen::Vector2d> commands) const = 0;
  virtual UnicycleState do_robot_state(const PlantState& state, int i) const = 0;
  virtual void do_place(PlantState& state, int i, const UnicycleState& x) const = 0;
};

}  // namespace rendezvous
