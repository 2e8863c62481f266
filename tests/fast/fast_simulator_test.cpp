#include "rendezvous/fast/fast_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/spatial.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/collision_monitor.hpp"
#include "rendezvous/sim/engine.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous::fast {
namespace {

// Agreement tolerance between the fast engine and the reference Simulator. The two
// differ only in the last bits (their own sin/cos, the order of a few sums), so the
// closed loop stays within ~1e-14 over 60 s; 1e-9 leaves room for other compilers.
constexpr double kTol = 1e-9;

SimulationSetup shipped(const std::string& name, double duration) {
  Scenario sc = load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/" + name + ".yaml",
                              {"simulation.duration=" + std::to_string(duration)});
  sc.setup.output.record = false;
  return sc.setup;
}

void expect_agree(const RunSummary& fast, const RunSummary& ref) {
  EXPECT_EQ(fast.status, ref.status);
  EXPECT_EQ(fast.steps, ref.steps);
  EXPECT_NEAR(fast.end_time, ref.end_time, 1e-12);
  EXPECT_EQ(fast.rendezvous_reached, ref.rendezvous_reached);
  EXPECT_EQ(fast.rendezvous_at_end, ref.rendezvous_at_end);
  ASSERT_EQ(fast.rendezvous_time.has_value(), ref.rendezvous_time.has_value());
  if (ref.rendezvous_time) EXPECT_NEAR(*fast.rendezvous_time, *ref.rendezvous_time, 1e-12);
  EXPECT_EQ(fast.edge_switches, ref.edge_switches);
  ASSERT_EQ(fast.first_switch_off_time.has_value(), ref.first_switch_off_time.has_value());
  EXPECT_NEAR(fast.final_spread, ref.final_spread, kTol);
  EXPECT_NEAR(fast.final_total_distance, ref.final_total_distance, kTol);
  ASSERT_EQ(fast.peak_speed.size(), ref.peak_speed.size());
  for (std::size_t i = 0; i < ref.peak_speed.size(); ++i) {
    EXPECT_NEAR(fast.peak_speed[i], ref.peak_speed[i], kTol) << "robot " << i;
    EXPECT_NEAR(fast.max_theta_hat_norm[i], ref.max_theta_hat_norm[i], kTol) << "robot " << i;
  }
  ASSERT_EQ(fast.peak_linear_speed.size(), ref.peak_linear_speed.size());
  ASSERT_EQ(fast.peak_angular_speed.size(), ref.peak_angular_speed.size());
  for (std::size_t i = 0; i < ref.peak_linear_speed.size(); ++i) {
    EXPECT_NEAR(fast.peak_linear_speed[i], ref.peak_linear_speed[i], kTol) << "robot " << i;
    EXPECT_NEAR(fast.peak_angular_speed[i], ref.peak_angular_speed[i], kTol) << "robot " << i;
  }
  // The control effort: tau differs from the reference's as the states do, and the
  // times (t + h against t_b + k h) in the last bits.
  ASSERT_TRUE(ref.control_effort.has_value());
  ASSERT_TRUE(fast.control_effort.has_value());
  EXPECT_NEAR(*fast.control_effort, *ref.control_effort, kTol * std::max(1.0, *ref.control_effort));
  ASSERT_EQ(fast.events.size(), ref.events.size());
  for (std::size_t k = 0; k < ref.events.size(); ++k) {
    EXPECT_EQ(fast.events[k].lost, ref.events[k].lost);
    ASSERT_EQ(fast.events[k].regained_time.has_value(), ref.events[k].regained_time.has_value());
    if (ref.events[k].regained_time)
      EXPECT_NEAR(*fast.events[k].regained_time, *ref.events[k].regained_time, 1e-12);
  }
}

TEST(FastSimulator, AgreesWithReferenceOnShippedExperiment1) {
  // scenarios/experiment1_ideal.yaml: 6 Burgers, k_c = 5, gamma = 0.5, a_ij = 1, delta = 0.6,
  // RK4 at 1 kHz, run for 60 s.
  const SimulationSetup s = shipped("experiment1_ideal", 60.0);
  ASSERT_TRUE(FastSimulator::supports(s).supported) << FastSimulator::supports(s).reason;
  const RunSummary ref = Simulator(s).run().summary;
  const RunSummary fast = FastSimulator(s).run();
  ASSERT_EQ(ref.status, RunStatus::kOk);
  EXPECT_TRUE(ref.rendezvous_reached);
  expect_agree(fast, ref);
}

TEST(FastSimulator, AgreesWithReferenceOnShippedExperiment2WithRelocation) {
  const SimulationSetup s = shipped("experiment2_ideal", 40.0);
  ASSERT_EQ(s.events.size(), 1u);
  const RunSummary ref = Simulator(s).run().summary;
  const RunSummary fast = FastSimulator(s).run();
  ASSERT_EQ(ref.events.size(), 1u);
  expect_agree(fast, ref);
}

TEST(FastSimulator, AgreesWithReferenceOnPointMassesAndRendezvousStop) {
  SimulationSetup s = testing::point_masses(12, 3, 0.3, 20.0);
  s.stop.rendezvous_hold_s = 1.0;
  s.isolated = IsolatedPolicy::kZeroForce;
  s.output.record = false;
  const RunSummary ref = Simulator(s).run().summary;
  const RunSummary fast = FastSimulator(s).run();
  EXPECT_LT(ref.end_time, 20.0);
  expect_agree(fast, ref);
}

TEST(FastSimulator, SampledControlAndMergingGiveTheSameBitsOnTwoThreadsAndAgreeWithTheReference) {
  // 256 point masses on a ring: two threads split the team (cross edges between their
  // blocks), under the zero-order hold at 200 Hz and under delta = 0 with merging.
  for (int variant = 0; variant < 2; ++variant) {
    SCOPED_TRACE(variant == 0 ? "sampled" : "merge");
    SimulationSetup s = testing::point_masses(256, 5, 0.3, 3.0);
    s.output.record = false;
    if (variant == 0) {
      s.controller.mode = ControllerTiming::kSampled;
      s.controller.rate_hz = 200.0;
    } else {
      s.sensing.delta = 0.0;
      s.sensing.coincidence = CoincidencePolicy::kMerge;
      s.sensing.coincidence_radius = 0.05;
    }
    ASSERT_TRUE(FastSimulator::supports(s).supported) << FastSimulator::supports(s).reason;
    FastOptions two;
    two.threads = 2;
    const RunSummary a = FastSimulator(s).run();
    const RunSummary b = FastSimulator(s, two).run();
    EXPECT_EQ(a.final_total_distance, b.final_total_distance);
    EXPECT_EQ(a.peak_speed, b.peak_speed);
    EXPECT_EQ(a.max_theta_hat_norm, b.max_theta_hat_norm);
    EXPECT_EQ(a.edge_switches, b.edge_switches);
    EXPECT_EQ(a.control_effort, b.control_effort);  // summed in the setup's order either way
    expect_agree(a, Simulator(s).run().summary);
    if (variant == 1) EXPECT_GT(a.edge_switches, 0);
  }
}

TEST(FastSimulator, ReportsDivergenceLikeTheReference) {
  SimulationSetup s = testing::experiment1(5, 10.0);
  s.stop.divergence_bound = 2.0;  // the robots start up to 2.5 m out: trips quickly
  s.output.record = false;
  const RunSummary ref = Simulator(s).run().summary;
  const RunSummary fast = FastSimulator(s).run();
  ASSERT_EQ(ref.status, RunStatus::kDiverged);
  EXPECT_EQ(fast.status, RunStatus::kDiverged);
  EXPECT_EQ(fast.failed_robot, ref.failed_robot);
  EXPECT_EQ(fast.message, ref.message);
  expect_agree(fast, ref);
}

TEST(FastSimulator, ValuesThatOverflowDuringTheRunEndItAsDivergedLikeTheReference) {
  for (const auto& [name, yaml] : testing::overflowing_scenarios()) {
    SCOPED_TRACE(name);
    SimulationSetup s = parse_scenario_text(yaml).setup;
    s.output.record = false;
    if (!FastSimulator::supports(s).supported) continue;  // realism: reference only
    RunSummary fast;
    ASSERT_NO_THROW(fast = FastSimulator(s).run());
    EXPECT_EQ(fast.status, RunStatus::kDiverged) << fast.message;
    EXPECT_EQ(fast.status, Simulator(s).run().summary.status);
    std::vector<SimulationSetup> batch = {s, s};
    const std::vector<RunSummary> both = run_batch(batch);
    EXPECT_EQ(both[0].status, RunStatus::kDiverged);
    EXPECT_EQ(both[1].status, RunStatus::kDiverged);
  }
}

TEST(FastSimulator, RefusesUnsupportedSetupsAndSimulateFallsBack) {
  SimulationSetup s = testing::experiment1(2, 2.0);
  s.output.record = false;
  s.integrator.kind = IntegratorKind::kDormandPrince54;
  const Support sup = FastSimulator::supports(s);
  EXPECT_FALSE(sup.supported);
  EXPECT_NE(sup.reason.find("Dormand-Prince"), std::string::npos) << sup.reason;
  try {
    FastSimulator f(s);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported setup: integrator other than RK4"),
              std::string::npos)
        << e.what();
  }
  bool used_fast = true;
  const RunSummary r = simulate(s, {}, &used_fast);
  EXPECT_FALSE(used_fast);
  EXPECT_EQ(r.steps, Simulator(s).run().summary.steps);
  s.integrator.kind = IntegratorKind::kRk4;
  simulate(s, {}, &used_fast);
  EXPECT_TRUE(used_fast);
}

TEST(FastSimulator, BatchIsBitIdenticalToSingleRuns) {
  std::vector<SimulationSetup> setups;
  for (int k = 0; k < 7; ++k) {
    SimulationSetup s = testing::experiment1(10 + k, 8.0);
    s.output.record = false;
    setups.push_back(s);
  }
  FastOptions o;
  o.threads = 2;
  const std::vector<RunSummary> batch = run_batch(setups, o);
  ASSERT_EQ(batch.size(), setups.size());
  for (std::size_t k = 0; k < setups.size(); ++k) {
    const RunSummary one = FastSimulator(setups[k]).run();
    EXPECT_EQ(batch[k].steps, one.steps);
    EXPECT_EQ(batch[k].rendezvous_time, one.rendezvous_time);
    EXPECT_EQ(batch[k].final_spread, one.final_spread);  // bit for bit
    EXPECT_EQ(batch[k].peak_speed, one.peak_speed);
    EXPECT_EQ(batch[k].max_theta_hat_norm, one.max_theta_hat_norm);
    EXPECT_EQ(batch[k].edge_switches, one.edge_switches);
    EXPECT_EQ(batch[k].control_effort, one.control_effort);
  }
}

/// setup on the optimised engine with the lane kernel (lanes = 1, when the team fits it)
/// or the general kernels (0), unrecorded.
RunSummary on_kernel(const SimulationSetup& s, int lanes) {
  FastOptions o;
  o.lane_kernel = lanes;
  return FastSimulator(s, o).run();
}

// The continuous force law's control effort (docs/simulator.md, "Agreement"): the
// reference's right-endpoint sum of sum_i |tau_i|^2 over its tracked times, which the
// engine takes from the law of each step's stage 0 and one evaluation where no step
// follows (an event's boundary, the end). Against the reference to kTol relative on
// every model and both kernels, and bit for bit between the lane kernel and the general
// kernels (the same law terms, the same sums in the same order).
TEST(FastSimulator, ControlEffortOfTheContinuousLawAgreesWithTheReferenceOnBothKernels) {
  struct Case {
    std::string what;
    SimulationSetup setup;
    bool lanes;  // the team fits the lane kernel
  };
  std::vector<Case> cases;
  auto scenario = [](const std::string& name, const std::vector<std::string>& sets) {
    Scenario sc =
        load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/" + name + ".yaml", sets);
    sc.setup.output.record = false;
    return sc.setup;
  };
  // Output samples at 300 Hz: steps clipped to boundaries between the 1 kHz grid points.
  cases.push_back(
      {"unicycles, output boundaries off the step grid",
       scenario("experiment1_ideal", {"simulation.duration=6", "simulation.output_rate_hz=300"}), true});
  {
    SimulationSetup s = scenario("experiment2_ideal", {});
    s.stop.duration = 4.0;
    s.events.at(0).time = 2.0;  // a boundary where the state changes: its law is evaluated alone
    cases.push_back({"unicycles, a relocation event at 2 s", s, true});
  }
  cases.push_back(
      {"3-D point masses under gravity", scenario("multirotor3d", {"simulation.duration=4"}), true});
  {
    SimulationSetup s = testing::point_masses(6, 3, 0.3, 20.0);
    s.stop.rendezvous_hold_s = 0.5;
    s.output.record = false;
    cases.push_back({"planar point masses, stopped by the rendezvous hold", s, true});
  }
  {
    // Robot 1 flies out at 1.5 m/s from x = 1.8 m and passes the bound of 2 after ~0.15 s.
    SimulationSetup s = parse_scenario_text(R"(
name: flies_out
robots:
  - {model: {type: point_mass, dim: 2, mass: 1.0}, initial_state: [0.0, 0.0, 0.0, 0.0]}
  - {model: {type: point_mass, dim: 2, mass: 1.0}, initial_state: [1.8, 0.0, 1.5, 0.0]}
  - {model: {type: point_mass, dim: 2, mass: 1.0}, initial_state: [0.0, 1.0, 0.0, 0.0]}
graph: {type: edges, edges: [[0, 1], [1, 2], [0, 2]]}
controller: {k_c: 1, gamma: 0.5}
sensing: {delta: 0.1}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 5, output_rate_hz: 10, divergence_bound: 2.0}
)")
                            .setup;
    s.output.record = false;
    cases.push_back({"planar point masses, stopped as diverged", s, true});
  }
  cases.push_back({"two-link arms", scenario("arms", {"simulation.duration=1"}), false});
  cases.push_back({"underwater vehicles", scenario("underwater", {"simulation.duration=3"}), false});
  cases.push_back({"mixed team", scenario("heterogeneous", {"simulation.duration=4"}), false});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    ASSERT_TRUE(FastSimulator::supports(c.setup).supported) << FastSimulator::supports(c.setup).reason;
    const RunSummary ref = Simulator(c.setup).run().summary;
    ASSERT_TRUE(ref.control_effort.has_value());
    EXPECT_GT(*ref.control_effort, 0.0);
    if (c.what.find("diverged") != std::string::npos) {
      EXPECT_EQ(ref.status, RunStatus::kDiverged) << ref.message;
      EXPECT_GT(ref.end_time, 0.05);
    }
    if (c.what.find("hold") != std::string::npos) {
      EXPECT_EQ(ref.status, RunStatus::kOk);
      EXPECT_LT(ref.end_time, c.setup.stop.duration);
    }
    const RunSummary general = on_kernel(c.setup, 0);
    expect_agree(general, ref);
    if (!c.lanes) continue;
    const RunSummary lanes = on_kernel(c.setup, 1);
    expect_agree(lanes, ref);
    EXPECT_EQ(lanes.control_effort, general.control_effort);
  }
}

/// The collision report of docs/bodies.md, bit for bit.
void expect_same_report(const RunSummary& a, const RunSummary& b, const std::string& what) {
  EXPECT_EQ(a.collisions, b.collisions) << what;
  EXPECT_EQ(a.first_collision_time, b.first_collision_time) << what;
  EXPECT_EQ(a.contact_time, b.contact_time) << what;
  EXPECT_EQ(a.max_penetration, b.max_penetration) << what;
  EXPECT_EQ(a.min_clearance, b.min_clearance) << what;
  EXPECT_EQ(a.min_clearance_time, b.min_clearance_time) << what;
  EXPECT_EQ(a.min_clearance_pair, b.min_clearance_pair) << what;
  ASSERT_EQ(a.collision_pairs.size(), b.collision_pairs.size()) << what;
  for (std::size_t p = 0; p < a.collision_pairs.size(); ++p) {
    const CollisionPair &x = a.collision_pairs[p], &y = b.collision_pairs[p];
    EXPECT_EQ(x.a, y.a) << what;
    EXPECT_EQ(x.b, y.b) << what;
    EXPECT_EQ(x.onsets, y.onsets) << what;
    EXPECT_EQ(x.first_time, y.first_time) << what;
    EXPECT_EQ(x.contact_time, y.contact_time) << what << " pair " << p;
    EXPECT_EQ(x.max_penetration, y.max_penetration) << what;
  }
}

std::vector<SimulationSetup> experiment1_ideal_seeds(int count, double duration) {
  std::vector<SimulationSetup> setups;
  for (int seed = 1; seed <= count; ++seed) {
    Scenario sc = load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/experiment1_ideal.yaml",
                                {"simulation.duration=" + std::to_string(duration),
                                 "seed=" + std::to_string(seed)});
    sc.setup.output.record = false;
    setups.push_back(sc.setup);
  }
  return setups;
}

// The batch path (run_reporting_bodies: bursts of steps whose inner steps' centres the
// kernel logs, short cuts for a team at rest or apart from all others) gives the collision
// report of the one-run recorded path, which shows the monitor every step's state, and
// agrees with the reference. Experiment 1's robots collide and then rest in contact
// (contact time of seconds), so all three ways of reporting a step are taken.
TEST(FastSimulator, BatchCollisionReportIsTheRecordedRunsAndAgreesWithTheReference) {
  const std::vector<SimulationSetup> setups = experiment1_ideal_seeds(4, 40.0);
  FastOptions two;
  two.threads = 2;
  const std::vector<RunSummary> one_thread = run_batch(setups);
  const std::vector<RunSummary> two_threads = run_batch(setups, two);
  long collisions = 0;
  double longest_contact = 0.0;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    SimulationSetup rec = setups[k];
    rec.output.record = true;
    const RunSummary recorded = run_simulation(rec, {EngineKind::kOptimised, 1}).summary;
    const std::string what = "run " + std::to_string(k);
    expect_same_report(one_thread[k], recorded, what + " (batch, 1 thread, against recorded)");
    expect_same_report(two_threads[k], recorded, what + " (batch, 2 threads, against recorded)");
    expect_same_report(FastSimulator(setups[k]).run(), recorded, what + " (FastSimulator)");
    const RunSummary ref = run_simulation(setups[k], {EngineKind::kReference, 1}).summary;
    EXPECT_EQ(one_thread[k].collisions, ref.collisions) << what;
    ASSERT_EQ(one_thread[k].collision_pairs.size(), ref.collision_pairs.size()) << what;
    for (std::size_t p = 0; p < ref.collision_pairs.size(); ++p)
      EXPECT_EQ(one_thread[k].collision_pairs[p].onsets, ref.collision_pairs[p].onsets) << what;
    EXPECT_NEAR(one_thread[k].contact_time, ref.contact_time, 1e-9) << what;
    ASSERT_TRUE(ref.min_clearance.has_value());
    EXPECT_NEAR(one_thread[k].min_clearance.value(), *ref.min_clearance, kTol) << what;
    collisions += ref.collisions;
    longest_contact = std::max(longest_contact, ref.contact_time);
  }
  EXPECT_GT(collisions, 0);
  EXPECT_GT(longest_contact, 20.0);  // a team resting in contact for most of the run
}

// FastEngine::watch_centres: the lane kernel's bursts log each inner step's centres
// when the step moved them. Those logs, and "kept" for the other inner steps, are what
// an engine stepped one step at a time shows after each step; the run itself is
// unchanged, and the bursts go on while the teams move, up to the cap of 64 steps (an
// output rate of 1 Hz, so that bursts reach it), and end with the step clipped to an
// output time. The robots are renumbered in the
// engine (spatial_renumber), so the logs' lanes are not in the setup's order.
TEST(FastSimulator, WatchedBurstsLogTheCentresOfEveryInnerStepAndKeepTheBits) {
  const std::vector<SimulationSetup> setups = experiment1_ideal_seeds(2, 40.0);
  FastProblem p = to_fast_problem(setups[0]);
  append_team(p, to_fast_problem(setups[1]));
  p.num_teams = 2;
  p.output_rate_hz = 1.0;
  const int slice = CollisionMonitor(setups[0]).centre_slice();
  ASSERT_GE(slice, 0);
  const int n = p.robots_per_team, teams = 2;
  {
    std::vector<double> xs(p.initial_state[0].begin(), p.initial_state[0].begin() + n),
        ys(p.initial_state[1].begin(), p.initial_state[1].begin() + n);
    const std::vector<int> order = morton_order(xs, ys);
    bool identity = true;
    for (int r = 0; r < n; ++r) identity = identity && order[r] == r;
    ASSERT_FALSE(identity) << "team 0's robots keep their order in the engine";
  }
  FastOptions renumbered;
  renumbered.spatial_renumber = 1;
  FastEngine plain(p, renumbered), watched(p, renumbered), single(p, renumbered);
  plain.run();
  watched.watch_centres(slice, 2);
  long passes = 0, inner = 0, moved = 0, kept = 0, longest = 0, joined = 0;
  std::vector<double> logged(2 * n), now(2 * n), before(2 * teams * n);
  for (int k = 0; k < teams; ++k) single.team_components(k, slice, 2, before.data() + 2 * k * n);
  for (bool more = true; more;) {
    const double t0 = watched.time();
    more = watched.advance_pass();
    if (watched.time() == t0) break;
    ++passes;
    const std::span<const double> times = watched.inner_step_times();
    inner += static_cast<long>(times.size());
    longest = std::max(longest, static_cast<long>(times.size()));
    ASSERT_LE(times.size(), 63u);
    for (std::size_t s = 0; s < times.size(); ++s) {
      // The single-stepped engine takes exactly that step.
      single.advance(std::nextafter(single.time(), std::numeric_limits<double>::infinity()));
      ASSERT_EQ(single.time(), times[s]);
      for (int k = 0; k < teams; ++k) {
        if (!watched.team_running(k)) continue;  // (a team stops only after a burst's last step)
        single.team_components(k, slice, 2, now.data());
        double* last = before.data() + 2 * k * n;
        if (watched.inner_steps_moved(k) >> s & 1) {
          watched.inner_centres(k, s, logged.data());
          ++moved;
          EXPECT_EQ(std::memcmp(logged.data(), now.data(), sizeof(double) * now.size()), 0)
              << "team " << k << " at t = " << times[s];
        } else {
          ++kept;
          if (kept < 10) EXPECT_THROW(watched.inner_centres(k, s, logged.data()), InvalidArgument);
          EXPECT_EQ(std::memcmp(last, now.data(), sizeof(double) * now.size()), 0)
              << "team " << k << " at t = " << times[s];
        }
        std::copy(now.begin(), now.end(), last);
      }
    }
    single.advance(watched.time());  // the burst's last step
    ASSERT_EQ(single.time(), watched.time());
    // A burst whose last step is the one clipped to an output time (1 Hz: the whole
    // seconds) after full steps.
    if (!times.empty() && watched.time() == std::round(watched.time())) ++joined;
    for (int k = 0; k < teams; ++k) single.team_components(k, slice, 2, before.data() + 2 * k * n);
  }
  EXPECT_GT(inner, passes) << passes;  // most steps ran inside bursts
  EXPECT_EQ(longest, 63);              // bursts reached the cap
  EXPECT_GT(moved, 1000) << kept;      // among them steps that moved the teams
  EXPECT_GT(kept, 1000) << moved;      // and steps of teams at rest
  EXPECT_GT(joined, 20) << passes;     // the clipped step ends a burst
  for (int k = 0; k < teams; ++k)
    for (const FastEngine* e : {&watched, &single}) {
      const RunSummary a = plain.summaries()[k], b = e->summaries()[k];
      EXPECT_EQ(a.steps, b.steps);
      EXPECT_EQ(a.final_spread, b.final_spread);
      EXPECT_EQ(a.peak_speed, b.peak_speed);
      EXPECT_EQ(a.max_theta_hat_norm, b.max_theta_hat_norm);
      EXPECT_EQ(a.control_effort, b.control_effort);
      EXPECT_EQ(a.end_time, b.end_time);
    }
}

}  // namespace
}  // namespace rendezvous::fast
