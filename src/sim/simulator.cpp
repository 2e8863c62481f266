#include "rendezvous/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "../control/adaptive_force.hpp"
#include "rendezvous/control/adaptive_law.hpp"
#include "rendezvous/control/bearing_references.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/model/robot_model.hpp"
#include "rendezvous/safety/lidar.hpp"
#include "rendezvous/safety/safety_filter.hpp"
#include "rendezvous/sim/body_grid.hpp"
#include "rendezvous/sim/collision_monitor.hpp"
#include "rendezvous/sim/contact_model.hpp"
#include "rendezvous/sim/integrators.hpp"
#include "rendezvous/sim/lyapunov_trend.hpp"
#include "rendezvous/sim/reference_recorder.hpp"
#include "rendezvous/sim/sensor_pipeline.hpp"
#include "rendezvous/sim/team_spread.hpp"
#include "rendezvous/vehicle/velocity_tracking_unicycle.hpp"
#include "rendezvous/vehicle/virtual_controller.hpp"
#include "rendezvous/vehicle/virtual_unicycle.hpp"

namespace rendezvous {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Edge bearing modes are frozen during a step (see docs/simulator.md): 1 = the
/// practical bearing of the edge is non-zero.
using EdgeModes = std::vector<char>;

/// The closed loop (1) + (4)-(5) of the whole team over a flat state vector
/// y = [x_0; theta_hat_0; x_1; theta_hat_1; ...].
class ClosedLoop {
 public:
  explicit ClosedLoop(const SimulationSetup& s) : s_(s) {
    int offset = 0;
    for (const RobotSetup& r : s.robots) {
      x_off_.push_back(offset);
      offset += r.model->num_states();
      th_off_.push_back(offset);
      offset += r.model->num_params();
      laws_.push_back(r.law ? r.law : std::make_shared<const AdaptiveLaw>(r.model, r.gains, s.isolated));
      // references() may skip the rest of a law that returns bearing_references()'
      // qd_r and s of (5) unchanged.
      bearing_refs_.push_back(laws_.back()->returns_bearing_references());
      // A law whose tau is (4) of a controller: sample_control() may evaluate it in place.
      adaptive_.push_back(laws_.back()->adaptive_controller());
    }
    size_ = offset;
    const int n = num_robots();
    q_.resize(n);
    qd_.resize(n);
    meas_.resize(n);
    for (int i = 0; i < n; ++i) meas_[i].resize(s.graph->degree(i));
    // Where each measurement's edge sits in its other end's list (sense() writes both).
    mirror_.resize(n);
    for (int i = 0; i < n; ++i) {
      const auto nbs = s.graph->neighbours(i);
      mirror_[i].assign(nbs.size(), -1);
      for (std::size_t k = 0; k < nbs.size(); ++k) {
        const auto nbs_j = s.graph->neighbours(nbs[k].j);
        for (std::size_t kj = 0; kj < nbs_j.size(); ++kj)
          if (nbs_j[kj].edge == nbs[k].edge) {
            mirror_[i][k] = static_cast<int>(kj);
            break;
          }
      }
    }
    held_u_.resize(n);
    held_theta_dot_.resize(n);
    // Realism (docs/realism.md); every branch below is skipped when it is off.
    const RealismSettings& re = s.realism;
    velocity_ = re.actuation.command == CommandPath::kVelocity;
    saturate_u_ = std::isfinite(re.actuation.max_force) || std::isfinite(re.actuation.max_torque);
    speed_limit_ = !velocity_ &&
                   (std::isfinite(re.actuation.max_speed) || std::isfinite(re.actuation.max_turn_rate));
    friction_ = re.plant.linear_friction != 0.0 || re.plant.angular_friction != 0.0;
    offsets_ = !velocity_ && (re.plant.linear_offset != 0.0 || re.plant.angular_offset != 0.0);
    project_ = re.projection.enabled;
    contact_ = s.bodies.collision == CollisionMode::kContact;
    if (contact_) {
      body_dim_ = s.robots.front().model->num_dofs();
      for (const RobotSetup& r : s.robots) radii_.push_back(r.footprint());
      centres_.resize(radii_.size() * static_cast<std::size_t>(body_dim_));
      body_vel_.resize(centres_.size());
      contact_u_.resize(n);
    }
    heading_.assign(n, std::numeric_limits<double>::quiet_NaN());
    phi_idx_.assign(n, -1);
    for (int i = 0; i < n; ++i) {
      const auto names = s.robots[i].model->state_names();
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] == "phi") phi_idx_[i] = static_cast<int>(k);
    }
    if (velocity_) {
      const VelocityLimits limits{re.actuation.max_speed, re.actuation.max_turn_rate};
      eta_.resize(n);
      for (int i = 0; i < n; ++i) {
        // A unicycle's m, I and l, as its model declares them (model/kernel_spec.hpp).
        const std::optional<KernelSpec> up = s.robots[i].model->kernel_spec();
        require(up && up->kind == KernelKind::kUnicycle, "the velocity path drives unicycles; robots[",
                i, "] is ", s.robots[i].model->name());
        // The virtual inertia is the controller's design (VirtualUnicycle); the
        // default is the nominal robot, i.e. the mass before mass_scale.
        VirtualUnicycle::Parameters vp;
        vp.mass =
            re.actuation.virtual_mass > 0.0 ? re.actuation.virtual_mass : up->mass / re.plant.mass_scale;
        vp.inertia = re.actuation.virtual_inertia > 0.0 ? re.actuation.virtual_inertia : up->inertia;
        vp.limits = limits;
        virtual_.emplace_back(vp);
        VelocityTrackingUnicycle::Parameters pp;
        pp.time_constant = re.actuation.time_constant;
        pp.head_offset = up->head_offset;
        pp.limits = limits;
        pp.linear_offset = re.plant.linear_offset;
        pp.angular_offset = re.plant.angular_offset;
        plant_.emplace_back(pp);
        eta_[i] = s.robots[i].initial_state.tail<2>();
      }
      // An external plant (docs/physics.md) holds the robots' states; y keeps a copy,
      // written after every step.
      if (s.plant) {
        std::vector<UnicycleState> x0(n);
        for (int i = 0; i < n; ++i) x0[i] = s.robots[i].initial_state;
        plant_state_ = s.plant->make_state(x0);
        plant_commands_.resize(n);
      }
      // The safety filter (docs/safety.md): per robot its own LiDAR and CBF-QP, fed by
      // the scan of the other robots' footprints (ranges only) and its own pose.
      safety_ = s.safety.active();
      if (safety_) {
        const SafetySettings& f = s.safety;
        LidarModel::Parameters lp = LidarModel::lds01();
        lp.num_beams = f.beams;
        lp.range_min = f.range_min;
        lp.range_max = f.range_max;
        lp.scan_time = 1.0 / f.lidar_rate_hz;
        lidar_.emplace(lp);
        for (int i = 0; i < n; ++i) {
          SafetyFilter::Parameters fp;
          fp.body_radius = s.robots[i].footprint();
          fp.head_offset = plant_[i].parameters().head_offset;
          fp.margin = f.margin;
          fp.alpha = f.alpha;
          fp.limits = limits;
          fp.num_sectors = f.sectors;
          filters_.emplace_back(fp);
        }
        obstacles_.assign(n, SafetyFilter::Obstacles{});
        command_ = eta_;
      }
    }
  }

  bool velocity_path() const { return velocity_; }
  /// The velocity path's command state of robot i, computed elsewhere (ReferenceRecorder).
  void set_velocity_inputs(int i, const Eigen::Vector2d& eta, const Eigen::Vector2d& u) {
    eta_[i] = eta;
    held_u_[i] = u;
  }
  bool external_plant() const { return plant_state_ != nullptr; }

  /// Measurements are written by a SensorPipeline instead of sense().
  void use_external_measurements() { external_meas_ = true; }
  std::vector<std::vector<NeighbourMeasurement>>& measurements() { return meas_; }
  const std::vector<double>& heading() const { return heading_; }

  int num_robots() const { return static_cast<int>(s_.robots.size()); }
  int size() const { return size_; }
  int num_edges() const { return s_.graph->num_edges(); }

  auto x(const Eigen::VectorXd& y, int i) const {
    return y.segment(x_off_[i], s_.robots[i].model->num_states());
  }
  auto theta_hat(const Eigen::VectorXd& y, int i) const {
    return y.segment(th_off_[i], s_.robots[i].model->num_params());
  }
  auto x_mut(Eigen::VectorXd& y, int i) const {
    return y.segment(x_off_[i], s_.robots[i].model->num_states());
  }

  bool safety() const { return safety_; }

  /// External plant: advances it over [t, t + dt] with the commands of this step and
  /// writes every robot's state into y (phi kept continuous across +-pi).
  void advance_plant(double t, double dt, Eigen::VectorXd& y) {
    for (int i = 0; i < num_robots(); ++i) plant_commands_[i] = command(i);
    s_.plant->step(*plant_state_, t, dt, plant_commands_);
    for (int i = 0; i < num_robots(); ++i) {
      UnicycleState p = s_.plant->robot_state(*plant_state_, i);
      auto xi = x_mut(y, i);
      p[2] = xi[2] + std::remainder(p[2] - xi[2], 2.0 * std::numbers::pi);
      xi = p;
    }
  }
  /// External plant: robot i is put where y says (a relocation event).
  void place_in_plant(int i, const Eigen::VectorXd& y) { s_.plant->place(*plant_state_, i, x(y, i)); }

  /// Every robot's LiDAR scan of the other robots' bodies at state y (LDS-01 at
  /// safety.lidar_rate_hz); each robot keeps its latest scan and the pose it was taken at.
  void take_scans(const Eigen::VectorXd& y) {
    const int n = num_robots();
    std::vector<Disc> all(n);
    for (int j = 0; j < n; ++j)
      all[j] = Disc{s_.robots[j].model->body_centre(x(y, j)).head<2>(), s_.robots[j].footprint()};
    std::vector<Disc> others;
    for (int i = 0; i < n; ++i) {
      others.clear();
      for (int j = 0; j < n; ++j)
        if (j != i) others.push_back(all[j]);
      const auto xi = x(y, i);
      const Pose2d pose{xi[0], xi[1], xi[2]};
      obstacles_[i] = filters_[i].obstacles(lidar_->scan(pose, others), pose);
      ++safety_stats_.lidar_scans;
    }
  }

  /// The command robot i's plant tracks: the law's (v, omega), or the filtered one.
  const Eigen::Vector2d& command(int i) const { return safety_ ? command_[i] : eta_[i]; }

  /// The safety filter's counters (RunSummary's safety_* fields).
  struct SafetyStats {
    long commands = 0, interventions = 0, infeasible = 0, lidar_scans = 0;
    double max_correction = 0.0, sum_correction = 0.0, intervention_time = 0.0;
  };
  const SafetyStats& safety_stats() const { return safety_stats_; }

  Eigen::VectorXd initial_state() const {
    Eigen::VectorXd y(size_);
    for (int i = 0; i < num_robots(); ++i) {
      y.segment(x_off_[i], s_.robots[i].model->num_states()) = s_.robots[i].initial_state;
      y.segment(th_off_[i], s_.robots[i].model->num_params()) = s_.robots[i].initial_theta_hat;
    }
    return y;
  }

  /// q_i and qd_i of every robot into q_, qd_.
  void kinematics(const Eigen::VectorXd& y) const {
    for (int i = 0; i < num_robots(); ++i) {
      const auto xi = x(y, i);
      s_.robots[i].model->q_into(xi, q_[i]);  // in place: no allocation per robot and call
      if (offsets_) {                         // the true motion includes the wheel-speed offsets
        Eigen::VectorXd xt = xi;
        xt[3] += s_.realism.plant.linear_offset;
        xt[4] += s_.realism.plant.angular_offset;
        qd_[i] = s_.robots[i].model->qd(xt);
      } else {
        s_.robots[i].model->qd_into(xi, qd_[i]);
      }
      if (phi_idx_[i] >= 0) heading_[i] = xi[phi_idx_[i]];
    }
  }

  /// |q_i - q_j| for every edge.
  void edge_distances(const Eigen::VectorXd& y, std::vector<double>& dist) const {
    kinematics(y);
    kinematic_edge_distances(dist);
  }
  /// edge_distances() from the q of the last kinematics() call.
  void kinematic_edge_distances(std::vector<double>& dist) const {
    dist.resize(num_edges());
    const auto& edges = s_.graph->edges();
    for (int e = 0; e < num_edges(); ++e) dist[e] = (q_[edges[e].j] - q_[edges[e].i]).norm();
  }
  /// Whether qd() is the model's qd of x (no wheel-speed offsets in the true motion).
  bool qd_is_model_qd() const { return !offsets_; }

  /// Builds every robot's measurement set from the true kinematics: each edge's
  /// bearing is computed once and used by both ends (g_ji = -g_ij, gd_ji = -gd_ij).
  /// Only the frozen mode decides whether an edge reports its bearing.
  void sense(const EdgeModes& modes) const {
    const int n = num_robots();
    const int d = static_cast<int>(q_[0].size());
    for (int i = 0; i < n; ++i)
      for (NeighbourMeasurement& m : meas_[i]) {
        m.g_ij.setZero(d);
        m.gd_ij.setZero(d);
      }
    // In place, with no temporary vector (no allocation once meas_ has its sizes):
    // g = (q_j - q_i) / |q_j - q_i| and gd = (rel - g (g . rel)) / |q_j - q_i|.
    rel_.resize(d);
    for (int i = 0; i < n; ++i) {
      const auto nbs = s_.graph->neighbours(i);
      for (std::size_t k = 0; k < nbs.size(); ++k) {
        const Neighbour& nb = nbs[k];
        NeighbourMeasurement& m = meas_[i][k];
        m.a_ij = nb.a_ij;
        if (nb.j < i || !modes[nb.edge]) continue;  // computed once, from the lower index
        Eigen::VectorXd& g = m.g_ij;
        g = q_[nb.j] - q_[i];
        const double dist = g.norm();
        if (dist == 0.0) {  // (2): g = 0 at coincidence
          g.setZero();
          continue;
        }
        g /= dist;
        rel_ = qd_[nb.j] - qd_[i];
        m.gd_ij = (rel_ - g * g.dot(rel_)) / dist;
        // the matching entry at robot j
        if (const int kj = mirror_[i][k]; kj >= 0) {
          meas_[nb.j][kj].g_ij = -g;
          meas_[nb.j][kj].gd_ij = -m.gd_ij;
        }
      }
    }
  }

  /// Evaluates every robot's law (4) at y with the given modes.
  void control(const Eigen::VectorXd& y, const EdgeModes& modes, std::vector<ControllerOutput>& out,
               std::vector<Eigen::VectorXd>& u) const {
    control(y, modes, out, &u);
  }
  /// control() that also skips the inputs u when `u` is null (V of (7) needs only the
  /// law's s and qd_r).
  void control(const Eigen::VectorXd& y, const EdgeModes& modes, std::vector<ControllerOutput>& out,
               std::vector<Eigen::VectorXd>* u_or_null) const {
    kinematics(y);
    if (!external_meas_) sense(modes);
    out.resize(num_robots());
    std::vector<Eigen::VectorXd> no_inputs;
    std::vector<Eigen::VectorXd>& u = u_or_null ? *u_or_null : no_inputs;
    if (u_or_null) u.resize(num_robots());
    for (int i = 0; i < num_robots(); ++i) {
      if (velocity_) {
        // Section V: the law runs on the robot's pose and the virtual velocity eta.
        Eigen::VectorXd xc = x(y, i);
        xc.tail<2>() = eta_[i];
        out[i] = laws_[i]->compute(xc, meas_[i], theta_hat(y, i));
        if (u_or_null) u[i] = s_.robots[i].model->input_from_force(xc, out[i].tau);
      } else {
        const auto xi = x(y, i);
        out[i] = laws_[i]->compute(xi, meas_[i], theta_hat(y, i));
        if (u_or_null) u[i] = s_.robots[i].model->input_from_force(xi, out[i].tau);
      }
      if (saturate_u_ && u_or_null) saturate(u[i]);
      if (project_) {
        out[i].theta_hat_dot =
            project_theta_rate(s_.realism.projection.bounds, theta_hat(y, i), out[i].theta_hat_dot);
      }
    }
  }

  /// What a recorded sample needs of the law at y (Run::make_sample): out[i].tau,
  /// out[i].qd_r and out[i].s and the inputs u, the bits control() gives them
  /// (out[i].theta_hat_dot and out[i].qdd_r are unspecified). For the adaptive law (4)
  /// on the force path the references (5) are formed in place (bearing_references_into)
  /// and tau by adaptive_force_into, the law's own code, without theta_hat_dot (its
  /// gemv and allocations); with kept `out` and refs_, Y is the only allocation per
  /// robot besides u. Other laws run control().
  /// On the velocity path the sample applies the held input (Run::held()), so of the
  /// law at the pose and eta (control()'s xc) it needs only V's qd_r and s:
  /// references_at() on xc, and out[i].tau and u are left unspecified.
  /// `kinematics_current`: q_ and qd_ already hold the kinematics of y.
  void sample_control(const Eigen::VectorXd& y, const EdgeModes& modes, bool kinematics_current,
                      std::vector<ControllerOutput>& out, std::vector<Eigen::VectorXd>& u) const {
    if (!kinematics_current) kinematics(y);
    if (!external_meas_) sense(modes);
    out.resize(num_robots());
    refs_.resize(num_robots());
    if (velocity_) {
      xc_.resize(num_robots());
      for (int i = 0; i < num_robots(); ++i) {
        xc_[i] = x(y, i);  // the law's state, as control() forms it
        xc_[i].tail<2>() = eta_[i];
        references_at(i, xc_[i], theta_hat(y, i), out[i]);
      }
      return;
    }
    u.resize(num_robots());
    for (int i = 0; i < num_robots(); ++i) {
      const auto xi = x(y, i);
      ControllerOutput& o = out[i];
      if (const AdaptiveRendezvousController* c = adaptive_[i]) {
        BearingReferences& ref = refs_[i];
        bearing_references_into(c->structure(), xi, meas_[i], theta_hat(y, i),
                                "AdaptiveRendezvousController", ref);
        if (ref.active_bearings == 0 && c->isolated_policy() == IsolatedPolicy::kZeroForce)
          o.tau.setZero(c->num_dofs());
        else
          control_detail::adaptive_force_into(c->structure(), c->gains().k_c, xi, ref.qd_r, ref.qdd_r,
                                              ref.s, theta_hat(y, i), o.tau);
        o.qd_r = ref.qd_r;
        o.s = ref.s;
        o.active_bearings = ref.active_bearings;
      } else {
        o = laws_[i]->compute(xi, meas_[i], theta_hat(y, i));
      }
      u[i] = s_.robots[i].model->input_from_force(xi, o.tau);
      if (saturate_u_) saturate(u[i]);
    }
  }

  /// The references qd_r and s of (5) at y with the given modes, into out[i].qd_r and
  /// out[i].s (the rest of out[i] is unspecified): all V of (7) needs from the law.
  /// For the laws that return bearing_references()' values, only those are computed
  /// (no regressor, tau or theta_hat_dot), in place (bearing_references_into(): no
  /// allocation once out and the kept references have their sizes); any other law is
  /// evaluated in full. Continuous force path only (the velocity path's law runs on eta).
  void references(const Eigen::VectorXd& y, const EdgeModes& modes,
                  std::vector<ControllerOutput>& out) const {
    kinematics(y);
    if (!external_meas_) sense(modes);
    out.resize(num_robots());
    refs_.resize(num_robots());
    for (int i = 0; i < num_robots(); ++i) references_at(i, x(y, i), theta_hat(y, i), out[i]);
  }

  /// references() of robot i at the law's state xi (the measurements are sensed).
  template <class State, class Theta>
  void references_at(int i, const State& xi, const Theta& th, ControllerOutput& out) const {
    if (!bearing_refs_[i]) {
      out = laws_[i]->compute(xi, meas_[i], th);
      return;
    }
    BearingReferences& ref = refs_[i];
    bearing_references_into(laws_[i]->structure(), xi, meas_[i], th, "ClosedLoop::references", ref);
    out.qd_r = ref.qd_r;
    out.s = ref.s;
  }

  /// Velocity path: one interval of Section V's command path (VirtualController: law
  /// (21), u = J^{-T} tau, the virtual dynamics (10) with saturation, or a kinematic
  /// law through the inverse of (12)) at the start of every control interval of
  /// length dt; the new eta is the command.
  void velocity_update(const Eigen::VectorXd& y, const EdgeModes& modes, double dt) {
    if (controllers_.empty()) {  // built on the first call, from the setup's parts
      const ActuationRealism& a = s_.realism.actuation;
      for (int i = 0; i < num_robots(); ++i) {
        VirtualController::Parameters cp;
        cp.dynamics = virtual_[i].parameters();
        cp.head_offset = plant_[i].parameters().head_offset;
        cp.max_force = a.max_force;
        cp.max_torque = a.max_torque;
        if (project_) cp.projection = s_.realism.projection.bounds;
        controllers_.emplace_back(laws_[i], s_.robots[i].model, cp);
      }
    }
    kinematics(y);
    if (!external_meas_) sense(modes);
    for (int i = 0; i < num_robots(); ++i) {
      const VirtualController::Step step =
          controllers_[i].step(x(y, i).head<3>(), eta_[i], meas_[i], theta_hat(y, i), dt);
      eta_[i] = step.eta;
      if (safety_) {  // between the law and the robot
        const auto xi = x(y, i);
        const SafetyFilter::Result f =
            filters_[i].filter(obstacles_[i], Pose2d{xi[0], xi[1], xi[2]}, eta_[i]);
        command_[i] = f.command;
        SafetyStats& st = safety_stats_;
        ++st.commands;
        if (f.report.intervened) {
          ++st.interventions;
          st.max_correction = std::max(st.max_correction, f.report.correction);
          st.sum_correction += f.report.correction;
          st.intervention_time += dt;
        }
        if (f.report.infeasible) ++st.infeasible;
      }
      held_u_[i] = step.u;
      held_theta_dot_[i] = step.law.theta_hat_dot;
    }
  }

  /// A zero time constant: the robot moves with the command at once.
  void apply_exact_velocity(Eigen::VectorXd& y) const {
    if (!velocity_ || s_.realism.actuation.time_constant > 0.0 || external_plant()) return;
    for (int i = 0; i < num_robots(); ++i) x_mut(y, i).tail<2>() = plant_[i].exact_velocity(command(i));
  }

  /// After an accepted step: speed limits of the force path and theta_hat bounds.
  void enforce_bounds(Eigen::VectorXd& y) const {
    const ActuationRealism& a = s_.realism.actuation;
    for (int i = 0; i < num_robots(); ++i) {
      if (speed_limit_) {
        auto xi = x_mut(y, i);
        xi[3] = std::clamp(xi[3], -a.max_speed, a.max_speed);
        xi[4] = std::clamp(xi[4], -a.max_turn_rate, a.max_turn_rate);
      }
      if (project_) {
        auto th = y.segment(th_off_[i], s_.robots[i].model->num_params());
        clamp_theta(s_.realism.projection.bounds, th);
      }
    }
  }

  /// Zero-order hold for the sampled controller: u and theta_hat_dot stay fixed.
  void hold(const std::vector<ControllerOutput>& out, const std::vector<Eigen::VectorXd>& u) {
    for (int i = 0; i < num_robots(); ++i) {
      held_u_[i] = u[i];
      held_theta_dot_[i] = out[i].theta_hat_dot;
    }
  }

  /// bodies.collision: contact (docs/bodies.md): the native input each robot's contact
  /// forces add, into contact_u_. Every overlapping pair (BodyGrid) pushes with
  /// contact_force() at the body centres, equal and opposite, mapped by each model's
  /// input_from_body_force() (J_b^T F).
  void contact_inputs(const Eigen::VectorXd& y) const {
    const int n = num_robots();
    const auto d = static_cast<std::size_t>(body_dim_);
    for (int i = 0; i < n; ++i) {
      const RobotModel& m = *s_.robots[i].model;
      const auto xi = x(y, i);
      const Eigen::VectorXd c = m.body_centre(xi), v = m.body_velocity(xi);
      for (std::size_t k = 0; k < d; ++k) {
        centres_[i * d + k] = c[static_cast<Eigen::Index>(k)];
        body_vel_[i * d + k] = v[static_cast<Eigen::Index>(k)];
      }
      contact_u_[i].setZero(m.num_inputs());
    }
    grid_.build(centres_, body_dim_, radii_);
    grid_.contacts(contacts_);
    const auto at = [&](const std::vector<double>& a, int i) {
      return Eigen::Map<const Eigen::VectorXd>(a.data() + static_cast<std::size_t>(i) * d,
                                               static_cast<Eigen::Index>(d));
    };
    for (const BodyContact& k : contacts_) {
      const Eigen::VectorXd f =
          contact_force(s_.bodies.contact, at(centres_, k.i), at(centres_, k.j), at(body_vel_, k.i),
                        at(body_vel_, k.j), radii_[k.i], radii_[k.j]);  // on j
      contact_u_[k.j] += s_.robots[k.j].model->input_from_body_force(x(y, k.j), f);
      contact_u_[k.i] += s_.robots[k.i].model->input_from_body_force(x(y, k.i), -f);
    }
  }

  /// y' for the continuous controller (sampled = false) or with the held inputs.
  void rhs(const Eigen::VectorXd& y, const EdgeModes& modes, bool sampled, Eigen::VectorXd& dy) const {
    if (!sampled) control(y, modes, scratch_out_, scratch_u_);
    if (contact_) contact_inputs(y);
    for (int i = 0; i < num_robots(); ++i) {
      const RobotModel& m = *s_.robots[i].model;
      const Eigen::VectorXd& u_law = sampled ? held_u_[i] : scratch_u_[i];
      if (contact_ && !velocity_) contact_u_[i] += u_law;  // the force path: u + J_b^T F
      const Eigen::VectorXd& u = contact_ && !velocity_ ? contact_u_[i] : u_law;
      const Eigen::VectorXd& thd = sampled ? held_theta_dot_[i] : scratch_out_[i].theta_hat_dot;
      if (external_plant()) {
        dy.segment<5>(x_off_[i]).setZero();  // advanced by the plant after the step
      } else if (velocity_) {
        dy.segment<5>(x_off_[i]) = plant_[i].derivative(x(y, i), command(i));
        // The velocity servo's plant is the robot's body (10): a contact force adds its
        // acceleration J_b^T F / Mbar on top of the servo's lag (docs/bodies.md).
        if (contact_) {
          const auto xi = x(y, i);
          dy.segment<5>(x_off_[i]) += m.state_derivative(xi, contact_u_[i]) -
                                      m.state_derivative(xi, Eigen::VectorXd::Zero(m.num_inputs()));
        }
      } else if (friction_ || speed_limit_ || offsets_) {
        dy.segment(x_off_[i], m.num_states()) = plant_derivative(i, x(y, i), u);
      } else {
        dy.segment(x_off_[i], m.num_states()) = m.state_derivative(x(y, i), u);
      }
      dy.segment(th_off_[i], m.num_params()) = thd;
    }
  }

  /// Force path with plant mismatch and speed limits (unicycle state
  /// [x_o, y_o, phi, v, omega], u = [force, torque]).
  Eigen::VectorXd plant_derivative(int i, const Eigen::Ref<const Eigen::VectorXd>& xi,
                                   const Eigen::VectorXd& u) const {
    const PlantMismatch& p = s_.realism.plant;
    const ActuationRealism& a = s_.realism.actuation;
    Eigen::VectorXd ua = u;
    ua[0] -= p.linear_friction * xi[3];  // unmodelled viscous friction
    ua[1] -= p.angular_friction * xi[4];
    Eigen::VectorXd dx = s_.robots[i].model->state_derivative(xi, ua);
    if (offsets_) {  // wheel-speed offsets: the robot moves with v + b_v, omega + b_w
      dx[0] += p.linear_offset * std::cos(xi[2]);
      dx[1] += p.linear_offset * std::sin(xi[2]);
      dx[2] += p.angular_offset;
    }
    if (speed_limit_) {  // the motors cannot go faster: no acceleration beyond the limit
      if (std::abs(xi[3]) >= a.max_speed && dx[3] * xi[3] > 0.0) dx[3] = 0.0;
      if (std::abs(xi[4]) >= a.max_turn_rate && dx[4] * xi[4] > 0.0) dx[4] = 0.0;
    }
    return dx;
  }

  void saturate(Eigen::VectorXd& u) const {
    const ActuationRealism& a = s_.realism.actuation;
    u[0] = std::clamp(u[0], -a.max_force, a.max_force);
    if (u.size() > 1) u[1] = std::clamp(u[1], -a.max_torque, a.max_torque);
  }

  const std::vector<Eigen::VectorXd>& held_u() const { return held_u_; }
  const std::vector<Eigen::VectorXd>& q() const { return q_; }
  const std::vector<Eigen::VectorXd>& qd() const { return qd_; }

 private:
  const SimulationSetup& s_;
  std::vector<int> x_off_, th_off_;
  int size_ = 0;
  std::vector<std::shared_ptr<const ControlLaw>> laws_;  ///< one per robot
  std::vector<char> bearing_refs_;  ///< per robot: references() may use bearing_references()
  /// Per robot: the AdaptiveLaw's controller when its law is exactly AdaptiveLaw, else null.
  std::vector<const AdaptiveRendezvousController*> adaptive_;
  mutable std::vector<Eigen::VectorXd> q_, qd_;
  mutable std::vector<std::vector<NeighbourMeasurement>> meas_;
  std::vector<std::vector<int>> mirror_;         ///< meas_[i][k]'s edge is meas_[j][mirror_[i][k]] at j
  mutable Eigen::VectorXd rel_;                  ///< sense(): qd_j - qd_i
  mutable std::vector<BearingReferences> refs_;  ///< references(): kept between calls
  mutable std::vector<Eigen::VectorXd> xc_;      ///< sample_control(): the velocity path's law state
  mutable std::vector<ControllerOutput> scratch_out_;
  mutable std::vector<Eigen::VectorXd> scratch_u_;
  std::vector<Eigen::VectorXd> held_u_, held_theta_dot_;
  bool external_meas_ = false;
  bool velocity_ = false, saturate_u_ = false, speed_limit_ = false, friction_ = false;
  bool offsets_ = false, project_ = false;
  bool contact_ = false;
  int body_dim_ = 2;
  std::vector<double> radii_;
  mutable std::vector<double> centres_, body_vel_;
  mutable BodyGrid grid_;
  mutable std::vector<BodyContact> contacts_;
  mutable std::vector<Eigen::VectorXd> contact_u_;
  mutable std::vector<double> heading_;
  std::vector<int> phi_idx_;
  std::vector<VirtualUnicycle> virtual_;
  std::vector<VirtualController> controllers_;  ///< velocity path, one per robot
  std::vector<VelocityTrackingUnicycle> plant_;
  std::vector<Eigen::Vector2d> eta_;
  std::unique_ptr<PlantState> plant_state_;  ///< the external plant's run state, if any
  std::vector<Eigen::Vector2d> plant_commands_;
  bool safety_ = false;
  std::optional<LidarModel> lidar_;
  std::vector<SafetyFilter> filters_;
  std::vector<SafetyFilter::Obstacles> obstacles_;  // each robot's latest scan, odometry frame
  std::vector<Eigen::Vector2d> command_;
  SafetyStats safety_stats_;
};

/// Runs one simulation; all mutable run data lives here, not in the Simulator.
class Run {
 public:
  Run(const SimulationSetup& s, const Simulator::Progress& progress,
      const Simulator::SampleObserver& on_sample)
      : s_(s), loop_(s), monitor_(s), progress_(progress), on_sample_(on_sample) {
    const SensingRealism& sr = s.realism.sensing;
    if (sr.active()) {
      sense_period_ = sr.sample_rate_hz > 0.0 ? 1.0 / sr.sample_rate_hz : s.integrator.step;
      pipeline_.emplace(*s.graph, sr, sense_period_, s.realism.seed, s.robots.front().model->num_dofs());
      loop_.use_external_measurements();
    }
    // The states named phi, v and omega of each robot (recorded and tracked).
    const int n = static_cast<int>(s.robots.size());
    phi_idx_.assign(n, -1);
    v_idx_.assign(n, -1);
    w_idx_.assign(n, -1);
    for (int i = 0; i < n; ++i) {
      const auto names = s.robots[i].model->state_names();
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k] == "phi") phi_idx_[i] = static_cast<int>(k);
        if (names[k] == "v") v_idx_[i] = static_cast<int>(k);
        if (names[k] == "omega") w_idx_[i] = static_cast<int>(k);
      }
    }
    bounded_ = s.realism.projection.enabled || (s.realism.actuation.command == CommandPath::kForce &&
                                                (std::isfinite(s.realism.actuation.max_speed) ||
                                                 std::isfinite(s.realism.actuation.max_turn_rate)));
  }

  RunResult execute();

 private:
  bool sampled() const { return s_.controller.mode == ControllerTiming::kSampled; }
  /// Inputs are held over an interval: the sampled controller, or the velocity
  /// path (its virtual dynamics advance once per interval).
  bool held() const { return sampled() || loop_.velocity_path(); }

  /// One sample of the sensor pipeline at time t from the state y.
  void sense_sample(double t, const Eigen::VectorXd& y, const EdgeModes& modes) {
    loop_.kinematics(y);
    const SensorWorld world{loop_.q(), loop_.qd(), loop_.heading(), modes};
    const SensorSampleReport rep = pipeline_->sample(t, world, loop_.measurements());
    RunSummary& sum = result_.summary;
    ++sum.sensor_samples;
    sum.max_sensing_components = std::max(sum.max_sensing_components, rep.components);
    if (rep.components > 1) {
      if (!sum.sensing_disconnected) sum.first_disconnected_time = t;
      sum.sensing_disconnected = true;
      sum.disconnected_duration += sense_period_;
    }
  }
  double delta() const { return s_.sensing.delta; }
  bool ideal() const { return s_.sensing.delta == 0.0; }

  /// Edge modes for state y: active iff |q_i - q_j| > delta and (for the merge
  /// policy) the edge has not been merged.
  void modes_for(const Eigen::VectorXd& y, EdgeModes& modes) {
    loop_.edge_distances(y, dist_);
    modes.resize(dist_.size());
    for (std::size_t e = 0; e < dist_.size(); ++e) {
      const bool close = ideal() ? dist_[e] < s_.sensing.coincidence_radius : dist_[e] <= delta();
      if (ideal() && close && s_.sensing.coincidence == CoincidencePolicy::kMerge) merged_[e] = 1;
      modes[e] = !close && !merged_[e];
    }
  }

  bool rendezvous_flag(const EdgeModes& modes) const {
    // (23): Delta = 1 when every practical bearing is zero.
    return std::none_of(modes.begin(), modes.end(), [](char m) { return m != 0; });
  }

  /// V of (7) (and its rate (8) into *v_dot) at y with the law's outputs `out`, whose
  /// s and qd_r are swapped into V's terms (out keeps the terms' previous storage, so a
  /// kept `out` is refilled with no allocation); the kinematics of y are the loop's
  /// current ones (control() at y just ran).
  LyapunovValue lyapunov(const Eigen::VectorXd& y, std::vector<ControllerOutput>& out, double* v_dot) {
    std::vector<LyapunovRobotTerms>& terms = terms_;  // reused: q and theta_tilde keep their storage
    terms.resize(loop_.num_robots());
    for (int i = 0; i < loop_.num_robots(); ++i) {
      const RobotSetup& r = s_.robots[i];
      const auto xi = loop_.x(y, i);
      terms[i].q = loop_.q()[i];
      terms[i].s.swap(out[i].s);
      r.model->M_into(xi, terms[i].M);
      terms[i].theta_tilde = loop_.theta_hat(y, i) - r.model->theta();
      terms[i].qd_r.swap(out[i].qd_r);
      terms[i].k_c = r.gains.k_c;
      terms[i].gamma = r.gains.gamma;
    }
    if (v_dot) *v_dot = lyapunov_derivative(terms);
    return lyapunov_function(*s_.graph, terms, lyapunov_scratch_);
  }

  /// Returns the index of the first robot whose state is non-finite or beyond the
  /// divergence bound, or -1.
  int check_divergence(const Eigen::VectorXd& y, std::string& why) const {
    const double bound = s_.stop.divergence_bound;
    for (int i = 0; i < loop_.num_robots(); ++i) {
      const auto xi = loop_.x(y, i);
      const auto th = loop_.theta_hat(y, i);
      if (!xi.allFinite() || !th.allFinite()) {
        why = "state became non-finite";
        return i;
      }
      if (xi.lpNorm<Eigen::Infinity>() > bound) {
        why = "state exceeded the divergence bound";
        return i;
      }
      if (th.lpNorm<Eigen::Infinity>() > bound) {
        why = "theta_hat exceeded the divergence bound";
        return i;
      }
    }
    return -1;
  }

  void record(double t, const Eigen::VectorXd& y, const EdgeModes& modes);
  void track(double t, const Eigen::VectorXd& y, const EdgeModes& modes);

 private:
  friend class ::rendezvous::ReferenceRecorder;
  /// The TeamSample at (t, y) with the edge modes `modes`; `kinematics_current`: the
  /// loop's kinematics are those of y (modes_for(y) just ran).
  TeamSample make_sample(double t, const Eigen::VectorXd& y, const EdgeModes& modes,
                         bool kinematics_current = false);
  /// The Lyapunov part of track(): V of (7) non-increasing over steps with no switch.
  void check_lyapunov(const Eigen::VectorXd& y, const EdgeModes& modes, RunSummary& sum);

  const SimulationSetup& s_;
  ClosedLoop loop_;
  CollisionMonitor monitor_;
  const Simulator::Progress& progress_;
  const Simulator::SampleObserver& on_sample_;
  RunResult result_;
  std::vector<double> dist_;
  std::vector<char> merged_;
  /// Time of each edge's last mode switch: a switch is located only when the edge
  /// has not switched within the last integrator.step (see the step loop).
  std::vector<double> last_switch_;
  std::vector<ControllerOutput> out_;
  std::vector<Eigen::VectorXd> u_;
  std::vector<ControllerOutput> sample_out_;  ///< make_sample()'s law outputs, kept between calls
  std::vector<Eigen::VectorXd> sample_u_;     ///< make_sample()'s inputs, kept between calls
  std::vector<LyapunovRobotTerms> terms_;     ///< lyapunov()'s terms, kept between calls
  Eigen::VectorXd lyapunov_scratch_;          ///< lyapunov_function()'s M_i s_i
  std::vector<ControllerOutput> check_out_;   ///< check_lyapunov()'s references, kept between calls
  LyapunovTrend lyapunov_trend_;              ///< check_lyapunov()'s chain of steps
  std::optional<SensorPipeline> pipeline_;
  std::vector<int> phi_idx_, v_idx_, w_idx_;
  double sense_period_ = kInf;
  bool bounded_ = false;
  double effort_t_ = 0.0;  ///< time of the last control-effort update
  /// make_sample() forms the closest pair and the spread on a second thread (a large team
  /// recorded with threads, ReferenceRecorder).
  bool beside_ = false;
};

void Run::record(double t, const Eigen::VectorXd& y, const EdgeModes& modes) {
  if (!s_.output.record) return;
  result_.samples.push_back(make_sample(t, y, modes));
  if (on_sample_) on_sample_(result_.samples.back());
}

TeamSample Run::make_sample(double t, const Eigen::VectorXd& y, const EdgeModes& modes,
                            bool kinematics_current) {
  std::vector<ControllerOutput>& out = sample_out_;
  std::vector<Eigen::VectorXd>& u = sample_u_;
  // With beside_: the closest pair (monitor_ and y alone) beside the law, then the spread
  // (the loop's q, only read from here on) beside V and the robots' rows.
  std::future<ClosestBodies> closest;
  if (beside_) closest = std::async(std::launch::async, [&] { return monitor_.closest(y); });
  loop_.sample_control(y, modes, kinematics_current, out, u);
  std::future<double> spread;
  if (beside_) spread = std::async(std::launch::async, [&] { return team_spread(loop_.q()); });
  const std::vector<Eigen::VectorXd>& applied = held() ? loop_.held_u() : u;
  TeamSample sample;
  sample.t = t;
  sample.V = lyapunov(y, out, &sample.V_dot);
  loop_.kinematic_edge_distances(dist_);  // control() computed the kinematics of y
  const auto& edges = s_.graph->edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    sample.total_distance += dist_[e];
    sample.active_edges += modes[e] ? 1 : 0;
  }
  sample.rendezvous = rendezvous_flag(modes);
  if (const ClosestBodies c = beside_ ? closest.get() : monitor_.closest(y); c.i >= 0)
    sample.min_clearance = c.gap;
  if (!beside_) sample.spread = team_spread(loop_.q());
  sample.robots.reserve(loop_.num_robots());
  for (int i = 0; i < loop_.num_robots(); ++i) {
    const RobotSetup& r = s_.robots[i];
    RobotSample rs;
    rs.x = loop_.x(y, i);
    rs.q = loop_.q()[i];
    rs.qd = loop_.qd_is_model_qd() ? loop_.qd()[i] : r.model->qd(rs.x);
    if (held()) rs.u = applied[i];
    else rs.u = std::move(u[i]);  // refilled by the next sample_control()
    rs.tau = r.model->force_from_input(rs.x, rs.u);
    rs.theta_hat = loop_.theta_hat(y, i);
    rs.speed = rs.qd.norm();
    if (phi_idx_[i] >= 0) rs.heading = rs.x[phi_idx_[i]];
    if (v_idx_[i] >= 0) rs.v = rs.x[v_idx_[i]];
    if (w_idx_[i] >= 0) rs.omega = rs.x[w_idx_[i]];
    sample.robots.push_back(std::move(rs));
  }
  if (beside_) sample.spread = spread.get();
  return sample;
}

/// Per-step bookkeeping: peak speeds, theta_hat norms, the rendezvous flag and the
/// Lyapunov monotonicity check.
void Run::track(double t, const Eigen::VectorXd& y, const EdgeModes& modes) {
  RunSummary& sum = result_.summary;
  monitor_.observe(t, y);
  loop_.kinematics(y);
  for (int i = 0; i < loop_.num_robots(); ++i) {
    sum.peak_speed[i] = std::max(sum.peak_speed[i], loop_.qd()[i].norm());
    sum.max_theta_hat_norm[i] = std::max(sum.max_theta_hat_norm[i], loop_.theta_hat(y, i).norm());
    if (v_idx_[i] >= 0) {
      const auto xi = loop_.x(y, i);
      sum.peak_linear_speed[i] = std::max(sum.peak_linear_speed[i], std::abs(xi[v_idx_[i]]));
      if (w_idx_[i] >= 0)
        sum.peak_angular_speed[i] = std::max(sum.peak_angular_speed[i], std::abs(xi[w_idx_[i]]));
    }
  }
  // The input applied at this time: the held one, or (continuous law) the law
  // evaluated at the step end. Its peak (realism only) and the control effort
  // sum_i |tau_i|^2 over the time since the last call (right-endpoint rule).
  {
    std::vector<ControllerOutput> out;
    std::vector<Eigen::VectorXd> u;
    if (!held()) loop_.control(y, modes, out, u);
    const std::vector<Eigen::VectorXd>& applied = held() ? loop_.held_u() : u;
    double tau2 = 0.0;
    for (int i = 0; i < loop_.num_robots(); ++i) {
      if (applied[i].size() == 0) continue;
      tau2 += s_.robots[i].model->force_from_input(loop_.x(y, i), applied[i]).squaredNorm();
      if (!held() && !s_.realism.actuation.active()) continue;
      if (sum.peak_input[i].size() != applied[i].size())
        sum.peak_input[i] = Eigen::VectorXd::Zero(applied[i].size());
      sum.peak_input[i] = sum.peak_input[i].cwiseMax(applied[i].cwiseAbs());
    }
    if (sum.control_effort) *sum.control_effort += (t - effort_t_) * tau2;
    effort_t_ = t;
  }
  const bool flag = rendezvous_flag(modes);
  if (flag && !sum.rendezvous_reached) {
    sum.rendezvous_reached = true;
    sum.rendezvous_time = t;
  }
  for (EventOutcome& ev : sum.events)
    if (flag && t >= ev.time && !ev.regained_time) ev.regained_time = t;
  check_lyapunov(y, modes, sum);
}

void Run::check_lyapunov(const Eigen::VectorXd& y, const EdgeModes& modes, RunSummary& sum) {
  // V of (7) is non-increasing while every edge is active (the bearings are then
  // the ideal ones (2)) and the law is continuous; checked step by step.
  const bool all_active = std::all_of(modes.begin(), modes.end(), [](char m) { return m != 0; });
  if (LyapunovTrend::applies(s_) && all_active) {
    std::vector<ControllerOutput>& out = check_out_;  // reused between steps
    loop_.references(y, modes, out);
    lyapunov_trend_.observe(lyapunov(y, out, nullptr).total, sum);
  } else {
    lyapunov_trend_.restart();
  }
}

RunResult Run::execute() {
  const auto wall_start = std::chrono::steady_clock::now();
  RunSummary& sum = result_.summary;
  const int n = loop_.num_robots();
  sum.peak_speed.assign(n, 0.0);
  sum.max_theta_hat_norm.assign(n, 0.0);
  sum.peak_linear_speed.assign(n, 0.0);
  sum.peak_angular_speed.assign(n, 0.0);
  sum.peak_input.assign(n, Eigen::VectorXd());
  sum.control_effort = 0.0;
  for (const RobotSetup& r : s_.robots)
    if (r.law && r.law->output() == LawOutput::kVelocity) sum.control_effort.reset();
  merged_.assign(loop_.num_edges(), 0);
  last_switch_.assign(loop_.num_edges(), -kInf);

  Eigen::VectorXd y = loop_.initial_state();
  Eigen::VectorXd y_new(y.size());
  EdgeModes modes, new_modes;
  modes_for(y, modes);

  const double T = s_.stop.duration;
  const double out_period = 1.0 / s_.output.rate_hz;
  const double tick_period = sampled() ? 1.0 / s_.controller.rate_hz : kInf;
  long next_out = 1, next_tick = 1;
  std::size_t next_event = 0;
  double t = 0.0;
  double flag_since = -1.0;  // time Delta last became 1
  double last_event_time = -1.0;

  const OdeRhs f = [&](double, const Eigen::VectorXd& yy, Eigen::VectorXd& dy) {
    // A stage state that overflowed: NaN, so that check_divergence() ends the run
    // as diverged instead of the models refusing the non-finite input.
    if (!yy.allFinite()) {
      dy.setConstant(yy.size(), std::numeric_limits<double>::quiet_NaN());
      return;
    }
    loop_.rhs(yy, modes, held(), dy);
  };

  auto finish_early = [&](RunStatus status, int robot, double when, const std::string& msg) {
    sum.status = status;
    sum.failed_robot = robot >= 0 ? std::optional<int>(robot) : std::nullopt;
    sum.failed_time = when;
    sum.message = msg;
  };

  auto coincidence_check = [&]() -> bool {
    if (!ideal() || s_.sensing.coincidence != CoincidencePolicy::kStop) return false;
    const auto& edges = s_.graph->edges();
    for (std::size_t e = 0; e < dist_.size(); ++e) {
      if (dist_[e] < s_.sensing.coincidence_radius) {
        std::ostringstream os;
        os << "robots " << s_.robots[edges[e].i].name << " and " << s_.robots[edges[e].j].name
           << " met at t = " << t << " s (|q_i - q_j| < " << s_.sensing.coincidence_radius
           << " m), where the ideal bearing (2) is singular; stopped (sensing.coincidence: stop)";
        finish_early(RunStatus::kCoincidence, edges[e].i, t, os.str());
        return true;
      }
    }
    return false;
  };

  // Apply events scheduled at t = 0 before anything else.
  auto apply_events = [&]() {
    while (next_event < s_.events.size() && s_.events[next_event].time <= t) {
      const RelocateEvent& ev = s_.events[next_event];
      const bool before = rendezvous_flag(modes);
      loop_.x_mut(y, ev.robot) = s_.robots[ev.robot].model->rest_state(ev.pose);
      if (loop_.external_plant()) loop_.place_in_plant(ev.robot, y);
      modes_for(y, modes);
      EventOutcome outcome;
      outcome.time = ev.time;
      outcome.robot = ev.robot;
      outcome.lost = before && !rendezvous_flag(modes);
      sum.events.push_back(outcome);
      last_event_time = ev.time;
      flag_since = rendezvous_flag(modes) ? t : -1.0;
      ++next_event;
    }
  };

  DormandPrince54Stepper dp;
  Rk4Stepper rk4;
  std::vector<ControllerOutput> out;
  std::vector<Eigen::VectorXd> u;
  auto do_tick = [&]() {
    if (loop_.velocity_path()) {
      loop_.velocity_update(y, modes, tick_period);
      loop_.apply_exact_velocity(y);
      return;
    }
    loop_.control(y, modes, out, u);
    loop_.hold(out, u);
  };
  long next_sense = 1;

  // A value that overflows inside the law or a model (a finite state, a non-finite
  // force) makes a component refuse it with NonFiniteValue: the setup was
  // validated, so that is this run diverging. It ends as kDiverged with its outputs
  // up to the last finite state, like check_divergence().
  const auto diverged_inside = [&](const NonFiniteValue& e) {
    std::ostringstream os;
    os << "a value became non-finite at t = " << t << " s (" << e.what() << ")";
    finish_early(RunStatus::kDiverged, -1, t, os.str());
  };
  const double scan_period = loop_.safety() ? 1.0 / s_.safety.lidar_rate_hz : kInf;
  long next_scan = 1;
  try {
    apply_events();
    if (loop_.safety()) loop_.take_scans(y);
    if (pipeline_) sense_sample(0.0, y, modes);
    if (sampled()) do_tick();
    // Velocity path with a continuous law: the first interval's command.
    const bool velocity_per_step = loop_.velocity_path() && !sampled();
    bool velocity_fresh = false;  // the command for the coming step is already computed
    if (velocity_per_step) {
      loop_.velocity_update(y, modes, s_.integrator.step);
      loop_.apply_exact_velocity(y);
      velocity_fresh = true;
    }
    record(0.0, y, modes);
    track(0.0, y, modes);
    if (rendezvous_flag(modes)) flag_since = 0.0;
    if (coincidence_check()) {
      sum.end_time = t;
    }

    double h = s_.integrator.step;
    double segment_start = 0.0;  // last boundary reached
    long segment_steps = 0;      // fixed steps taken since it
    const bool adaptive = s_.integrator.kind == IntegratorKind::kDormandPrince54;
    double chatter_until = -kInf;  // an edge switched twice within integrator.step
    double progress_next = 0.0;

    while (sum.status == RunStatus::kOk && t < T) {
      // Next boundary: output sample, controller tick, event or the end.
      double boundary = std::min(T, static_cast<double>(next_out) * out_period);
      if (sampled()) boundary = std::min(boundary, static_cast<double>(next_tick) * tick_period);
      if (next_event < s_.events.size()) boundary = std::min(boundary, s_.events[next_event].time);
      if (pipeline_) boundary = std::min(boundary, static_cast<double>(next_sense) * sense_period_);
      if (loop_.safety()) boundary = std::min(boundary, static_cast<double>(next_scan) * scan_period);

      double step = adaptive ? std::min(h, s_.integrator.max_step) : s_.integrator.step;
      // While an edge chatters, adaptive steps are at most integrator.step (below).
      if (adaptive && t < chatter_until) step = std::min(step, s_.integrator.step);
      bool to_boundary = false;
      if (t + step >= boundary - 1e-12 * std::max(1.0, std::abs(boundary))) {
        step = boundary - t;
        to_boundary = true;
      }
      if (step <= 0.0) {  // already at the boundary
        to_boundary = true;
        step = 0.0;
      }

      if (step > 0.0) {
        if (velocity_per_step) {
          if (!velocity_fresh) {
            loop_.velocity_update(y, modes, step);
            loop_.apply_exact_velocity(y);
          }
          velocity_fresh = false;
        }
        if (adaptive) {
          const double err = dp.step(f, t, y, step, y_new, s_.integrator.rtol, s_.integrator.atol);
          if (err > 1.0 && step > s_.integrator.min_step) {
            ++sum.rejected_steps;
            h = std::max(s_.integrator.min_step, step * DormandPrince54Stepper::step_factor(err));
            dp.invalidate();  // k1 is still valid, but keep the logic simple and safe
            continue;
          }
          h = std::clamp(step * DormandPrince54Stepper::step_factor(err), s_.integrator.min_step,
                         s_.integrator.max_step);
          if (to_boundary) h = std::max(h, s_.integrator.step);
        } else {
          rk4.step(f, t, y, step, y_new);
          if (loop_.external_plant()) loop_.advance_plant(t, step, y_new);
        }

        if (bounded_) loop_.enforce_bounds(y_new);
        std::string why;
        const int bad = check_divergence(y_new, why);
        if (bad >= 0) {
          std::ostringstream os;
          os << "robot " << s_.robots[bad].name << " diverged at t = " << (t + step) << " s: " << why;
          finish_early(RunStatus::kDiverged, bad, t + step, os.str());
          break;
        }

        // Discontinuities of (22): the modes were frozen during the step. If an edge
        // crossed delta inside an adaptive step, shorten the step to end just past the
        // crossing (secant location) so the switch is not stepped over blindly.
        const std::vector<char> merged_before = merged_;
        modes_for(y_new, new_modes);
        //
        // An edge that switched less than integrator.step ago is chattering: the law
        // pushes its distance back across delta at once (sliding along |q_i - q_j| =
        // delta), and locating every crossing shrinks the steps geometrically towards
        // min_step (scenarios/arms.yaml with dopri5: 1.26 million steps to t = 1 s).
        // Such a switch is not located; it happens at the step's end as with RK4, and
        // for integrator.step after it steps are at most integrator.step long, so the
        // sliding is resolved as RK4 at that step resolves it (docs/simulator.md).
        if (adaptive && new_modes != modes && step > s_.integrator.min_step * 2) {
          std::vector<double> d_end = dist_;
          loop_.edge_distances(y, dist_);
          double frac = 1.0;
          const double thr = ideal() ? s_.sensing.coincidence_radius : delta();
          for (std::size_t e = 0; e < modes.size(); ++e) {
            if (new_modes[e] == modes[e] || t - last_switch_[e] < s_.integrator.step) continue;
            const double d0 = dist_[e] - thr, d1 = d_end[e] - thr;
            if (d0 != d1) frac = std::min(frac, std::clamp(d0 / (d0 - d1), 0.0, 1.0));
          }
          const double located = step * frac * (1.0 + 1e-3) + s_.integrator.min_step;
          if (located < step * 0.999 && step - located > 1e-9) {
            merged_ = merged_before;  // the probe must not latch merges
            h = located;
            dp.invalidate();
            ++sum.rejected_steps;
            continue;
          }
        }
        if (adaptive) {
          if (new_modes != modes) dp.invalidate();
          else dp.accept();
        }
        // Fixed steps count from the last boundary so that times are k * h exactly
        // (no drift from repeated addition).
        const double t_new =
            to_boundary ? boundary
            : adaptive  ? t + step
                        : segment_start + static_cast<double>(segment_steps + 1) * s_.integrator.step;
        if (new_modes != modes) {
          for (std::size_t e = 0; e < modes.size(); ++e) {
            sum.edge_switches += new_modes[e] != modes[e];
            if (new_modes[e] == modes[e]) continue;
            if (t - last_switch_[e] < s_.integrator.step) chatter_until = t_new + s_.integrator.step;
            last_switch_[e] = t_new;
            if (modes[e] && !new_modes[e] && !sum.first_switch_off_time)
              sum.first_switch_off_time = t_new;
          }
          lyapunov_trend_.restart();
        }
        y.swap(y_new);
        modes.swap(new_modes);
        t = t_new;
        if (to_boundary) {
          segment_start = t;
          segment_steps = 0;
        } else {
          ++segment_steps;
        }
        ++sum.steps;
        track(t, y, modes);
        if (coincidence_check()) break;
      } else {
        t = boundary;
        segment_start = t;
        segment_steps = 0;
      }

      if (to_boundary) {
        // Event first (its effect is recorded at its time), then ticks and outputs.
        if (next_event < s_.events.size() && s_.events[next_event].time <= t) {
          apply_events();
          dp.invalidate();
          track(t, y, modes);
          lyapunov_trend_.restart();
        }
        if (loop_.safety() && t >= static_cast<double>(next_scan) * scan_period - 1e-12) {
          loop_.take_scans(y);  // the next command update uses it
          while (static_cast<double>(next_scan) * scan_period <= t + 1e-12) ++next_scan;
        }
        if (pipeline_ && t >= static_cast<double>(next_sense) * sense_period_ - 1e-12) {
          sense_sample(t, y, modes);
          dp.invalidate();
          while (static_cast<double>(next_sense) * sense_period_ <= t + 1e-12) ++next_sense;
        }
        if (sampled() && t >= static_cast<double>(next_tick) * tick_period - 1e-12) {
          do_tick();
          dp.invalidate();
          while (static_cast<double>(next_tick) * tick_period <= t + 1e-12) ++next_tick;
        }
        if (t >= static_cast<double>(next_out) * out_period - 1e-12) {
          record(t, y, modes);
          while (static_cast<double>(next_out) * out_period <= t + 1e-12) ++next_out;
        }
      }

      const bool flag = rendezvous_flag(modes);
      if (flag && flag_since < 0.0) flag_since = t;
      if (!flag) flag_since = -1.0;
      if (s_.stop.rendezvous_hold_s && flag && next_event >= s_.events.size() &&
          t - flag_since >= *s_.stop.rendezvous_hold_s && t >= last_event_time) {
        break;
      }
      if (progress_ && t >= progress_next) {
        progress_(t, T);
        progress_next = t + T / 100.0;
      }
    }
  } catch (const NonFiniteValue& e) {
    diverged_inside(e);
  }

  sum.end_time = t;
  // The final sample (if the run did not end on the output grid).
  if (s_.output.record && (result_.samples.empty() || result_.samples.back().t < t)) {
    try {
      record(t, y, modes);
    } catch (const NonFiniteValue& e) {
      if (sum.status == RunStatus::kOk) diverged_inside(e);
    }
  }
  loop_.edge_distances(y, dist_);
  sum.final_total_distance = 0.0;
  for (double d : dist_) sum.final_total_distance += d;
  sum.final_spread = team_spread(loop_.q());
  sum.rendezvous_at_end = rendezvous_flag(modes);
  monitor_.write(sum);
  if (loop_.safety()) {
    const ClosedLoop::SafetyStats& st = loop_.safety_stats();
    sum.safety_commands = st.commands;
    sum.safety_interventions = st.interventions;
    sum.safety_infeasible = st.infeasible;
    sum.safety_max_correction = st.max_correction;
    sum.safety_mean_correction =
        st.interventions > 0 ? st.sum_correction / static_cast<double>(st.interventions) : 0.0;
    sum.safety_intervention_time = st.intervention_time;
    sum.lidar_scans = st.lidar_scans;
  }
  if (progress_) progress_(t, T);
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return std::move(result_);
}

}  // namespace

Simulator::Simulator(SimulationSetup setup) : setup_(std::move(setup)) {
  setup_.validate();
  plant_setup_ = setup_;
  // Plant mismatch: the true mass differs from the scenario's nominal one.
  const double scale = setup_.realism.plant.mass_scale;
  if (scale != 1.0) {
    for (RobotSetup& r : plant_setup_.robots) {
      Eigen::VectorXd theta = r.model->theta();
      theta[0] *= scale;  // unicycle theta = [m, I/l^2]: only m changes
      r.model = std::shared_ptr<const RobotModel>(r.model->with_theta(theta));
    }
  }
}

RunResult Simulator::run(const Progress& progress, const SampleObserver& on_sample) const {
  Run run(plant_setup_, progress, on_sample);
  return run.execute();
}

}  // namespace rendezvous

namespace rendezvous {

struct ReferenceRecorder::Impl {
  explicit Impl(const SimulationSetup& s) : setup(s), run(s, no_progress, no_observer) {}
  const SimulationSetup& setup;
  Simulator::Progress no_progress;
  Simulator::SampleObserver no_observer;
  Run run;
  EdgeModes new_modes;
};

ReferenceRecorder::ReferenceRecorder(const SimulationSetup& setup, int threads) {
  require(!setup.realism.active() || setup.realism.actuation.command == CommandPath::kVelocity,
          "ReferenceRecorder: needs no realism or the velocity path");
  impl_ = std::make_unique<Impl>(setup);
  impl_->run.merged_.assign(setup.graph->num_edges(), 0);
  impl_->run.beside_ = threads > 1 && static_cast<int>(setup.robots.size()) >= kThreadedRobots;
}

ReferenceRecorder::~ReferenceRecorder() = default;

int ReferenceRecorder::state_size() const { return impl_->run.loop_.size(); }

TeamSample ReferenceRecorder::sample(double t, const Eigen::VectorXd& y) {
  impl_->run.modes_for(y, impl_->new_modes);
  return impl_->run.make_sample(t, y, impl_->new_modes, /*kinematics_current=*/true);
}

void ReferenceRecorder::set_velocity_inputs(std::span<const double> eta, std::span<const double> u,
                                            std::span<const double> g, std::span<const double> gd) {
  Run& run = impl_->run;
  require(run.loop_.velocity_path(), "ReferenceRecorder: set_velocity_inputs needs the velocity path");
  const int n = run.loop_.num_robots();
  require(eta.size() == 2u * n && u.size() == 2u * n, "ReferenceRecorder: eta and u need ", 2 * n,
          " entries");
  for (int i = 0; i < n; ++i)
    run.loop_.set_velocity_inputs(i, Eigen::Vector2d(eta[2 * i], eta[2 * i + 1]),
                                  Eigen::Vector2d(u[2 * i], u[2 * i + 1]));
  if (!run.pipeline_) return;  // the law's bearings are the exact ones, sensed from y
  std::size_t c = 0;
  auto& meas = run.loop_.measurements();
  for (int i = 0; i < n; ++i) {
    const auto nbs = impl_->setup.graph->neighbours(i);
    for (std::size_t k = 0; k < nbs.size(); ++k, ++c) {
      require(2 * c + 1 < g.size() && 2 * c + 1 < gd.size(), "ReferenceRecorder: too few measurements");
      NeighbourMeasurement& m = meas[i][k];
      m.a_ij = nbs[k].a_ij;
      m.g_ij = Eigen::Vector2d(g[2 * c], g[2 * c + 1]);
      m.gd_ij = Eigen::Vector2d(gd[2 * c], gd[2 * c + 1]);
    }
  }
}

void ReferenceRecorder::hold_inputs(const Eigen::VectorXd& y) {
  Run& run = impl_->run;
  run.modes_for(y, impl_->new_modes);
  std::vector<ControllerOutput> out;
  std::vector<Eigen::VectorXd> u;
  run.loop_.control(y, impl_->new_modes, out, u);
  run.loop_.hold(out, u);
}

void ReferenceRecorder::observe_modes(const Eigen::VectorXd& y) {
  impl_->run.modes_for(y, impl_->new_modes);
}

bool ReferenceRecorder::all_edges_active(const Eigen::VectorXd& y) {
  impl_->run.modes_for(y, impl_->new_modes);
  return std::all_of(impl_->new_modes.begin(), impl_->new_modes.end(), [](char m) { return m != 0; });
}

}  // namespace rendezvous
