#pragma once

#include <cstdint>
#include <limits>

#include "rendezvous/control/theta_projection.hpp"

namespace rendezvous {

// Real-world sensing, actuation and plant conditions (docs/realism.md). Every
// default is "off": a SimulationSetup whose realism block is default-constructed
// runs exactly the ideal closed loop of docs/simulator.md, bit for bit.

/// Where gd_ij comes from.
enum class BearingRateSource {
  kExact,      ///< the exact time derivative at the sample time (NOTES item 3)
  kEstimated,  ///< finite difference of the robot's own received bearings + low-pass
};

/// What a dropped sample means to the controller.
enum class DropoutPolicy {
  kHold,    ///< the last received (g_ij, gd_ij) is used again
  kAbsent,  ///< the neighbour counts as not measured: g_ij = gd_ij = 0 for that sample
};

struct SensingRealism {
  double noise_std_deg = 0.0;  ///< angular noise on S^{d-1} per sample (perturb_bearing) [deg]
  double bias_std_deg = 0.0;   ///< per-robot constant heading misalignment b_i ~ N(0, .) [deg]
  BearingRateSource rate = BearingRateSource::kExact;
  double rate_cutoff_hz = 5.0;       ///< low-pass cut-off of the estimated rate; 0 = unfiltered
  double sample_rate_hz = 0.0;       ///< sensor rate; 0 = one sample per integrator step (RK4)
  double latency_s = 0.0;            ///< fixed delay, a whole number of sensor periods
  double dropout_probability = 0.0;  ///< per sample and directed measurement, in [0, 1]
  DropoutPolicy dropout = DropoutPolicy::kHold;
  double range = std::numeric_limits<double>::infinity();  ///< [m], > 0
  double fov_deg = 360.0;  ///< full field of view about the heading, in (0, 360]

  /// True when any setting differs from the ideal sensor.
  bool active() const;
  /// Range or field of view can remove edges: connectivity is then tracked.
  bool limits_graph() const;
};

/// How the law's output reaches the robot.
enum class CommandPath {
  kForce,     ///< u = J^{-T} tau goes to the plant (9)-(10) as force and torque (default)
  kVelocity,  ///< Section V: (10) is integrated virtually (VirtualUnicycle, saturated)
              ///< and (v, omega) is sent to a VelocityTrackingUnicycle plant
};

struct ActuationRealism {
  CommandPath command = CommandPath::kForce;
  double max_force = std::numeric_limits<double>::infinity();      ///< |u_0| [N]
  double max_torque = std::numeric_limits<double>::infinity();     ///< |u_1| [N m]
  double max_speed = std::numeric_limits<double>::infinity();      ///< |v| [m/s]
  double max_turn_rate = std::numeric_limits<double>::infinity();  ///< |omega| [rad/s]
  double time_constant = 0.1;    ///< velocity path: first-order lag of the plant [s]
  double virtual_mass = 0.0;     ///< velocity path: m_v of (10); 0 = the robot's nominal mass
  double virtual_inertia = 0.0;  ///< velocity path: I_v of (10); 0 = the nominal inertia

  bool active() const;
};

/// The true robot differs from the model the scenario names (unicycles only).
struct PlantMismatch {
  double linear_friction = 0.0;   ///< viscous b_v: force -b_v v [N s/m] (force path)
  double angular_friction = 0.0;  ///< viscous b_w: torque -b_w omega [N m s] (force path)
  double linear_offset = 0.0;     ///< wheel-speed bias: the robot moves with v + offset [m/s]
  double angular_offset = 0.0;    ///< turns with omega + offset [rad/s]
  double mass_scale = 1.0;        ///< true mass = mass_scale * nominal mass, > 0

  bool active() const;
};

struct ThetaProjection {
  bool enabled = false;  ///< off by default: (4) as written
  ThetaBounds bounds;    ///< per robot the same box (num_params entries)
};

struct RealismSettings {
  SensingRealism sensing;
  ActuationRealism actuation;
  PlantMismatch plant;
  ThetaProjection projection;
  std::uint64_t seed = 0;  ///< noise, bias and dropout streams (the scenario seed)

  bool active() const {
    return sensing.active() || actuation.active() || plant.active() || projection.enabled;
  }
};

}  // namespace rendezvous
