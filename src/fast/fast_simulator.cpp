#include "rendezvous/fast/fast_simulator.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <atomic>
#include <exception>
#include <thread>
#include <utility>

#include "rendezvous/error.hpp"
#include "rendezvous/sensing/measurement_buffer.hpp"
#include "rendezvous/sim/collision_monitor.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "../sim/parallel_for.hpp"

namespace rendezvous::fast {
namespace {

Support no(const std::string& why) { return {false, why}; }

/// For a setup with realism: why the optimised velocity path cannot run it (the first
/// feature it lacks, one line), or empty.
std::string velocity_path_refusal(const SimulationSetup& s) {
  const RealismSettings& re = s.realism;
  if (re.actuation.command != CommandPath::kVelocity)
    return "realism on the force path (command: force) runs on the reference Simulator";
  if (std::isfinite(re.actuation.max_force) || std::isfinite(re.actuation.max_torque))
    return "realism.actuation max_force / max_torque (input saturation) run on the reference "
           "Simulator";
  if (re.plant.active())
    return "realism.plant (friction, wheel-speed offsets, mass_scale) runs on the reference "
           "Simulator";
  if (re.projection.enabled)
    return "realism.theta_projection (theta_hat bounds) runs on the reference Simulator";
  if (s.safety.active()) return "the safety filter (safety.filter: cbf) runs on the reference Simulator";
  return {};
}

/// engine.run() with the collision report of every team (docs/bodies.md): one step at a
/// time, and CollisionMonitor (the reference's own reporting code) is shown each running
/// team's state at t = 0 and after every step (a running team's body centres only, read
/// from the engine's arrays, when they are a slice of the state). setups[k] is team k.
std::vector<RunSummary> run_reporting_bodies(FastEngine& engine,
                                             std::span<const SimulationSetup> setups) {
  const std::size_t teams = setups.size();
  std::vector<std::unique_ptr<CollisionMonitor>> monitors;
  std::vector<Eigen::VectorXd> y(teams);
  std::vector<char> running(teams, 1);
  std::vector<int> slice(teams);
  std::vector<std::size_t> centres_size(teams);
  std::vector<double> centres;
  for (std::size_t k = 0; k < teams; ++k) {
    monitors.push_back(std::make_unique<CollisionMonitor>(setups[k]));
    slice[k] = monitors[k]->centre_slice();
    centres_size[k] = setups[k].robots.size() * static_cast<std::size_t>(monitors[k]->dim());
    centres.resize(std::max(centres.size(), centres_size[k]));
    int size = 0;
    for (const RobotSetup& r : setups[k].robots) size += r.model->num_states() + r.model->num_params();
    y[k].resize(size);
    engine.team_state(static_cast<int>(k), y[k].data());
    monitors[k]->observe(engine.time(), y[k]);
  }
  const double T = setups.front().stop.duration;
  // Bursts of steps (all teams share one model, so one slice): the lane kernel logs each
  // inner step's centres when the step moved them, and the report is shown them after
  // the burst in their order; a run of inner steps that kept them is shown at once.
  if (slice.front() >= 0) engine.watch_centres(slice.front(), monitors.front()->dim());
  for (bool more = true; more;) {
    const double t0 = engine.time();
    more = engine.advance_pass();
    const double t = engine.time();
    if (t == t0) break;  // every team stopped before stepping
    // The steps before the last one of a burst: every running team kept running (a team
    // stops only in the bookkeeping after the last one); its centres at each step that
    // moved them are in the engine's log.
    if (const std::span<const double> inner = engine.inner_step_times(); !inner.empty())
      for (std::size_t k = 0; k < teams; ++k) {
        if (!running[k]) continue;
        CollisionMonitor& m = *monitors[k];
        const std::span<const double> team_centres(centres.data(), centres_size[k]);
        std::size_t same = 0;  // the first inner step of the run that kept the centres
        for (std::uint64_t moved = engine.inner_steps_moved(static_cast<int>(k)); moved != 0;
             moved &= moved - 1) {
          const auto s = static_cast<std::size_t>(std::countr_zero(moved));
          m.observe_same_centres(inner.subspan(same, s - same));
          engine.inner_centres(static_cast<int>(k), s, centres.data());
          m.observe_centres(inner[s], team_centres);
          same = s + 1;
        }
        m.observe_same_centres(inner.subspan(same));
      }
    for (std::size_t k = 0; k < teams; ++k) {
      if (!running[k]) continue;
      const bool still = engine.team_running(static_cast<int>(k));
      // A team that stopped in this step (diverged, or held rendezvous) did not take it;
      // one that reached the end did.
      if (still && slice[k] >= 0) {
        // The two cheap cases, tested on the engine's arrays: a team at rest (the
        // centres did not move in this step: touching pairs add the step to their
        // contact time; nothing is copied), and a quiet step (no contact now or at the
        // last step, no pair below the minimum clearance so far: the report only moves on
        // in time). Both give what the full pass below gives (docs/bodies.md).
        CollisionMonitor& m = *monitors[k];
        const int team = static_cast<int>(k);
        if (!engine.team_centres_moved(team, slice[k], m.dim(), centres.data())) {
          m.observe_same_centres(t);
          running[k] = still;
          continue;
        }
        // (A team whose full pass compares every pair, CollisionMonitor::observe_small,
        // skips the quiet test: that pass makes the same test pair by pair on the centres
        // just copied, and for a quiet step gives what observe_quiet() gives.)
        const double skip = m.quiet_above();
        if (skip >= 0.0 && !m.every_pair() &&
            engine.team_bodies_apart(team, slice[k], m.dim(), m.radii().data(), skip)) {
          m.observe_quiet(t);
          running[k] = still;
          continue;
        }
        // A running team's state is finite (the engine stops a team the step its state
        // turns non-finite), so the centres alone were read, straight from the engine.
        m.observe_centres(t, std::span<const double>(centres.data(), centres_size[k]));
      } else if (still || t >= T) {
        engine.team_state(static_cast<int>(k), y[k].data());
        monitors[k]->observe(t, y[k]);
      }
      running[k] = still;
    }
  }
  std::vector<RunSummary> sums = engine.summaries();
  for (std::size_t k = 0; k < teams; ++k) monitors[k]->write(sums[k]);
  return sums;
}

/// Every robot's kernel (RobotModel::kernel_spec), robot by robot; empty when one has
/// none, `why` then names it.
std::vector<KernelSpec> kernel_specs(const SimulationSetup& s, std::string* why) {
  std::vector<KernelSpec> specs;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const std::optional<KernelSpec> k = s.robots[i].model->kernel_spec();
    if (!k) {
      if (why) *why = "model '" + s.robots[i].model->name() + "' has no fast kernel";
      return {};
    }
    specs.push_back(*k);
  }
  return specs;
}

bool is_point_mass(ModelKind k) { return k == ModelKind::kPointMass2 || k == ModelKind::kPointMass3; }

/// Unicycles and point masses in one team.
bool mixed_team(const std::vector<KernelSpec>& specs) {
  bool uni = false, pm = false;
  for (const KernelSpec& k : specs) {
    uni |= k.kind == ModelKind::kUnicycle;
    pm |= is_point_mass(k.kind);
  }
  return uni && pm;
}

/// The team's one gravity: its point masses' or arms' (supports() refused teams whose
/// robots differ), else 0.
double team_gravity(const std::vector<KernelSpec>& specs) {
  for (const KernelSpec& k : specs)
    if (is_point_mass(k.kind) || k.kind == ModelKind::kTwoLinkArm) return k.gravity;
  return 0.0;
}

}  // namespace

Support FastSimulator::supports(const SimulationSetup& s) {
  if (s.robots.empty() || !s.graph) return no("the setup has no robots or no graph");
  if (s.integrator.kind != IntegratorKind::kRk4)
    return no("integrator other than RK4 (Dormand-Prince runs on the reference Simulator)");
  if (s.plant)
    return no("plant '" + s.plant->name() + "' is stepped in lockstep by the reference Simulator");
  if (s.realism.active()) {
    const std::string why = velocity_path_refusal(s);
    if (!why.empty()) return no(why);
    if (s.controller.mode == ControllerTiming::kSampled)
      return no(
          "sampled controller timing on the velocity path (realism) runs on the reference "
          "Simulator");
    if (!(s.sensing.delta > 0.0))
      return no("delta = 0 on the velocity path (realism) runs on the reference Simulator");
  }
  if (s.bodies.collision == CollisionMode::kContact)
    return no("bodies.collision: contact (contact forces run on the reference Simulator)");
  for (std::size_t i = 0; i < s.robots.size(); ++i)
    if (s.robots[i].law)
      return no("robots[" + std::to_string(i) + "] has its own control law ('" +
                s.robots[i].law->name() + "'), which only the reference engine runs");
  std::string why;
  const std::vector<KernelSpec> specs = kernel_specs(s, &why);
  if (specs.empty()) return no(why);
  const ModelKind first = specs[0].kind;
  const bool mixed = mixed_team(specs);
  const double gravity = team_gravity(specs);  // once: O(n) for the team, not per robot
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const KernelSpec& k = specs[i];
    const std::string robot = "robots[" + std::to_string(i) + "]";
    if (first == ModelKind::kUnderwater || first == ModelKind::kTwoLinkArm) {
      // The regressor kernels: one model for the whole team.
      if (k.kind != first)
        return no("mixed team: " + robot + " is not " +
                  (first == ModelKind::kUnderwater ? "an underwater vehicle" : "a two-link arm"));
      if (k.gravity != specs[0].gravity) return no("two-link arms differ in gravity");
      continue;
    }
    // Unicycles and point masses: one kind, or a mixed team (Remark 3) of unicycles
    // and planar point masses, which FastProblem::kinds describes.
    if (k.kind != ModelKind::kUnicycle && !is_point_mass(k.kind))
      return no("mixed team: " + robot + " is not a " +
                (first == ModelKind::kUnicycle ? "unicycle" : "point mass"));
    if (!is_point_mass(k.kind)) continue;
    if (mixed && k.kind != ModelKind::kPointMass2)
      return no("mixed team: " + robot +
                " is a spatial point mass (a mixed team's point masses are planar)");
    if (k.gravity != gravity || (!mixed && k.kind != first) ||
        (!mixed && s.robots[i].model->num_params() != s.robots[0].model->num_params()))
      return no("point masses differ in dimension, gravity or parameter layout");
  }
  if (mixed) {
    if (s.controller.mode == ControllerTiming::kSampled)
      return no("sampled controller timing with a mixed team runs on the reference Simulator");
    if (s.realism.active())
      return no(
          "realism with a mixed team (the velocity path is for unicycles) runs on the "
          "reference Simulator");
  }
  return {true, ""};
}

FastProblem to_fast_problem(const SimulationSetup& s) {
  s.validate();
  const Support sup = FastSimulator::supports(s);
  require(sup.supported, "FastSimulator: unsupported setup: ", sup.reason);
  FastProblem p;
  const int n = static_cast<int>(s.robots.size());
  const std::vector<KernelSpec> specs = kernel_specs(s, nullptr);
  const bool mixed = mixed_team(specs);
  // A mixed team: the widest layout, the unicycle's (FastProblem::kinds).
  p.model = mixed ? ModelKind::kUnicycle : specs[0].kind;
  if (mixed) {
    for (std::size_t i = 0; i < specs.size(); ++i) {
      p.kinds.push_back(specs[i].kind);
      p.num_params_of.push_back(s.robots[i].model->num_params());
    }
  }
  // The regressor kernels read the true theta; the others their closed-form parameters.
  const bool regressor = p.model == ModelKind::kTwoLinkArm || p.model == ModelKind::kUnderwater;
  p.robots_per_team = n;
  for (const Edge& e : s.graph->edges()) p.edges.push_back({e.i, e.j, e.weight});
  const int ns = num_states(p.model);
  p.num_params = mixed ? 2 : s.robots[0].model->num_params();
  p.initial_state.assign(ns, std::vector<double>(n));
  p.initial_theta_hat.assign(p.num_params, std::vector<double>(n));
  p.gravity = team_gravity(specs);
  if (regressor) p.model_theta.assign(p.num_params, std::vector<double>(n));
  for (int i = 0; i < n; ++i) {
    const RobotSetup& r = s.robots[i];
    const KernelSpec& k = specs[i];
    if (regressor) {
      for (int c = 0; c < p.num_params; ++c) p.model_theta[c][i] = r.model->theta()[c];
    } else if (k.kind == ModelKind::kUnicycle) {
      p.mass.push_back(k.mass);
      p.inertia.push_back(k.inertia);
      p.head_offset.push_back(k.head_offset);
      if (mixed) p.drag.push_back(0.0);
    } else {
      p.mass.push_back(k.mass);
      p.drag.push_back(k.drag);
      if (mixed) {
        p.inertia.push_back(0.0);
        p.head_offset.push_back(0.0);
      }
    }
    p.k_c.push_back(r.gains.k_c);
    p.gamma.push_back(r.gains.gamma);
    // A mixed team's point mass fills the first 4 components and its own parameters.
    for (int c = 0; c < ns; ++c)
      p.initial_state[c][i] = c < r.initial_state.size() ? r.initial_state[c] : 0.0;
    for (int c = 0; c < p.num_params; ++c)
      p.initial_theta_hat[c][i] = c < r.initial_theta_hat.size() ? r.initial_theta_hat[c] : 0.0;
    p.names.push_back(r.name);
  }
  p.delta = s.sensing.delta;
  if (p.delta == 0.0) {  // the ideal bearing (2); validate() refused kRefuse
    p.coincidence_radius = s.sensing.coincidence_radius;
    p.coincidence_merge = s.sensing.coincidence == CoincidencePolicy::kMerge;
  }
  if (s.controller.mode == ControllerTiming::kSampled) p.controller_rate_hz = s.controller.rate_hz;
  p.isolated = s.isolated;
  p.step = s.integrator.step;
  p.duration = s.stop.duration;
  p.output_rate_hz = s.output.rate_hz;
  p.rendezvous_hold_s = s.stop.rendezvous_hold_s ? *s.stop.rendezvous_hold_s : -1.0;
  p.divergence_bound = s.stop.divergence_bound;
  if (s.realism.actuation.command == CommandPath::kVelocity) {
    // Section V (ClosedLoop in src/sim/simulator.cpp): the virtual inertia is the
    // controller's design, by default the nominal robot's.
    const ActuationRealism& a = s.realism.actuation;
    FastVelocityPath& v = p.velocity;
    v.enabled = true;
    v.max_speed = a.max_speed;
    v.max_turn_rate = a.max_turn_rate;
    v.time_constant = a.time_constant;
    for (int i = 0; i < n; ++i) {
      v.virtual_mass.push_back(a.virtual_mass > 0.0 ? a.virtual_mass
                                                    : specs[i].mass / s.realism.plant.mass_scale);
      v.virtual_inertia.push_back(a.virtual_inertia > 0.0 ? a.virtual_inertia : specs[i].inertia);
    }
    const SensingRealism& sr = s.realism.sensing;
    if (sr.active()) {
      v.sensor = true;
      // The reference's sensor period (Run in src/sim/simulator.cpp).
      v.sensing =
          to_fast_sensor(sr, sr.sample_rate_hz > 0.0 ? 1.0 / sr.sample_rate_hz : s.integrator.step);
      v.seed.push_back(s.realism.seed);
    }
  }
  for (const RelocateEvent& e : s.events) {
    FastEvent fe;
    fe.time = e.time;
    fe.robot = e.robot;
    fe.pose.assign(e.pose.data(), e.pose.data() + e.pose.size());
    p.events.push_back(fe);
  }
  return p;
}

FastSensor to_fast_sensor(const SensingRealism& sr, double period) {
  FastSensor f;
  f.period = period;
  f.latency_samples = latency_in_samples(sr.latency_s, period);
  f.noise_std_deg = sr.noise_std_deg;
  f.bias_std_deg = sr.bias_std_deg;
  f.estimated_rate = sr.rate == BearingRateSource::kEstimated;
  f.rate_cutoff_hz = sr.rate_cutoff_hz;
  f.dropout_probability = sr.dropout_probability;
  f.dropout_hold = sr.dropout == DropoutPolicy::kHold;
  f.range = sr.range;
  f.fov_deg = sr.fov_deg;
  return f;
}

FastSimulator::FastSimulator(const SimulationSetup& setup, FastOptions options)
    : problem_(to_fast_problem(setup)), options_(options), setup_(setup) {}

RunSummary FastSimulator::run() const { return run_with_state().summary; }

FastSimulator::Result FastSimulator::run_with_state() const {
  FastEngine engine(problem_, options_);
  Result r;
  r.summary = run_reporting_bodies(engine, std::span<const SimulationSetup>(&setup_, 1)).front();
  for (int i = 0; i < engine.num_robots(); ++i) r.final_state.push_back(engine.state(i));
  return r;
}

RunSummary simulate(const SimulationSetup& setup, FastOptions options, bool* used_fast) {
  if (FastSimulator::supports(setup).supported) {
    if (used_fast) *used_fast = true;
    return FastSimulator(setup, options).run();
  }
  if (used_fast) *used_fast = false;
  SimulationSetup s = setup;
  s.output.record = false;
  return Simulator(std::move(s)).run().summary;
}

std::string batch_mismatch(const FastProblem& batch, const FastProblem& p) {
  if (p.model != batch.model || p.robots_per_team != batch.robots_per_team ||
      p.num_params != batch.num_params || p.kinds != batch.kinds ||
      p.num_params_of != batch.num_params_of)
    return "a setup has another team shape than the first";
  if (p.edges.size() != batch.edges.size()) return "a setup has another graph";
  for (std::size_t e = 0; e < p.edges.size(); ++e)
    if (p.edges[e].i != batch.edges[e].i || p.edges[e].j != batch.edges[e].j ||
        p.edges[e].a_ij != batch.edges[e].a_ij)
      return "a setup has another graph than the first";
  if (p.delta != batch.delta || p.step != batch.step || p.duration != batch.duration ||
      p.output_rate_hz != batch.output_rate_hz || p.rendezvous_hold_s != batch.rendezvous_hold_s ||
      p.divergence_bound != batch.divergence_bound || p.isolated != batch.isolated ||
      p.gravity != batch.gravity || p.coincidence_radius != batch.coincidence_radius ||
      p.coincidence_merge != batch.coincidence_merge || p.controller_rate_hz != batch.controller_rate_hz)
    return "a setup differs from the first in delta, step, duration, output rate, stop "
           "settings, isolated policy, gravity, coincidence policy or controller timing";
  const FastVelocityPath &a = p.velocity, &b = batch.velocity;
  if (a.enabled != b.enabled || a.max_speed != b.max_speed || a.max_turn_rate != b.max_turn_rate ||
      a.time_constant != b.time_constant || a.sensor != b.sensor || !(a.sensing == b.sensing))
    return "a setup differs from the first in its velocity path (actuation or sensing realism)";
  if (p.events.size() != batch.events.size()) return "a setup has other events";
  for (std::size_t e = 0; e < p.events.size(); ++e)
    if (p.events[e].time != batch.events[e].time) return "a setup has other event times than the first";
  return {};
}

void append_team(FastProblem& batch, const FastProblem& team) {
  auto append = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  for (auto [to, from] : {std::pair{&batch.mass, &team.mass},
                          {&batch.inertia, &team.inertia},
                          {&batch.head_offset, &team.head_offset},
                          {&batch.drag, &team.drag},
                          {&batch.k_c, &team.k_c},
                          {&batch.gamma, &team.gamma},
                          {&batch.velocity.virtual_mass, &team.velocity.virtual_mass},
                          {&batch.velocity.virtual_inertia, &team.velocity.virtual_inertia}})
    append(*to, *from);
  for (std::size_t c = 0; c < team.initial_state.size(); ++c)
    append(batch.initial_state[c], team.initial_state[c]);
  for (std::size_t c = 0; c < team.initial_theta_hat.size(); ++c)
    append(batch.initial_theta_hat[c], team.initial_theta_hat[c]);
  for (std::size_t c = 0; c < team.model_theta.size(); ++c)
    append(batch.model_theta[c], team.model_theta[c]);
  append(batch.velocity.seed, team.velocity.seed);
}

namespace {

/// One engine over setups[begin, end) packed as disjoint teams, single-threaded.
std::vector<RunSummary> run_group(std::span<const SimulationSetup> setups, FastOptions options) {
  FastProblem batch = to_fast_problem(setups[0]);
  const int teams = static_cast<int>(setups.size());
  std::vector<FastEvent> events;
  for (int k = 0; k < teams; ++k) {
    FastProblem p = k == 0 ? batch : to_fast_problem(setups[k]);
    const std::string mismatch = batch_mismatch(batch, p);
    require(mismatch.empty(), "run_batch: ", mismatch);
    for (std::size_t e = 0; e < p.events.size(); ++e) {
      FastEvent fe = p.events[e];
      fe.team = k;
      events.push_back(fe);
    }
    if (k != 0) append_team(batch, p);
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const FastEvent& a, const FastEvent& b) { return a.time < b.time; });
  batch.events = events;
  batch.num_teams = teams;
  options.spatial_renumber = 0;  // as each run alone (teams are small)
  options.threads = 1;
  FastEngine engine(std::move(batch), options);
  return run_reporting_bodies(engine, setups);
}

}  // namespace

std::vector<RunSummary> run_batch(std::span<const SimulationSetup> setups, FastOptions options) {
  require(!setups.empty(), "run_batch: no setups");
  require(options.threads >= 1, "run_batch: threads must be >= 1, got ", options.threads);
  // Parallel across runs: contiguous groups of runs, one single-threaded engine per
  // worker, no synchronisation while they run. Each group packs at most 64 runs, so
  // the working set stays in the L2 cache, and there are at least as many groups as
  // threads. Results do not depend on the grouping (teams never interact).
  const std::size_t threads_wanted = static_cast<std::size_t>(options.threads);
  const std::size_t kGroup =
      std::max<std::size_t>(1, std::min<std::size_t>(64, (setups.size() + threads_wanted - 1) /
                                                             threads_wanted));
  const std::size_t groups = (setups.size() + kGroup - 1) / kGroup;
  std::vector<std::vector<RunSummary>> out(groups);
  detail::parallel_for(groups, options.threads, [&](std::size_t g) {
    const std::size_t b = g * kGroup, e = std::min(setups.size(), b + kGroup);
    out[g] = run_group(setups.subspan(b, e - b), options);
  });
  std::vector<RunSummary> all;
  all.reserve(setups.size());
  for (auto& g : out)
    for (auto& r : g) all.push_back(std::move(r));
  return all;
}

}  // namespace rendezvous::fast
