#include "rendezvous/sim/simulation_setup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rendezvous/error.hpp"
#include "rendezvous/sensing/measurement_buffer.hpp"

namespace rendezvous {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
/// > 0, infinity allowed (a limit that is off).
bool positive_limit(double v) { return !std::isnan(v) && v > 0.0; }

bool has_state(const RobotModel& m, const char* name) {
  for (const std::string& s : m.state_names())
    if (s == name) return true;
  return false;
}

void validate_realism(const SimulationSetup& setup) {
  const RealismSettings& r = setup.realism;
  const SensingRealism& sn = r.sensing;
  const ActuationRealism& a = r.actuation;
  const PlantMismatch& p = r.plant;
  require(std::isfinite(sn.noise_std_deg) && sn.noise_std_deg >= 0.0,
          "realism.sensing.noise_std_deg: must be >= 0, got ", sn.noise_std_deg);
  require(std::isfinite(sn.bias_std_deg) && sn.bias_std_deg >= 0.0,
          "realism.sensing.bias_std_deg: must be >= 0, got ", sn.bias_std_deg);
  require(std::isfinite(sn.rate_cutoff_hz) && sn.rate_cutoff_hz >= 0.0,
          "realism.sensing.rate_cutoff_hz: must be >= 0, got ", sn.rate_cutoff_hz);
  require(std::isfinite(sn.sample_rate_hz) && sn.sample_rate_hz >= 0.0,
          "realism.sensing.sample_rate_hz: must be >= 0 (0 = every integrator step), got ",
          sn.sample_rate_hz);
  require(std::isfinite(sn.latency_s) && sn.latency_s >= 0.0,
          "realism.sensing.latency_s: must be >= 0, got ", sn.latency_s);
  require(sn.dropout_probability >= 0.0 && sn.dropout_probability <= 1.0,
          "realism.sensing.dropout_probability: must be in [0, 1], got ", sn.dropout_probability);
  require(positive_limit(sn.range), "realism.sensing.range: must be > 0, got ", sn.range);
  require(sn.fov_deg > 0.0 && sn.fov_deg <= 360.0, "realism.sensing.fov_deg: must be in (0, 360], got ",
          sn.fov_deg);
  const bool rk4 = setup.integrator.kind == IntegratorKind::kRk4;
  if (sn.active()) {
    require(sn.sample_rate_hz > 0.0 || rk4,
            "realism.sensing.sample_rate_hz: 0 (one sample per step) needs integrator rk4; "
            "give a rate for dormand_prince54");
    const double period = sn.sample_rate_hz > 0.0 ? 1.0 / sn.sample_rate_hz : setup.integrator.step;
    latency_in_samples(sn.latency_s, period);  // throws with the rounding advice
  }
  require(positive_limit(a.max_force), "realism.actuation.max_force: must be > 0, got ", a.max_force);
  require(positive_limit(a.max_torque), "realism.actuation.max_torque: must be > 0, got ", a.max_torque);
  require(positive_limit(a.max_speed), "realism.actuation.max_speed: must be > 0, got ", a.max_speed);
  require(positive_limit(a.max_turn_rate), "realism.actuation.max_turn_rate: must be > 0, got ",
          a.max_turn_rate);
  require(std::isfinite(a.time_constant) && a.time_constant >= 0.0,
          "realism.actuation.time_constant: must be >= 0, got ", a.time_constant);
  require(std::isfinite(a.virtual_mass) && a.virtual_mass >= 0.0,
          "realism.actuation.virtual_mass: must be >= 0 (0 = nominal), got ", a.virtual_mass);
  require(std::isfinite(a.virtual_inertia) && a.virtual_inertia >= 0.0,
          "realism.actuation.virtual_inertia: must be >= 0 (0 = nominal), got ", a.virtual_inertia);
  require(std::isfinite(p.linear_friction) && p.linear_friction >= 0.0,
          "realism.plant.linear_friction: must be >= 0, got ", p.linear_friction);
  require(std::isfinite(p.angular_friction) && p.angular_friction >= 0.0,
          "realism.plant.angular_friction: must be >= 0, got ", p.angular_friction);
  require(std::isfinite(p.linear_offset) && std::isfinite(p.angular_offset),
          "realism.plant: offsets must be finite");
  require(positive(p.mass_scale), "realism.plant.mass_scale: must be > 0, got ", p.mass_scale);
  const bool needs_unicycle = a.active() || p.active();
  for (std::size_t i = 0; i < setup.robots.size(); ++i) {
    const RobotModel& m = *setup.robots[i].model;
    if (needs_unicycle) {
      require(m.name() == "unicycle",
              "realism.actuation / realism.plant: supported for unicycle "
              "robots only, robots[",
              i, "] is ", m.name());
    }
    if (sn.fov_deg < 360.0) {
      require(has_state(m, "phi"), "realism.sensing.fov_deg: needs a heading, robots[", i, "] (",
              m.name(), ") has no state phi");
    }
    if (r.projection.enabled) {
      try {
        r.projection.bounds.validate(m.num_params());
      } catch (const InvalidArgument& e) {
        require(false, "realism.", e.what(), " (robots[", i, "])");
      }
    }
  }
  if (a.command == CommandPath::kVelocity) {
    require(rk4 || setup.controller.mode == ControllerTiming::kSampled,
            "realism.actuation.command: velocity with a continuous controller needs integrator "
            "rk4 (the virtual dynamics (10) advance once per step)");
  }
}

/// Footprints and the contact model (docs/bodies.md).
void validate_bodies(const SimulationSetup& setup) {
  for (std::size_t i = 0; i < setup.robots.size(); ++i) {
    const RobotSetup& r = setup.robots[i];
    require(!r.footprint_radius || positive(*r.footprint_radius), "robots[", i,
            "].footprint: must be > 0 and finite, got ", r.footprint_radius.value_or(0.0));
  }
  const BodySettings& b = setup.bodies;
  if (b.collision != CollisionMode::kContact) return;
  const ContactParameters& k = b.contact;
  require(positive(k.stiffness), "bodies.stiffness: must be > 0, got ", k.stiffness);
  require(std::isfinite(k.damping) && k.damping >= 0.0, "bodies.damping: must be >= 0, got ", k.damping);
  require(std::isfinite(k.friction) && k.friction >= 0.0, "bodies.friction: must be >= 0, got ",
          k.friction);
  require(positive(k.slip_speed), "bodies.slip_speed: must be > 0, got ", k.slip_speed);
  const ActuationRealism& a = setup.realism.actuation;
  require(a.command != CommandPath::kVelocity || a.time_constant > 0.0,
          "bodies.collision: contact on the velocity path needs realism.actuation.time_constant "
          "> 0 (with 0 the robot's velocity is set by the command and no force can act on it)");
  // Stability at the RK4 step: the stiffest pair is the two lightest bodies,
  // m_eff = m_min / 2; the contact's natural frequency w = sqrt(k / m_eff) must satisfy
  // w h <= 0.5 (>= 12 steps per period 2 pi / w, far inside RK4's bound w h < 2.83), and
  // its damping c h / m_eff <= 0.5.
  if (setup.integrator.kind != IntegratorKind::kRk4) return;
  double m_min = std::numeric_limits<double>::infinity();
  for (const RobotSetup& r : setup.robots) m_min = std::min(m_min, r.model->body_mass(r.initial_state));
  const double m_eff = m_min / 2.0, h = setup.integrator.step;
  const double k_max = m_eff * (0.5 / h) * (0.5 / h);
  require(k.stiffness <= k_max, "bodies.stiffness: ", k.stiffness,
          " N/m is too stiff for integrator.step = ", h, " s with a body of ", m_min,
          " kg (needs sqrt(k / m_eff) h <= 0.5, m_eff = ", m_eff, " kg: k <= ", k_max,
          " N/m); lower it or the step");
  require(k.damping * h / m_eff <= 0.5, "bodies.damping: ", k.damping,
          " N s/m is too large for integrator.step = ", h,
          " s (needs c h / m_eff <= 0.5, m_eff = ", m_eff, " kg: c <= ", 0.5 * m_eff / h, " N s/m)");
}

/// The safety filter (docs/safety.md).
void validate_safety(const SimulationSetup& setup) {
  const SafetySettings& f = setup.safety;
  if (!f.active()) return;
  require(setup.realism.actuation.command == CommandPath::kVelocity,
          "safety.filter: cbf filters the velocity command of Section V's path, which this "
          "setup does not use; set realism.actuation.command: velocity");
  require(std::isfinite(f.margin) && f.margin >= 0.0, "safety.margin: must be >= 0, got ", f.margin);
  require(positive(f.alpha), "safety.alpha: must be > 0, got ", f.alpha);
  require(f.sectors > 0, "safety.sectors: must be > 0, got ", f.sectors);
  require(positive(f.lidar_rate_hz), "safety.lidar_rate_hz: must be > 0, got ", f.lidar_rate_hz);
  require(f.beams > 0, "safety.beams: must be > 0, got ", f.beams);
  require(std::isfinite(f.range_min) && f.range_min >= 0.0, "safety.range_min: must be >= 0, got ",
          f.range_min);
  require(std::isfinite(f.range_max) && f.range_max > f.range_min,
          "safety.range_max: must be > range_min = ", f.range_min, ", got ", f.range_max);
}

/// An external plant (docs/physics.md): Section V's velocity path on unicycles, in
/// lockstep with fixed RK4 steps; contacts and mismatch are the plant's own.
void validate_plant(const SimulationSetup& setup) {
  if (!setup.plant) return;
  const std::string name = setup.plant->name();
  require(setup.plant->num_robots() == static_cast<int>(setup.robots.size()), "plant: built for ",
          setup.plant->num_robots(), " robots, the team has ", setup.robots.size());
  require(setup.realism.actuation.command == CommandPath::kVelocity, "plant: ", name,
          " is driven by Section V's velocity commands; set realism.actuation.command: velocity");
  require(setup.integrator.kind == IntegratorKind::kRk4, "plant: ", name,
          " steps in lockstep with the controller's fixed steps; set integrator.type: rk4");
  require(!setup.realism.plant.active(),
          "realism.plant: describes the EL model's mismatch; with "
          "plant ",
          name, " set the plant's own impairments (docs/physics.md)");
  require(setup.bodies.collision != CollisionMode::kContact,
          "bodies.collision: contact is the EL "
          "model's contact force; with plant ",
          name,
          " contacts are the physics engine's (use "
          "ghost)");
  for (std::size_t i = 0; i < setup.robots.size(); ++i)
    require(setup.robots[i].model->name() == "unicycle", "plant: ", name,
            " drives unicycle robots only, robots[", i, "] is ", setup.robots[i].model->name());
}

}  // namespace

void SimulationSetup::validate() const {
  require(!robots.empty(), "simulation: the team has no robots");
  require(graph != nullptr, "simulation: no sensing graph");
  require(graph->num_nodes() == static_cast<int>(robots.size()), "simulation: the graph has ",
          graph->num_nodes(), " nodes but the team has ", robots.size(), " robots");
  int d = -1;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotSetup& r = robots[i];
    require(r.model != nullptr, "robots[", i, "]: no model");
    if (d < 0) d = r.model->num_dofs();
    require(r.model->num_dofs() == d, "robots[", i, "]: has ", r.model->num_dofs(),
            " generalized coordinates but robots[0] has ", d, "; bearings of one team live in one R^d");
    require(r.initial_state.size() == r.model->num_states(), "robots[", i, "].initial_state: expected ",
            r.model->num_states(), " entries, got ", r.initial_state.size());
    require(r.initial_state.allFinite(), "robots[", i, "].initial_state: must be finite");
    require(r.initial_theta_hat.size() == r.model->num_params(), "robots[", i, "].theta_hat: expected ",
            r.model->num_params(), " entries, got ", r.initial_theta_hat.size());
    require(r.initial_theta_hat.allFinite(), "robots[", i, "].theta_hat: must be finite");
    require(positive(r.gains.k_c), "robots[", i, "].gains.k_c: must be > 0, got ", r.gains.k_c);
    require(positive(r.gains.gamma), "robots[", i, "].gains.gamma: must be > 0, got ", r.gains.gamma);
    if (r.law) {
      require(r.law->num_dofs() == r.model->num_dofs() && r.law->num_params() == r.model->num_params() &&
                  r.law->structure().num_states() == r.model->num_states(),
              "robots[", i, "].law: control law '", r.law->name(), "' is built for ", r.law->num_dofs(),
              " coordinates and ", r.law->num_params(), " parameters, the robot's model has ",
              r.model->num_dofs(), " and ", r.model->num_params());
      require(r.law->output() == LawOutput::kForce ||
                  realism.actuation.command == CommandPath::kVelocity,
              "robots[", i, "].law: control law '", r.law->name(),
              "' commands a velocity, which only Section V's velocity path sends to a robot "
              "(realism.actuation.command: velocity)");
    }
  }
  require(std::isfinite(sensing.delta) && sensing.delta >= 0.0, "sensing.delta: must be >= 0, got ",
          sensing.delta);
  require(sensing.delta > 0.0 || sensing.coincidence != CoincidencePolicy::kRefuse,
          "sensing.delta: 0 selects the ideal bearing (2), which is singular where robots meet; "
          "set delta > 0 or choose sensing.coincidence: stop or merge");
  require(positive(sensing.coincidence_radius), "sensing.coincidence_radius: must be > 0, got ",
          sensing.coincidence_radius);
  require(positive(integrator.step), "integrator.step: must be > 0, got ", integrator.step);
  if (integrator.kind == IntegratorKind::kDormandPrince54) {
    require(positive(integrator.rtol), "integrator.rtol: must be > 0, got ", integrator.rtol);
    require(positive(integrator.atol), "integrator.atol: must be > 0, got ", integrator.atol);
    require(positive(integrator.min_step), "integrator.min_step: must be > 0, got ",
            integrator.min_step);
    require(positive(integrator.max_step) && integrator.max_step >= integrator.min_step,
            "integrator.max_step: must be >= min_step, got ", integrator.max_step);
  }
  if (controller.mode == ControllerTiming::kSampled) {
    require(positive(controller.rate_hz), "controller.rate_hz: must be > 0, got ", controller.rate_hz);
  }
  require(positive(stop.duration), "simulation.duration: must be > 0, got ", stop.duration);
  require(!stop.rendezvous_hold_s ||
              (std::isfinite(*stop.rendezvous_hold_s) && *stop.rendezvous_hold_s >= 0.0),
          "simulation.stop_after_rendezvous_s: must be >= 0");
  require(positive(stop.divergence_bound), "simulation.divergence_bound: must be > 0, got ",
          stop.divergence_bound);
  require(positive(output.rate_hz), "simulation.output_rate_hz: must be > 0, got ", output.rate_hz);
  validate_realism(*this);
  validate_bodies(*this);
  validate_safety(*this);
  validate_plant(*this);
  double last = 0.0;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const RelocateEvent& e = events[k];
    require(std::isfinite(e.time) && e.time >= 0.0 && e.time <= stop.duration, "events[", k,
            "].time: must be in [0, duration], got ", e.time);
    require(e.time >= last, "events[", k, "].time: events must be sorted by time, got ", e.time,
            " after ", last);
    last = e.time;
    require(e.robot >= 0 && e.robot < static_cast<int>(robots.size()), "events[", k,
            "].robot: out of range [0, ", robots.size(), "), got ", e.robot);
    const RobotModel& m = *robots[e.robot].model;
    require(e.pose.size() == m.num_pose(), "events[", k, "].pose: expected ", m.num_pose(),
            " entries, got ", e.pose.size());
    require(e.pose.allFinite(), "events[", k, "].pose: must be finite");
  }
}

}  // namespace rendezvous
