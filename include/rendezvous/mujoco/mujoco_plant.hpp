#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/sim/plant.hpp"
#include "rendezvous/vehicle/differential_drive.hpp"

namespace rendezvous {

/// At `time`, robot `robot` carries `mass` kg more (a negative mass unloads): the
/// paper's "payload changes" (docs/physics.md). Added at the chassis' centre of mass.
struct PayloadChange {
  double time = 0.0;
  int robot = 0;
  double mass = 0.0;
};

/// Everything a MujocoPlant is built from. The impairments are named after the
/// paper's practical issues; each is a value for the [left, right] wheel plus a
/// per-robot, per-wheel normal spread drawn from `seed` (docs/physics.md).
struct MujocoPlantSettings {
  /// A single-robot MJCF: a body "burger" with a free joint, hinge joints "left_wheel"
  /// and "right_wheel" and a velocity actuator on each (data/mujoco/turtlebot3_burger.xml).
  std::string model_file;
  double timestep =
      1e-3;  ///< MuJoCo's step [s]; a controller step of dt takes round(dt / timestep) of them
  /// The firmware's cmd_vel conversion: nominal r and L, whatever the true wheels are.
  DifferentialDrive drive;
  /// Motor offset: the servo tracks gain * w_set + bias instead of w_set.
  Eigen::Vector2d motor_gain{1.0, 1.0};
  double motor_gain_std = 0.0;
  Eigen::Vector2d motor_bias{0.0, 0.0};  ///< [rad/s]
  double motor_bias_std = 0.0;           ///< [rad/s]
  /// Worn wheels: the true tyre radius is scale * the model's (the firmware keeps r).
  Eigen::Vector2d wheel_radius_scale{1.0, 1.0};
  double wheel_radius_std = 0.0;
  /// Floor friction: the floor's sliding friction coefficient is this times the model's.
  double floor_friction = 1.0;
  std::vector<PayloadChange> payload;  ///< sorted by time
  std::uint64_t seed = 0;

  /// Throws InvalidArgument naming the field (e.g. "timestep must be > 0, got 0").
  void validate(int num_robots) const;
};

/// One robot's drawn impairments, [left, right].
struct WheelImpairments {
  Eigen::Vector2d gain{1.0, 1.0};
  Eigen::Vector2d bias{0.0, 0.0};
  Eigen::Vector2d radius_scale{1.0, 1.0};
};

/// The TurtleBot3 team as a MuJoCo 2.2 world (docs/physics.md): the single-robot MJCF
/// is copied once per robot into one world, so robot-robot contacts, wheel slip and
/// torque saturation are physical. A command (v, omega) becomes the wheel-speed
/// set-points DifferentialDrive::wheel_speeds() of the velocity servos, held over the
/// controller's step. Immutable after construction; a run's MuJoCo data (and its own
/// copy of the model, which payload changes modify) is its PlantState.
class MujocoPlant final : public Plant {
 public:
  /// Loads and checks the model; throws InvalidArgument with one line naming the file
  /// and what is wrong (MuJoCo's own parse error, a missing joint, ...).
  MujocoPlant(const MujocoPlantSettings& settings, int num_robots);
  ~MujocoPlant() override;

  /// The installed data/mujoco/turtlebot3_burger.xml (the source tree's in a build tree).
  static std::string default_model_file();

  const MujocoPlantSettings& settings() const { return settings_; }
  /// Robot i's impairments, drawn once from settings().seed.
  const WheelImpairments& impairments(int i) const { return impairments_.at(i); }
  /// The wheel speed set-points robot i's servos receive for command eta:
  /// gain * wheel_speeds(eta) + bias.
  Eigen::Vector2d wheel_set_points(int i, const Eigen::Vector2d& eta) const;
  /// Wheel speeds [left, right] of robot i now [rad/s] (tests).
  Eigen::Vector2d wheel_speeds(const PlantState& state, int i) const;
  /// Robot-robot contacts (chassis touching) counted over all MuJoCo steps so far.
  long robot_contact_steps(const PlantState& state) const;

  struct Impl;

 private:
  friend class MujocoRenderer;  // draws the team model (mujoco_renderer.hpp)
  std::string do_name() const override { return "mujoco"; }
  int do_num_robots() const override { return num_robots_; }
  std::unique_ptr<PlantState> do_make_state(std::span<const UnicycleState> initial) const override;
  void do_step(PlantState& state, double t, double dt,
               std::span<const Eigen::Vector2d> commands) const override;
  UnicycleState do_robot_state(const PlantState& state, int i) const override;
  void do_place(PlantState& state, int i, const UnicycleState& x) const override;

  MujocoPlantSettings settings_;
  int num_robots_ = 0;
  std::vector<WheelImpairments> impairments_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous
