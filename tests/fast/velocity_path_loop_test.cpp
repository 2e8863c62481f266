// The optimised engine on Section V's velocity path (src/fast/velocity_path_loop.hpp)
// against the reference Simulator, the oracle (`--engine reference`): every shipped
// velocity-path scenario (shortened) and one small case per feature, both recorded,
// every summary field and every recorded quantity compared; the batch path; the
// refusals; no allocation in the step loop.
//
// What is bit-identical and what is not: the sensor (tests/fast/velocity_path_sensor_test.cpp),
// the time grid, the clamps and the RK4 combination run the reference's operations; the
// law (21) runs the shared arithmetic of src/fast/law_terms.hpp (another order of the
// same terms) and the headings' sin and cos come from sincos_poly (within 2 ulp of
// libm), so the states differ in the last bits and the differences grow slowly over a
// run. Each case states the tolerance it is held to (relative to max(1, |reference|))
// next to the largest difference measured on this machine (GCC 12, x86-64)
// (docs/simulator.md, "Engines").

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/engine.hpp"

#include "fast/allocation_counter.hpp"  // g_allocations, for the allocation guard below

namespace rendezvous {
namespace {

SimulationSetup scenario(const std::string& name, std::vector<std::string> sets) {
  return load_scenario(RENDEZVOUS_SOURCE_DIR "/scenarios/" + name + ".yaml", sets).setup;
}

/// Largest relative difference |a - r| / max(1, |r|) seen, and where.
struct Worst {
  double value = 0.0;
  std::string where;
  void see(double a, double r, const std::string& what) {
    const double d = std::abs(a - r) / std::max(1.0, std::abs(r));
    if (!(d <= value)) {  // NaN counts as the worst
      value = std::isnan(d) ? INFINITY : d;
      where = what;
    }
  }
  void see(const Eigen::VectorXd& a, const Eigen::VectorXd& r, const std::string& what) {
    ASSERT_EQ(a.size(), r.size()) << what;
    for (Eigen::Index k = 0; k < a.size(); ++k) see(a[k], r[k], what);
  }
  void see(const std::optional<double>& a, const std::optional<double>& r, const std::string& what) {
    ASSERT_EQ(a.has_value(), r.has_value()) << what;
    if (a) see(*a, *r, what);
  }
};

/// Every summary field both engines compute: discrete ones equal, real ones into w.
void compare_summaries(const RunSummary& a, const RunSummary& r, Worst& w) {
  EXPECT_EQ(a.status, r.status);
  EXPECT_EQ(a.message, r.message);
  EXPECT_EQ(a.steps, r.steps);
  EXPECT_EQ(a.edge_switches, r.edge_switches);
  EXPECT_EQ(a.rendezvous_reached, r.rendezvous_reached);
  EXPECT_EQ(a.rendezvous_at_end, r.rendezvous_at_end);
  EXPECT_EQ(a.sensor_samples, r.sensor_samples);
  EXPECT_EQ(a.max_sensing_components, r.max_sensing_components);
  EXPECT_EQ(a.sensing_disconnected, r.sensing_disconnected);
  w.see(a.first_disconnected_time, r.first_disconnected_time, "first_disconnected_time");
  w.see(a.disconnected_duration, r.disconnected_duration, "disconnected_duration");
  EXPECT_EQ(a.collisions, r.collisions);
  EXPECT_EQ(a.collision_pairs.size(), r.collision_pairs.size());
  EXPECT_EQ(a.lyapunov_nonincreasing, r.lyapunov_nonincreasing);
  EXPECT_EQ(a.lyapunov_max_increase, r.lyapunov_max_increase);
  w.see(a.end_time, r.end_time, "end_time");
  w.see(a.rendezvous_time, r.rendezvous_time, "rendezvous_time");
  w.see(a.first_switch_off_time, r.first_switch_off_time, "first_switch_off_time");
  w.see(a.first_collision_time, r.first_collision_time, "first_collision_time");
  ASSERT_EQ(a.events.size(), r.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].lost, r.events[k].lost);
    w.see(a.events[k].regained_time, r.events[k].regained_time, "regained_time");
  }
  w.see(a.final_total_distance, r.final_total_distance, "final_total_distance");
  w.see(a.final_spread, r.final_spread, "final_spread");
  w.see(a.control_effort, r.control_effort, "control_effort");
  w.see(a.contact_time, r.contact_time, "contact_time");
  w.see(a.max_penetration, r.max_penetration, "max_penetration");
  w.see(a.min_clearance, r.min_clearance, "min_clearance");
  ASSERT_EQ(a.peak_speed.size(), r.peak_speed.size());
  ASSERT_EQ(a.peak_input.size(), r.peak_input.size());
  for (std::size_t i = 0; i < r.peak_speed.size(); ++i) {
    w.see(a.peak_speed[i], r.peak_speed[i], "peak_speed");
    w.see(a.peak_linear_speed[i], r.peak_linear_speed[i], "peak_linear_speed");
    w.see(a.peak_angular_speed[i], r.peak_angular_speed[i], "peak_angular_speed");
    w.see(a.max_theta_hat_norm[i], r.max_theta_hat_norm[i], "max_theta_hat_norm");
    w.see(a.peak_input[i], r.peak_input[i], "peak_input");
  }
}

/// Both engines' recorded runs: the summary and every recorded quantity; returns the
/// largest relative difference (each engine named as it should be).
Worst compare_recorded(const SimulationSetup& s) {
  Worst w;
  const RunResult ref = run_simulation(s, {EngineKind::kReference, 1});
  const RunResult opt = run_simulation(s, {EngineKind::kOptimised, 1});
  EXPECT_EQ(opt.engine, "optimised");
  compare_summaries(opt.summary, ref.summary, w);
  EXPECT_EQ(opt.samples.size(), ref.samples.size());
  const std::size_t n = std::min(opt.samples.size(), ref.samples.size());
  for (std::size_t k = 0; k < n; ++k) {
    const TeamSample& a = opt.samples[k];
    const TeamSample& r = ref.samples[k];
    EXPECT_EQ(a.rendezvous, r.rendezvous) << k;
    EXPECT_EQ(a.active_edges, r.active_edges) << k;
    w.see(a.t, r.t, "t");
    w.see(a.total_distance, r.total_distance, "total_distance");
    w.see(a.spread, r.spread, "spread");
    w.see(a.V.total, r.V.total, "V");
    w.see(a.V_dot, r.V_dot, "V_dot");
    w.see(a.min_clearance, r.min_clearance, "min_clearance(t)");
    for (std::size_t i = 0; i < r.robots.size(); ++i) {
      const RobotSample& x = a.robots[i];
      const RobotSample& y = r.robots[i];
      w.see(x.x, y.x, "x");
      w.see(x.q, y.q, "q");
      w.see(x.qd, y.qd, "qd");
      w.see(x.u, y.u, "u");
      w.see(x.tau, y.tau, "tau");
      w.see(x.theta_hat, y.theta_hat, "theta_hat");
      w.see(x.v, y.v, "v");
      w.see(x.omega, y.omega, "omega");
    }
  }
  return w;
}

struct Feature {
  std::string name;
  std::string scenario;
  std::vector<std::string> sets;
  double tolerance;  ///< relative to max(1, |reference|)
};

// The largest difference measured on this machine is in the comment of each case; the
// tolerance is >= 300 times it (1e-10, or 1e-9 where the measured value passes 3e-13).
std::vector<Feature> features() {
  const std::string d6 = "simulation.duration=6";
  return {
      // The shipped velocity-path scenarios, shortened.
      {"experiment1", "experiment1", {"simulation.duration=12"}, 1e-10},             // 1.3e-13
      {"experiment2_relocation", "experiment2", {"simulation.duration=34"}, 1e-10},  // 2.2e-13
      // A relocation while the robots still move (at 28 s they are at rest already).
      {"relocation_while_moving",
       "experiment2",
       {"simulation.duration=10", "events[0].time=3"},
       1e-10},  // 5.4e-14
      {"robustness_noise10_latency02",
       "robustness",
       {"simulation.duration=12", "realism.sensing.noise_std_deg=10", "realism.sensing.latency_s=0.2"},
       1e-10},                                                                       // 9.8e-14
      {"collision_study", "collision_study", {"simulation.duration=12"}, 1e-10},     // 1.3e-13
      {"compare_laws_adaptive", "compare_laws", {"simulation.duration=12"}, 1e-10},  // 8.4e-14
      // One feature each on Experiment 1 (lag 0.1 s, limits 0.22 m/s and 2.84 rad/s,
      // 100 Hz sensor, estimated rate with a 5 Hz cut-off).
      {"lag_zero", "experiment1", {d6, "realism.actuation.time_constant=0"}, 1e-10},        // 2.7e-14
      {"lag_one_second", "experiment1", {d6, "realism.actuation.time_constant=1"}, 1e-10},  // 1.2e-13
      {"no_saturation",
       "experiment1",
       {d6, "realism.actuation.max_speed=50", "realism.actuation.max_turn_rate=50"},
       1e-9},  // 6.9e-13
      {"virtual_inertia",
       "experiment1",
       {d6, "realism.actuation.virtual_mass=2", "realism.actuation.virtual_inertia=0.01"},
       1e-9},  // 2.6e-12
      {"exact_bearings_no_sensor",
       "experiment1",
       {d6, "realism.sensing.rate=exact", "realism.sensing.sample_rate_hz=0"},
       1e-10},                                                                                 // 8.3e-14
      {"exact_rate_sampled", "experiment1", {d6, "realism.sensing.rate=exact"}, 1e-10},        // 2.6e-13
      {"sensor_every_step", "experiment1", {d6, "realism.sensing.sample_rate_hz=0"}, 1e-9},    // 3.5e-13
      {"unfiltered_rate", "experiment1", {d6, "realism.sensing.rate_cutoff_hz=0"}, 1e-10},     // 8.3e-14
      {"latency", "experiment1", {d6, "realism.sensing.latency_s=0.05"}, 1e-10},               // 2.5e-13
      {"noise", "experiment1", {d6, "realism.sensing.noise_std_deg=5"}, 1e-10},                // 3.9e-14
      {"bias", "experiment1", {d6, "realism.sensing.bias_std_deg=3"}, 1e-9},                   // 9.3e-13
      {"dropout_hold", "experiment1", {d6, "realism.sensing.dropout_probability=0.3"}, 1e-9},  // 5.3e-13
      {"dropout_absent",
       "experiment1",
       {d6, "realism.sensing.dropout_probability=0.3", "realism.sensing.dropout=absent"},
       1e-10},                                                             // 2.9e-13
      {"range", "experiment1", {d6, "realism.sensing.range=2.5"}, 1e-10},  // 1.4e-13 (2 components)
      {"field_of_view", "experiment1", {d6, "realism.sensing.fov_deg=120"}, 1e-10},  // 1.9e-15 (3)
      {"zero_force_isolated", "experiment1", {d6, "controller.isolated=zero_force"}, 1e-10},  // 1.3e-13
      {"rendezvous_hold_stop",
       "experiment1",
       {"simulation.duration=30", "simulation.stop_after_rendezvous_s=1"},
       1e-10},  // 1.3e-13
  };
}

class VelocityPathFeature : public ::testing::TestWithParam<Feature> {};

TEST_P(VelocityPathFeature, AgreesWithTheReference) {
  const Feature& f = GetParam();
  const SimulationSetup s = scenario(f.scenario, f.sets);
  ASSERT_EQ(optimised_refusal(s), "");
  const Worst w = compare_recorded(s);
  std::printf("[ measured ] %s: largest relative difference %.3g (%s), tolerance %.0e\n", f.name.c_str(),
              w.value, w.where.c_str(), f.tolerance);
  EXPECT_LE(w.value, f.tolerance) << "at " << w.where;
}

INSTANTIATE_TEST_SUITE_P(VelocityPath, VelocityPathFeature, ::testing::ValuesIn(features()),
                         [](const auto& info) { return info.param.name; });

TEST(VelocityPath, ShippedScenariosSaturateAndTheEngineReportsIt) {
  // The limits are active in Experiment 1 (the law asks far more than 0.22 m/s): the
  // robots reach the limit, and with lag 0 they move with it exactly.
  const SimulationSetup s =
      scenario("experiment1", {"simulation.duration=6", "realism.actuation.time_constant=0"});
  const RunResult opt = run_simulation(s, {EngineKind::kOptimised, 1});
  double vmax = 0.0;
  for (double v : opt.summary.peak_linear_speed) vmax = std::max(vmax, v);
  EXPECT_EQ(vmax, 0.22);
  ASSERT_TRUE(opt.summary.control_effort.has_value());
  EXPECT_GT(*opt.summary.control_effort, 0.0);
  EXPECT_EQ(opt.summary.sensor_samples, 601);  // 100 Hz over 6 s, and t = 0
}

TEST(VelocityPath, BatchAndThreadsGiveEachRunsOwnBits) {
  std::vector<SimulationSetup> setups;
  for (const char* seed : {"seed=1", "seed=2", "seed=3"})
    setups.push_back(
        scenario("robustness", {"simulation.duration=8", seed, "realism.sensing.noise_std_deg=6"}));
  setups.push_back(scenario("robustness", {"simulation.duration=8", "realism.sensing.latency_s=0.1"}));
  setups.push_back(setups[0]);  // the same input twice
  for (SimulationSetup& s : setups) s.output.record = false;
  const std::vector<RunSummary> one = run_simulations(setups, {EngineKind::kOptimised, 1});
  const std::vector<RunSummary> two = run_simulations(setups, {EngineKind::kOptimised, 2});
  for (std::size_t k = 0; k < setups.size(); ++k) {
    const RunSummary alone = run_simulation(setups[k], {EngineKind::kOptimised, 1}).summary;
    for (const RunSummary* b : {&one[k], &two[k]}) {
      EXPECT_EQ(b->final_total_distance, alone.final_total_distance) << k;
      EXPECT_EQ(b->peak_speed, alone.peak_speed) << k;
      EXPECT_EQ(b->end_time, alone.end_time) << k;
      EXPECT_EQ(b->control_effort, alone.control_effort) << k;
      EXPECT_EQ(b->min_clearance, alone.min_clearance) << k;
      EXPECT_EQ(b->contact_time, alone.contact_time) << k;
      EXPECT_EQ(b->steps, alone.steps) << k;
    }
    // The unrecorded batch path (run_reporting_bodies) against the reference: the
    // collision report must see the step on which the rendezvous hold is met.
    const RunSummary ref = run_simulation(setups[k], {EngineKind::kReference, 1}).summary;
    Worst w;
    compare_summaries(one[k], ref, w);
    EXPECT_LE(w.value, 1e-10) << k << " at " << w.where;
    // The recorded run's summary is the unrecorded one's.
    SimulationSetup rec = setups[k];
    rec.output.record = true;
    const RunSummary recorded = run_simulation(rec, {EngineKind::kOptimised, 1}).summary;
    EXPECT_EQ(recorded.final_total_distance, alone.final_total_distance) << k;
    EXPECT_EQ(recorded.contact_time, alone.contact_time) << k;
  }
  EXPECT_EQ(one[4].final_total_distance, one[0].final_total_distance);
  // The runs differ from each other (a seed or a setting that did nothing would not).
  EXPECT_NE(one[0].final_total_distance, one[1].final_total_distance);
  EXPECT_NE(one[0].final_total_distance, one[3].final_total_distance);
}

TEST(VelocityPath, RefusesWhatItDoesNotRunByName) {
  struct Refusal {
    std::vector<std::string> sets;
    std::string says;
  };
  const std::vector<Refusal> refusals = {
      {{"realism.actuation.command=force"}, "realism on the force path"},
      {{"realism.actuation.max_force=1"}, "max_force / max_torque"},
      {{"realism.plant.mass_scale=1.2"}, "realism.plant"},
      {{"realism.theta_projection.lower=[0.5, 0.01]", "realism.theta_projection.upper=[5, 1]"},
       "realism.theta_projection"},
      {{"safety.filter=cbf"}, "safety filter"},
      {{"bodies.collision=contact"}, "bodies.collision: contact"},
      {{"controller.timing=sampled"}, "sampled controller timing"},
  };
  for (const Refusal& r : refusals) {
    std::vector<std::string> sets = {"simulation.duration=1"};
    sets.insert(sets.end(), r.sets.begin(), r.sets.end());
    const SimulationSetup s = scenario("experiment1", sets);
    const std::string why = optimised_refusal(s);
    EXPECT_NE(why.find(r.says), std::string::npos) << r.sets.front() << ": '" << why << "'";
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
    try {
      run_simulation(s, {EngineKind::kOptimised, 1});
      ADD_FAILURE() << "expected InvalidArgument for " << r.sets.front();
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(std::string(e.what()), "engine optimised: " + why);
    }
    const RunResult a = run_simulation(s, {EngineKind::kAuto, 1});
    EXPECT_EQ(a.engine, "reference");
    EXPECT_EQ(a.engine_note, "reference engine: " + why);
  }
}

TEST(VelocityPath, StepLoopDoesNotAllocate) {
  const SimulationSetup s =
      scenario("experiment2",
               {"simulation.duration=40", "realism.sensing.noise_std_deg=4",
                "realism.sensing.latency_s=0.05", "realism.sensing.dropout_probability=0.1"});
  fast::FastEngine engine(fast::to_fast_problem(s));
  ASSERT_TRUE(engine.velocity_path());
  engine.advance(1.0);
  const long before = g_allocations.load();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  engine.advance(27.0);  // up to the event
  EXPECT_EQ(g_allocations.load() - before, 0);
  engine.advance(29.0);  // the relocation at 28 s (its outcome slot is reserved)
  EXPECT_EQ(g_allocations.load() - before, 0);
}

/// Every real component of two summaries bit for bit (the fields a kernel feeds).
void expect_same_summary(const RunSummary& a, const RunSummary& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.end_time, b.end_time);
  EXPECT_EQ(a.rendezvous_time, b.rendezvous_time);
  EXPECT_EQ(a.edge_switches, b.edge_switches);
  EXPECT_EQ(a.final_total_distance, b.final_total_distance);
  EXPECT_EQ(a.final_spread, b.final_spread);
  EXPECT_EQ(a.control_effort, b.control_effort);
  EXPECT_EQ(a.peak_speed, b.peak_speed);
  EXPECT_EQ(a.peak_linear_speed, b.peak_linear_speed);
  EXPECT_EQ(a.peak_angular_speed, b.peak_angular_speed);
  EXPECT_EQ(a.max_theta_hat_norm, b.max_theta_hat_norm);
  EXPECT_EQ(a.min_clearance, b.min_clearance);
  EXPECT_EQ(a.contact_time, b.contact_time);
  EXPECT_EQ(a.collisions, b.collisions);
}

TEST(VelocityPath, EveryBuildGivesTheSameBits) {
  // The velocity-path kernels' builds (velocity_path_kernel.hpp: baseline, x86-64-v3
  // and AVX-512F, where present) on the sampled sensor (experiment1) and on exact
  // bearings (its sensing switched off, where the sums skip a team whose edges are all
  // inactive after the rendezvous), one team (8 robot slots: one vector of 8 or two of
  // 4) and two teams (12 slots: the AVX-512 build ends with a vector of 4).
  for (const bool exact : {false, true}) {
    std::vector<SimulationSetup> both;
    for (const char* seed : {"seed=1", "seed=2"}) {
      SimulationSetup s = scenario("experiment1", {"simulation.duration=30", seed});
      if (exact) s.realism.sensing = SensingRealism{};
      s.output.record = false;
      both.push_back(s);
    }
    const SimulationSetup& a = both[0];
    SCOPED_TRACE(exact ? "exact bearings" : "sampled sensor");
    fast::FastOptions base;
    base.lane_isa = 0;
    const fast::FastSimulator::Result one0 = fast::FastSimulator(a, base).run_with_state();
    ASSERT_TRUE(one0.summary.rendezvous_reached);
    const std::vector<RunSummary> two0 = fast::run_batch(both, base);
    ASSERT_NE(two0[0].final_total_distance, two0[1].final_total_distance);
    int builds = 0;
    for (const int isa : {1, 2}) {
      fast::FastOptions o;
      o.lane_isa = isa;
      try {
        fast::FastSimulator(a, o).run();
      } catch (const InvalidArgument&) {
        continue;  // not on this processor, not built, or excluded by RENDEZVOUS_MAX_ISA
      }
      ++builds;
      SCOPED_TRACE("lane_isa " + std::to_string(isa));
      const fast::FastSimulator::Result one = fast::FastSimulator(a, o).run_with_state();
      ASSERT_EQ(one.final_state.size(), one0.final_state.size());
      for (std::size_t i = 0; i < one.final_state.size(); ++i)
        for (std::size_t c = 0; c < one.final_state[i].size(); ++c)
          EXPECT_EQ(std::memcmp(&one.final_state[i][c], &one0.final_state[i][c], sizeof(double)), 0)
              << "robot " << i << " x[" << c << "]";
      expect_same_summary(one.summary, one0.summary);
      const std::vector<RunSummary> two = fast::run_batch(both, o);
      for (std::size_t k = 0; k < 2; ++k) expect_same_summary(two[k], two0[k]);
    }
    if (builds == 0) GTEST_SKIP() << "this processor or this build has neither AVX2+FMA nor AVX-512F";
  }
}

}  // namespace
}  // namespace rendezvous
