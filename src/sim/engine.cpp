#include "rendezvous/sim/engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <optional>

#include "rendezvous/error.hpp"
#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/sim/collision_monitor.hpp"
#include "rendezvous/sim/lyapunov_trend.hpp"
#include "rendezvous/sim/reference_recorder.hpp"
#include "rendezvous/sim/team_lyapunov.hpp"
#include "parallel_for.hpp"

namespace rendezvous {

const char* to_string(EngineKind kind) {
  switch (kind) {
    case EngineKind::kAuto: return "auto";
    case EngineKind::kOptimised: return "optimised";
    case EngineKind::kReference: return "reference";
  }
  return "?";
}

EngineKind engine_kind_from_string(std::string_view name) {
  for (EngineKind k : {EngineKind::kAuto, EngineKind::kOptimised, EngineKind::kReference})
    if (name == to_string(k)) return k;
  throw InvalidArgument("engine: expected auto, optimised or reference, got '" +
                        std::string(name.substr(0, 40)) + "'");
}

std::string optimised_refusal(const SimulationSetup& setup) {
  const fast::Support s = fast::FastSimulator::supports(setup);
  return s.supported ? std::string() : s.reason;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RunResult run_reference(const SimulationSetup& setup, const Simulator::Progress& progress,
                        const Simulator::SampleObserver& on_sample, std::string note) {
  RunResult r = Simulator(setup).run(progress, on_sample);
  r.engine = to_string(EngineKind::kReference);
  r.engine_note = std::move(note);
  return r;
}

/// The optimised engine with recording: one step at a time, and the reference's own
/// recording code (ReferenceRecorder) reads the engine's state: a TeamSample at every
/// output time (the engine clips its steps to the output grid exactly as the
/// reference does) and at the end. After every step, the check of V of (7)
/// (LyapunovTrend, as the reference's), with V from TeamLyapunov (the reference's bits,
/// without its per-robot sensing). The engine decides a state's edge modes at the start
/// of the next step, so the check of the state at t runs one step later, on a copy of
/// it, only when every edge is active (else it only breaks the chain of compared steps).
RunResult run_optimised_recorded(const SimulationSetup& setup, const fast::FastOptions& options,
                                 const Simulator::Progress& progress,
                                 const Simulator::SampleObserver& on_sample) {
  const auto wall0 = std::chrono::steady_clock::now();
  // The recorder, the collision report (docs/bodies.md, step by step) and V of (7) (where
  // the reference checks it, LyapunovTrend::applies) read only the setup: with threads
  // they are built on a second thread beside the engine.
  std::optional<ReferenceRecorder> recorder_slot;
  std::optional<CollisionMonitor> bodies_slot;
  std::optional<TeamLyapunov> team_v;
  auto build_observers = [&] {
    recorder_slot.emplace(setup, options.threads);
    bodies_slot.emplace(setup);
    if (LyapunovTrend::applies(setup)) team_v.emplace(setup, options.threads);
  };
  std::future<void> observers;
  if (options.threads > 1) observers = std::async(std::launch::async, build_observers);
  fast::FastEngine engine(fast::to_fast_problem(setup), options);
  if (options.threads > 1) observers.get();
  else build_observers();
  ReferenceRecorder& recorder = *recorder_slot;
  CollisionMonitor& bodies = *bodies_slot;
  const long num_edges = setup.graph->num_edges();
  RunResult r;
  RunSummary lyapunov;  // only its Lyapunov fields are used
  Eigen::VectorXd y(recorder.state_size()), y_prev(recorder.state_size());
  // Velocity path: the command state and measurements the law ran with.
  const std::size_t nr = setup.robots.size();
  std::vector<double> eta(2 * nr), u(2 * nr), g(4 * static_cast<std::size_t>(num_edges)), gd(g.size());
  auto push_sample = [&](TeamSample&& sample) {
    r.samples.push_back(std::move(sample));
    if (on_sample) on_sample(r.samples.back());
  };
  auto take_sample = [&](double t) {
    if (engine.velocity_path()) {
      engine.team_inputs(0, eta.data(), u.data(), g.data(), gd.data());
      recorder.set_velocity_inputs(eta, u, g, gd);
    }
    push_sample(recorder.sample(t, y));
  };
  const int slice = bodies.centre_slice();
  std::vector<double> centres(setup.robots.size() * static_cast<std::size_t>(bodies.dim()));
  // Sampled controller timing: the reference's ticks (step boundaries at k / rate_hz),
  // where the recorder evaluates and holds the input it records.
  const bool sampled = setup.controller.mode == ControllerTiming::kSampled;
  const double tick_period = sampled ? 1.0 / setup.controller.rate_hz : 0.0;
  long next_tick = 1;
  // delta = 0 with merging: the recorder latches merges from every step's state.
  const bool merge =
      setup.sensing.delta == 0.0 && setup.sensing.coincidence == CoincidencePolicy::kMerge;
  // delta = 0 with stopping: the reference stops at a coincidence before that
  // boundary's events and tick, so no input is held then. At an event's boundary the
  // engine has checked the state before the event and stopped; elsewhere it notices
  // the coincidence only as its next step begins, so the recorder checks the step's
  // state (with delta = 0 an edge is off exactly when it is shorter than the radius).
  const bool stop_at_coincidence =
      setup.sensing.delta == 0.0 && setup.sensing.coincidence == CoincidencePolicy::kStop;
  engine.team_state(0, y.data());
  if (sampled) recorder.hold_inputs(y);
  take_sample(0.0);
  bodies.observe(0.0, y);
  LyapunovTrend trend;
  auto check = [&](const Eigen::VectorXd& state, bool all_edges_active) {
    if (team_v && all_edges_active)
      trend.observe(team_v->value({state.data(), static_cast<std::size_t>(state.size())}).total,
                    lyapunov);
    else trend.restart();
  };
  auto check_prev = [&] { check(y_prev, engine.active_edges(0) == num_edges); };

  const double T = setup.stop.duration;
  const double out_period = 1.0 / setup.output.rate_hz;
  long next_out = 1;
  std::size_t next_event = 0;  // the engine applied the events at t = 0 when built
  while (next_event < setup.events.size() && setup.events[next_event].time <= 0.0) ++next_event;
  double progress_next = 0.0;
  bool after_event = false;  // the last step ended at an event
  for (bool running = true; running;) {
    const double t0 = engine.time();
    y_prev.swap(y);  // the state at t0
    running = engine.advance(std::nextafter(t0, std::numeric_limits<double>::infinity()));
    const double t = engine.time();
    bool event_now = false;
    while (next_event < setup.events.size() && setup.events[next_event].time <= t) {
      event_now = true;
      ++next_event;
    }
    const bool ended = !running && t >= T && t != t0;
    // The state at t0: after an event the reference starts the check afresh one step
    // later, so it is skipped; when the step ended at an event or at the end, the
    // engine has decided newer modes since, so the reference's own decide them.
    if (after_event) trend.restart();
    else if (event_now || ended) check(y_prev, recorder.all_edges_active(y_prev));
    else check_prev();
    after_event = event_now;
    engine.team_state(0, y.data());
    if (t == t0) break;  // stopped before stepping (rendezvous hold)
    if (!running && engine.summaries().front().status == RunStatus::kDiverged) break;
    if (merge) recorder.observe_modes(y);
    if (engine.team_running(0) || t >= T) {
      if (slice >= 0) {  // the centres alone, from the engine's arrays (no per-robot copies)
        engine.team_components(0, slice, bodies.dim(), centres.data());
        bodies.observe_centres(t, centres);
      } else {
        bodies.observe(t, y);
      }
    }
    if (sampled && t >= static_cast<double>(next_tick) * tick_period - 1e-12) {
      const bool stops_here =
          stop_at_coincidence &&
          (event_now ? !running && engine.summaries().front().status == RunStatus::kCoincidence
                     : !recorder.all_edges_active(y));
      if (!stops_here) recorder.hold_inputs(y);
      while (static_cast<double>(next_tick) * tick_period <= t + 1e-12) ++next_tick;
    }
    if (t >= static_cast<double>(next_out) * out_period - 1e-12) {
      take_sample(t);
      while (static_cast<double>(next_out) * out_period <= t + 1e-12) ++next_out;
    }
    if (ended && !event_now) {  // the end: the engine decided the final modes (measure at T)
      y_prev = y;
      check_prev();
    }
    if (progress && t >= progress_next) {
      progress(t, T);
      progress_next = t + T / 100.0;
    }
  }
  r.summary = engine.summaries().front();
  bodies.write(r.summary);
  if (r.samples.back().t < r.summary.end_time) {
    engine.team_state(0, y.data());
    take_sample(r.summary.end_time);
  }
  r.summary.lyapunov_nonincreasing = lyapunov.lyapunov_nonincreasing;
  r.summary.lyapunov_max_increase = lyapunov.lyapunov_max_increase;
  if (progress) progress(r.summary.end_time, T);
  r.summary.wall_time_s = seconds_since(wall0);
  return r;
}

}  // namespace

RunResult run_simulation(const SimulationSetup& setup, const EngineOptions& options,
                         const Simulator::Progress& progress) {
  require(options.threads >= 1, "engine: threads must be >= 1, got ", options.threads);
  setup.validate();
  if (options.kind == EngineKind::kReference)
    return run_reference(setup, progress, options.on_sample, {});
  const std::string refusal = optimised_refusal(setup);
  if (!refusal.empty()) {
    require(options.kind != EngineKind::kOptimised, "engine optimised: ", refusal);
    return run_reference(setup, progress, options.on_sample, "reference engine: " + refusal);
  }
  fast::FastOptions fo;
  fo.threads = options.threads;
  RunResult r;
  if (setup.output.record) {
    r = run_optimised_recorded(setup, fo, progress, options.on_sample);
  } else {
    r.summary = fast::FastSimulator(setup, fo).run();
    if (progress) progress(r.summary.end_time, setup.stop.duration);
  }
  r.engine = to_string(EngineKind::kOptimised);
  return r;
}

std::vector<RunSummary> run_simulations(std::span<const SimulationSetup> setups,
                                        const EngineOptions& options, std::string* engine_note) {
  require(options.threads >= 1, "engine: threads must be >= 1, got ", options.threads);
  for (const SimulationSetup& s : setups) s.validate();
  // Which runs go to the optimised engine, and in which batch: a batch holds runs of one
  // team shape (fast::batch_mismatch), tried in order of first appearance.
  std::vector<int> batch_of(setups.size(), -1);
  std::vector<std::vector<std::size_t>> batches;
  std::vector<fast::FastProblem> firsts;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    if (options.kind == EngineKind::kReference) break;
    const std::string refusal = optimised_refusal(setups[k]);
    if (!refusal.empty()) {
      // "run k" (the setup's index) only where there are several: a sweep runs a chunk
      // one setup at a time and names the runs itself.
      require(options.kind != EngineKind::kOptimised, "engine optimised: ",
              setups.size() > 1 ? "run " + std::to_string(k) + ": " : std::string(), refusal);
      if (engine_note && engine_note->empty()) *engine_note = "reference engine: " + refusal;
      continue;
    }
    fast::FastProblem p = fast::to_fast_problem(setups[k]);
    std::size_t b = 0;
    while (b < firsts.size() && !fast::batch_mismatch(firsts[b], p).empty()) ++b;
    if (b == firsts.size()) {
      firsts.push_back(std::move(p));
      batches.emplace_back();
    }
    batches[b].push_back(k);
    batch_of[k] = static_cast<int>(b);
  }
  std::vector<RunSummary> out(setups.size());
  fast::FastOptions fo;
  fo.threads = options.threads;
  for (const std::vector<std::size_t>& b : batches) {
    std::vector<SimulationSetup> group;
    group.reserve(b.size());
    for (std::size_t k : b) group.push_back(setups[k]);
    std::vector<RunSummary> sums = fast::run_batch(group, fo);
    for (std::size_t m = 0; m < b.size(); ++m) out[b[m]] = std::move(sums[m]);
  }
  // The rest on the reference, run by run, spread over the threads (each run's result
  // is its own: no dependence on the thread count).
  std::vector<std::size_t> rest;
  for (std::size_t k = 0; k < setups.size(); ++k)
    if (batch_of[k] < 0) rest.push_back(k);
  detail::parallel_for(rest.size(), options.threads, [&](std::size_t m) {
    SimulationSetup copy = setups[rest[m]];
    copy.output.record = false;
    out[rest[m]] = Simulator(std::move(copy)).run().summary;
  });
  return out;
}

}  // namespace rendezvous
