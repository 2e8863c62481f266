// rendezvous::run_simulation / run_simulations (include/rendezvous/sim/engine.hpp):
// every shipped scenario under --engine auto against --engine reference, the
// fallback note, and the batch path against single runs.

#include "rendezvous/sim/engine.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/io/scenario.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous {
namespace {

// Agreement of the optimised engine's recording with the reference's
// (docs/simulator.md, "Engines"). Both record through the same code
// (ReferenceRecorder), so a recorded quantity differs only as much as the states
// do: the engine's law does the same arithmetic in another order (src/fast/law_terms.hpp),
// which leaves the states within ~1e-14 of the reference's over 60 s
// (tests/fast/fast_simulator_test.cpp). Every real-valued quantity is held to
// kRel relative to max(1, |reference|): 1e-9 leaves five decades for other compilers
// and for the amplification of the law near delta (terms in 1/|q_i - q_j|).
// The flag (23) and the active edges compare equal: they would differ only if a
// distance sat within ~1e-14 of delta at a sample.
constexpr double kRel = 1e-9;
// scenarios/arms.yaml: delta = 0.02 rad and bodies in contact for 29 s; once the arms
// have met, their edges chatter about |q_i - q_j| = delta (355 switches in 30 s), and the
// law's terms in 1/|q_i - q_j| amplify the engines' last-bit differences: measured up to
// 3.5e-7 relative (tau, u) at 10 s, the same steps, switches and flags. Both engines
// agree to 1e-12 step by step before that (tests/fast/theta_model_kernels_test.cpp).
constexpr double kRelChattering = 1e-6;
double g_rel = kRel;  // the tolerance in force: AutoAgreesWithReference sets it per scenario
// Times: the optimised engine adds the step to the time (t + h), the reference counts
// steps from the last boundary (t_b + k h); between boundaries the two differ in the
// last bits (output samples and events sit on boundaries, where both are exact).
constexpr double kTime = 1e-12;

void near_time(const std::optional<double>& a, const std::optional<double>& ref,
               const std::string& what) {
  ASSERT_EQ(a.has_value(), ref.has_value()) << what;
  if (a) EXPECT_NEAR(*a, *ref, kTime) << what;
}

void near(double a, double ref, const std::string& what) {
  EXPECT_LE(std::abs(a - ref), g_rel * std::max(1.0, std::abs(ref)))
      << what << ": " << a << " vs " << ref;
}

void near(const Eigen::VectorXd& a, const Eigen::VectorXd& ref, const std::string& what) {
  ASSERT_EQ(a.size(), ref.size()) << what;
  for (Eigen::Index k = 0; k < a.size(); ++k) near(a[k], ref[k], what + "[" + std::to_string(k) + "]");
}

void near(const std::optional<double>& a, const std::optional<double>& ref, const std::string& what) {
  ASSERT_EQ(a.has_value(), ref.has_value()) << what;
  if (a) near(*a, *ref, what);
}

/// The summary of one engine against the reference's, field by field.
void expect_summary_near(const RunSummary& a, const RunSummary& r) {
  EXPECT_EQ(a.status, r.status);
  EXPECT_EQ(a.message, r.message);
  EXPECT_NEAR(a.end_time, r.end_time, kTime);
  EXPECT_EQ(a.steps, r.steps);
  EXPECT_EQ(a.rendezvous_reached, r.rendezvous_reached);
  near_time(a.rendezvous_time, r.rendezvous_time, "rendezvous_time");
  EXPECT_EQ(a.rendezvous_at_end, r.rendezvous_at_end);
  EXPECT_EQ(a.edge_switches, r.edge_switches);
  near_time(a.first_switch_off_time, r.first_switch_off_time, "first_switch_off_time");
  ASSERT_EQ(a.events.size(), r.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].lost, r.events[k].lost);
    near_time(a.events[k].regained_time, r.events[k].regained_time, "regained_time");
  }
  near(a.final_total_distance, r.final_total_distance, "final_total_distance");
  near(a.final_spread, r.final_spread, "final_spread");
  ASSERT_EQ(a.peak_speed.size(), r.peak_speed.size());
  for (std::size_t i = 0; i < a.peak_speed.size(); ++i) {
    near(a.peak_speed[i], r.peak_speed[i], "peak_speed");
    near(a.max_theta_hat_norm[i], r.max_theta_hat_norm[i], "max_theta_hat_norm");
    near(a.peak_linear_speed[i], r.peak_linear_speed[i], "peak_linear_speed");
    near(a.peak_angular_speed[i], r.peak_angular_speed[i], "peak_angular_speed");
  }
  // The control effort (the integral of sum_i |tau_i|^2, the reference's right-endpoint
  // rule): every engine and path reports it (null only for a kinematic law, which the
  // optimised engine refuses), from tau that differs from the reference's as the states do.
  near(a.control_effort, r.control_effort, "control_effort");
  EXPECT_EQ(a.lyapunov_nonincreasing, r.lyapunov_nonincreasing);
  // V's largest rise over steps without a switch: rounding noise of V (its sum of
  // terms), so held to kRel of V(0) rather than of itself.
  EXPECT_LE(std::abs(a.lyapunov_max_increase - r.lyapunov_max_increase), 1e-9);
}

void expect_samples_near(const RunResult& a, const RunResult& r) {
  ASSERT_EQ(a.samples.size(), r.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const TeamSample& s = a.samples[k];
    const TeamSample& q = r.samples[k];
    const std::string at = "sample " + std::to_string(k) + " t=" + std::to_string(q.t) + " ";
    ASSERT_NEAR(s.t, q.t, kTime) << at;
    EXPECT_EQ(s.rendezvous, q.rendezvous) << at;
    EXPECT_EQ(s.active_edges, q.active_edges) << at;
    near(s.total_distance, q.total_distance, at + "total_distance");
    near(s.spread, q.spread, at + "spread");
    near(s.V.total, q.V.total, at + "V");
    near(s.V.distance, q.V.distance, at + "V.distance");
    near(s.V.kinetic, q.V.kinetic, at + "V.kinetic");
    near(s.V.estimation, q.V.estimation, at + "V.estimation");
    near(s.V_dot, q.V_dot, at + "V_dot");
    ASSERT_EQ(s.robots.size(), q.robots.size());
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const RobotSample& x = s.robots[i];
      const RobotSample& y = q.robots[i];
      const std::string who = at + "robot " + std::to_string(i) + " ";
      near(x.q, y.q, who + "q");
      near(x.qd, y.qd, who + "qd");
      near(x.x, y.x, who + "x");
      near(x.tau, y.tau, who + "tau");
      near(x.u, y.u, who + "u");
      near(x.theta_hat, y.theta_hat, who + "theta_hat");
      near(x.speed, y.speed, who + "speed");
      near(x.heading, y.heading, who + "heading");
      near(x.v, y.v, who + "v");
      near(x.omega, y.omega, who + "omega");
    }
  }
}

/// Bit for bit (the same code ran).
void expect_identical(const RunResult& a, const RunResult& r) {
  ASSERT_EQ(a.samples.size(), r.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].t, r.samples[k].t);
    EXPECT_EQ(a.samples[k].V.total, r.samples[k].V.total);
    EXPECT_EQ(a.samples[k].V_dot, r.samples[k].V_dot);
    for (std::size_t i = 0; i < a.samples[k].robots.size(); ++i) {
      EXPECT_EQ(a.samples[k].robots[i].x, r.samples[k].robots[i].x);
      EXPECT_EQ(a.samples[k].robots[i].u, r.samples[k].robots[i].u);
    }
  }
  EXPECT_EQ(a.summary.final_total_distance, r.summary.final_total_distance);
  EXPECT_EQ(a.summary.peak_speed, r.summary.peak_speed);
  EXPECT_EQ(a.summary.lyapunov_max_increase, r.summary.lyapunov_max_increase);
}

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(RENDEZVOUS_SOURCE_DIR "/scenarios"))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

class ShippedScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenario, AutoAgreesWithReference) {
  // The scenarios that fall back run the same code twice: a shorter run is enough.
  const std::string path = RENDEZVOUS_SOURCE_DIR "/scenarios/" + GetParam() + ".yaml";
  // Scenarios with events keep their length (Experiment 2's relocation is at 28 s); the
  // others stop once the team has met and settled (or, for the fallbacks, after 3 s).
  Scenario sc = load_scenario(path);
  const bool optimised = optimised_refusal(sc.setup).empty();
  if (!optimised && sc.setup.events.empty()) sc = load_scenario(path, {"simulation.duration=3"});
  else if (sc.setup.events.empty()) sc = load_scenario(path, {"simulation.duration=10"});
  const RunResult ref = run_simulation(sc.setup, {EngineKind::kReference, 1});
  const RunResult aut = run_simulation(sc.setup, {EngineKind::kAuto, 1});
  g_rel = GetParam() == "arms" ? kRelChattering : kRel;
  EXPECT_EQ(ref.engine, "reference");
  EXPECT_TRUE(ref.engine_note.empty());
  ASSERT_FALSE(ref.samples.empty());
  if (optimised) {
    EXPECT_EQ(aut.engine, "optimised");
    EXPECT_TRUE(aut.engine_note.empty());
    expect_summary_near(aut.summary, ref.summary);
    expect_samples_near(aut, ref);
  } else {
    EXPECT_EQ(aut.engine, "reference");
    EXPECT_EQ(aut.engine_note, "reference engine: " + optimised_refusal(sc.setup));
    expect_identical(aut, ref);
  }
}

TEST_P(ShippedScenario, EverySampleIsTheModelsViewOfItsRecordedState) {
  // Bit for bit, on both engines: q, qd and tau of a row are the model's of its x
  // and u, and the distance columns are those of the rows' q (the recorder reuses
  // the kinematics the law computed; a stale one would show here).
  const std::string path = RENDEZVOUS_SOURCE_DIR "/scenarios/" + GetParam() + ".yaml";
  Scenario sc = load_scenario(path);
  if (sc.setup.events.empty()) sc = load_scenario(path, {"simulation.duration=2"});
  const RealismSettings& re = sc.setup.realism;
  const bool velocity = re.actuation.command == CommandPath::kVelocity;
  const bool offsets = !velocity && (re.plant.linear_offset != 0.0 || re.plant.angular_offset != 0.0);
  for (const EngineKind kind : {EngineKind::kReference, EngineKind::kAuto}) {
    const RunResult r = run_simulation(sc.setup, {kind, 1});
    ASSERT_FALSE(r.samples.empty());
    for (const TeamSample& s : r.samples) {
      ASSERT_EQ(s.robots.size(), sc.setup.robots.size());
      for (std::size_t i = 0; i < s.robots.size(); ++i) {
        const RobotSample& rs = s.robots[i];
        const RobotModel& m = *sc.setup.robots[i].model;
        ASSERT_EQ(rs.q, m.q(rs.x)) << r.engine << " t=" << s.t << " robot " << i;
        if (!offsets) {
          ASSERT_EQ(rs.qd, m.qd(rs.x)) << r.engine << " t=" << s.t << " robot " << i;
        }
        ASSERT_EQ(rs.speed, rs.qd.norm());
        if (rs.u.size() > 0) {
          ASSERT_EQ(rs.tau, m.force_from_input(rs.x, rs.u))
              << r.engine << " t=" << s.t << " robot " << i;
        }
      }
      double total = 0.0, weighted = 0.0;
      for (const Edge& e : sc.setup.graph->edges()) {
        total += (s.robots[e.j].q - s.robots[e.i].q).norm();
        weighted += e.weight * (s.robots[e.i].q - s.robots[e.j].q).norm();
      }
      ASSERT_EQ(s.total_distance, total) << r.engine << " t=" << s.t;
      ASSERT_EQ(s.V.distance, weighted) << r.engine << " t=" << s.t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Engine, ShippedScenario, ::testing::ValuesIn(shipped_scenarios()),
                         [](const auto& info) { return info.param; });

Scenario experiment1(const std::vector<std::string>& sets = {}) {
  std::vector<std::string> all = {"simulation.duration=6"};
  all.insert(all.end(), sets.begin(), sets.end());
  return load_scenario(RENDEZVOUS_SOURCE_DIR "/scenarios/experiment1_ideal.yaml", all);
}

TEST(RunSimulation, OptimisedRefusesWhatItCannotRun) {
  const Scenario sc = experiment1({"integrator.type=dopri5"});
  const std::string why = optimised_refusal(sc.setup);
  ASSERT_FALSE(why.empty());
  EXPECT_NE(why.find("RK4"), std::string::npos) << why;
  try {
    run_simulation(sc.setup, {EngineKind::kOptimised, 1});
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "engine optimised: " + why);
  }
  const RunResult r = run_simulation(sc.setup, {EngineKind::kAuto, 1});
  EXPECT_EQ(r.engine, "reference");
  EXPECT_EQ(r.engine_note, "reference engine: " + why);
}

TEST(RunSimulation, SummaryWithoutRecordingMatchesRecordedRun) {
  // The record = false path (sweeps) gives the recorded run's summary except the
  // Lyapunov check, which is part of recording.
  Scenario sc = experiment1();
  const RunResult rec = run_simulation(sc.setup, {EngineKind::kOptimised, 1});
  sc.setup.output.record = false;
  const RunResult bare = run_simulation(sc.setup, {EngineKind::kOptimised, 1});
  EXPECT_TRUE(bare.samples.empty());
  EXPECT_EQ(bare.summary.final_total_distance, rec.summary.final_total_distance);
  EXPECT_EQ(bare.summary.peak_speed, rec.summary.peak_speed);
  EXPECT_EQ(bare.summary.end_time, rec.summary.end_time);
  EXPECT_EQ(bare.summary.edge_switches, rec.summary.edge_switches);
}

// A recorded optimised run of a team of 4096 point masses (TeamLyapunov's and the
// recorder's threaded size) on two threads: the engine's stages, the V check, the set-up
// beside the engine and each sample's closest pair and spread on the second thread give
// the one-thread bits (also run under ThreadSanitizer: threads.sim_engine_test).
TEST(RunSimulation, RecordedLargeTeamOnTwoThreadsHasTheOneThreadBits) {
  const SimulationSetup s = testing::point_masses(4096, 11, 0.01, 0.02);
  const RunResult one = run_simulation(s, {EngineKind::kOptimised, 1});
  const RunResult two = run_simulation(s, {EngineKind::kOptimised, 2});
  ASSERT_FALSE(one.samples.empty());
  expect_identical(two, one);
  for (std::size_t k = 0; k < one.samples.size(); ++k) {
    EXPECT_EQ(two.samples[k].spread, one.samples[k].spread) << k;
    EXPECT_EQ(two.samples[k].min_clearance, one.samples[k].min_clearance) << k;
    EXPECT_EQ(two.samples[k].V.distance, one.samples[k].V.distance) << k;
  }
  EXPECT_EQ(two.summary.lyapunov_nonincreasing, one.summary.lyapunov_nonincreasing);
  EXPECT_EQ(two.summary.min_clearance, one.summary.min_clearance);
}

TEST(RunSimulation, EngineNamesParse) {
  for (EngineKind k : {EngineKind::kAuto, EngineKind::kOptimised, EngineKind::kReference})
    EXPECT_EQ(engine_kind_from_string(to_string(k)), k);
  try {
    engine_kind_from_string("fast");
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "engine: expected auto, optimised or reference, got 'fast'");
  }
}

TEST(RunSimulations, BatchesMatchSingleRunsForAnyThreadCount) {
  // Two team shapes (another delta), a run the optimised engine refuses
  // (Dormand-Prince), and seeds that vary the initial poses.
  std::vector<SimulationSetup> setups;
  for (const char* seed : {"seed=1", "seed=2", "seed=3"}) setups.push_back(experiment1({seed}).setup);
  setups.push_back(experiment1({"sensing.delta=0.5"}).setup);
  setups.push_back(experiment1({"integrator.type=dopri5"}).setup);
  setups.push_back(experiment1({"seed=4"}).setup);
  std::string note;
  const std::vector<RunSummary> one = run_simulations(setups, {EngineKind::kAuto, 1}, &note);
  EXPECT_EQ(note, "reference engine: " + optimised_refusal(setups[4]));
  const std::vector<RunSummary> two = run_simulations(setups, {EngineKind::kAuto, 2});
  ASSERT_EQ(one.size(), setups.size());
  for (std::size_t k = 0; k < setups.size(); ++k) {
    SimulationSetup s = setups[k];
    s.output.record = false;
    const RunSummary alone = run_simulation(s, {EngineKind::kAuto, 1}).summary;
    EXPECT_EQ(one[k].final_total_distance, alone.final_total_distance) << k;
    EXPECT_EQ(one[k].peak_speed, alone.peak_speed) << k;
    EXPECT_EQ(one[k].end_time, alone.end_time) << k;
    EXPECT_EQ(two[k].final_total_distance, alone.final_total_distance) << k;
    EXPECT_EQ(two[k].peak_speed, alone.peak_speed) << k;
  }
  EXPECT_THROW(run_simulations(setups, {EngineKind::kOptimised, 1}), InvalidArgument);
}

/// The control effort (the integral of sum_i |tau_i|^2): present in both, within kRel;
/// sampled: also a sampled law's peak_input (per robot, component-wise max |u| held;
/// the continuous law tracks none). The held u is the law's output at a tick, which the
/// engines compute in different orders.
void expect_input_summary_near(const RunSummary& a, const RunSummary& r, const std::string& what,
                               bool sampled) {
  ASSERT_TRUE(r.control_effort.has_value()) << what;
  ASSERT_TRUE(a.control_effort.has_value()) << what;
  near(*a.control_effort, *r.control_effort, what + " control_effort");
  if (!sampled) return;
  ASSERT_EQ(a.peak_input.size(), r.peak_input.size()) << what;
  for (std::size_t i = 0; i < r.peak_input.size(); ++i) {
    ASSERT_GT(r.peak_input[i].size(), 0) << what;
    near(a.peak_input[i], r.peak_input[i], what + " peak_input");
  }
}

/// The optimised engine against the reference on a setup it runs: recorded (every
/// sample and the summary, to the tolerances above) and through the batch path of
/// sweeps (two copies in one batch: the summary without the Lyapunov fields).
/// Each path also reports the control effort (and, sampled, peak_input) as above.
void expect_optimised_agrees(const Scenario& sc, bool sampled = false) {
  ASSERT_EQ(optimised_refusal(sc.setup), "");
  const RunResult ref = run_simulation(sc.setup, {EngineKind::kReference, 1});
  const RunResult opt = run_simulation(sc.setup, {EngineKind::kOptimised, 1});
  expect_summary_near(opt.summary, ref.summary);
  expect_samples_near(opt, ref);
  expect_input_summary_near(opt.summary, ref.summary, "recorded", sampled);
  SimulationSetup bare = sc.setup;
  bare.output.record = false;
  expect_input_summary_near(run_simulation(bare, {EngineKind::kOptimised, 1}).summary, ref.summary,
                            "unrecorded", sampled);
  const std::vector<SimulationSetup> two = {bare, bare};
  for (const RunSummary& b : run_simulations(two, {EngineKind::kOptimised, 1})) {
    EXPECT_EQ(b.status, ref.summary.status);
    EXPECT_EQ(b.message, ref.summary.message);
    EXPECT_EQ(b.steps, ref.summary.steps);
    EXPECT_EQ(b.edge_switches, ref.summary.edge_switches);
    EXPECT_NEAR(b.end_time, ref.summary.end_time, kTime);
    near(b.final_total_distance, ref.summary.final_total_distance, "batch final_total_distance");
    expect_input_summary_near(b, ref.summary, "batch", sampled);
  }
}

TEST(RunSimulation, SampledControllerTimingAgreesWithReference) {
  // controller.timing: sampled (zero-order hold): ticks at 100 Hz (on the output grid)
  // and at 300 and 500 Hz (between steps: the steps are clipped to them), for unicycles,
  // unicycles with a relocation event, and 3-D point masses under gravity. (Not the
  // zero-force policy on unicycles: there the engines part already with the continuous
  // law, a sliding mode at delta that amplifies the last bits.)
  for (const char* rate : {"100", "300", "500"}) {
    SCOPED_TRACE(rate);
    expect_optimised_agrees(experiment1({"controller.timing=sampled",
                                         std::string("controller.rate_hz=") + rate}),
                            true);
  }
  expect_optimised_agrees(load_scenario(RENDEZVOUS_SOURCE_DIR "/scenarios/experiment2_ideal.yaml",
                                        {"simulation.duration=30", "controller.timing=sampled",
                                         "controller.rate_hz=100"}),
                          true);
  expect_optimised_agrees(load_scenario(RENDEZVOUS_SOURCE_DIR "/scenarios/multirotor3d.yaml",
                                        {"simulation.duration=5", "controller.timing=sampled",
                                         "controller.rate_hz=40"}),
                          true);
}

TEST(RunSimulation, SampledControllerTimingAgreesWithReferenceOnRegressorModels) {
  // The two-link arm's and the underwater vehicle's kernels hold tau and theta_hat'
  // between ticks (fast_kernels_impl.hpp, hold_terms): 1 s at 100 Hz (the arms before
  // they meet and chatter about delta), to the tolerances above, and the hold changes
  // the run (a kernel that ignored it would run the continuous law).
  for (const std::string name : {"arms", "underwater"}) {
    SCOPED_TRACE(name);
    const std::string path = RENDEZVOUS_SOURCE_DIR "/scenarios/" + name + ".yaml";
    const Scenario sampled = load_scenario(path, {"simulation.duration=1", "controller.timing=sampled",
                                                  "controller.rate_hz=100"});
    expect_optimised_agrees(sampled);
    const RunResult held = run_simulation(sampled.setup, {EngineKind::kOptimised, 1});
    const RunResult cont = run_simulation(load_scenario(path, {"simulation.duration=1"}).setup,
                                          {EngineKind::kOptimised, 1});
    EXPECT_GT(std::abs(held.summary.final_total_distance - cont.summary.final_total_distance), 1e-7);
  }
}

TEST(RunSimulation, SampledControllerHoldsTheLawBetweenTicks) {
  // The hold matters: at 100 Hz the run is not the continuous one (so the agreement
  // above is not that of two continuous runs), and the recorded u is constant between
  // ticks: with samples at 200 Hz, those at 2m / 200 and (2m + 1) / 200 s share a tick.
  const Scenario sc = experiment1(
      {"controller.timing=sampled", "controller.rate_hz=100", "simulation.output_rate_hz=200"});
  const RunResult held = run_simulation(sc.setup);
  const RunResult cont = run_simulation(experiment1().setup);
  EXPECT_EQ(held.engine, "optimised");
  EXPECT_GT(std::abs(held.summary.final_total_distance - cont.summary.final_total_distance), 1e-6);
  int same = 0;
  for (std::size_t k = 0; k + 1 < held.samples.size(); k += 2) {
    EXPECT_EQ(held.samples[k].robots[0].u, held.samples[k + 1].robots[0].u) << held.samples[k].t;
    EXPECT_NE(held.samples[k + 1].robots[0].u, held.samples[k + 2].robots[0].u) << held.samples[k].t;
    ++same;
  }
  EXPECT_GT(same, 500);
  // Too slow a hold destabilises Experiment 1 (the law at 50 Hz diverges within 1 s):
  // both engines stop at the same step, naming the same robot.
  const Scenario slow = experiment1({"controller.timing=sampled", "controller.rate_hz=50"});
  const RunResult ref = run_simulation(slow.setup, {EngineKind::kReference, 1});
  const RunResult opt = run_simulation(slow.setup, {EngineKind::kOptimised, 1});
  ASSERT_EQ(ref.summary.status, RunStatus::kDiverged);
  EXPECT_EQ(opt.summary.status, RunStatus::kDiverged);
  EXPECT_EQ(opt.summary.message, ref.summary.message);
  EXPECT_EQ(opt.summary.steps, ref.summary.steps);
  EXPECT_EQ(opt.summary.failed_robot, ref.summary.failed_robot);
}

TEST(RunSimulation, IdealBearingCoincidencePoliciesAgreeWithReference) {
  // delta = 0: sensing.coincidence stop (the run ends when two neighbours meet, status
  // coincidence) and merge (their edge is latched off; the team ends merged).
  const Scenario stop =
      experiment1({"sensing.delta=0", "sensing.coincidence=stop", "sensing.coincidence_radius=0.05"});
  const RunResult r = run_simulation(stop.setup, {EngineKind::kReference, 1});
  ASSERT_EQ(r.summary.status, RunStatus::kCoincidence) << r.summary.message;
  expect_optimised_agrees(stop);
  const Scenario merge =
      experiment1({"sensing.delta=0", "sensing.coincidence=merge", "sensing.coincidence_radius=0.05"});
  const RunResult m = run_simulation(merge.setup, {EngineKind::kReference, 1});
  ASSERT_EQ(m.summary.status, RunStatus::kOk);
  ASSERT_TRUE(m.summary.rendezvous_reached);
  expect_optimised_agrees(merge);
  // Robots that start coincident: stop at t = 0, merged at t = 0.
  for (const char* policy : {"stop", "merge"}) {
    SCOPED_TRACE(policy);
    expect_optimised_agrees(experiment1({"sensing.delta=0", std::string("sensing.coincidence=") + policy,
                                         "sensing.coincidence_radius=3"}));
  }
}

TEST(RunSimulation, MixedTeamCoincidencePoliciesAgreeWithReference) {
  // A mixed team (heterogeneous.yaml: unicycles and point masses) with delta = 0: the
  // policies act in the edge pass, which every kind shares, so stop and merge run on
  // the optimised engine and agree as for one model.
  const std::string path = RENDEZVOUS_SOURCE_DIR "/scenarios/heterogeneous.yaml";
  for (const std::string policy : {"stop", "merge"}) {
    SCOPED_TRACE(policy);
    const Scenario sc =
        load_scenario(path, {"simulation.duration=10", "sensing.delta=0",
                             "sensing.coincidence=" + policy, "sensing.coincidence_radius=0.3"});
    const RunResult ref = run_simulation(sc.setup, {EngineKind::kReference, 1});
    if (policy == "stop") EXPECT_EQ(ref.summary.status, RunStatus::kCoincidence) << ref.summary.message;
    else EXPECT_TRUE(ref.summary.rendezvous_reached);
    expect_optimised_agrees(sc);
  }
}

/// Six Burgers on a ring with delta = 0, sensing.coincidence `policy` and a 5 cm
/// radius: events at 0.2 s put tb3_0 and tb3_1 1 cm apart, so the step to 0.201 s ends
/// with them coincident, on the boundary of an event that moves `moved` to (4, 4).
std::string coincident_at_an_event(const std::string& policy, const std::string& moved) {
  return R"(
name: coincident_at_an_event
seed: 3
team:
  count: 6
  name_prefix: tb3_
  model: {type: unicycle, preset: turtlebot3_burger}
  initial:
    random: {min: [-2.5, -2.5], max: [2.5, 2.5], heading: [-3.14, 3.14], min_separation: 0.8}
  theta_hat: zeros
graph: {type: ring}
controller: {k_c: 5, gamma: 0.5}
sensing: {delta: 0, coincidence: )" +
         policy + R"(, coincidence_radius: 0.05}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 2, output_rate_hz: 50}
events:
  - {time: 0.2, relocate: {robot: tb3_0, pose: [0.0, 0.0, 0.0]}}
  - {time: 0.2, relocate: {robot: tb3_1, pose: [0.01, 0.0, 0.0]}}
  - {time: 0.201, relocate: {robot: )" +
         moved + R"(, pose: [4.0, 4.0, 0.0]}}
)";
}

/// The continuous law, and the sampled one with a tick at every step.
const std::vector<std::vector<std::string>> kBothTimings = {{},
                                                            {"controller.timing=sampled",
                                                             "controller.rate_hz=1000"}};

TEST(RunSimulation, CoincidenceStopAtAnEventBoundaryAgreesWithReference) {
  // The reference stops at 0.201 s before that boundary's event (tb3_2 moved) and
  // before its controller tick: the recorded last sample keeps tb3_2 where it was,
  // and (sampled at 1 kHz) the input held at 0.2 s.
  for (const std::vector<std::string>& timing : kBothTimings) {
    SCOPED_TRACE(timing.empty() ? "continuous" : "sampled");
    const Scenario sc = parse_scenario_text(coincident_at_an_event("stop", "tb3_2"), timing);
    const RunResult ref = run_simulation(sc.setup, {EngineKind::kReference, 1});
    ASSERT_EQ(ref.summary.status, RunStatus::kCoincidence) << ref.summary.message;
    EXPECT_NEAR(ref.summary.end_time, 0.201, 1e-12);
    ASSERT_GT(ref.samples.back().robots[2].q.norm(), 0.0);
    EXPECT_GT((ref.samples.back().robots[2].q - Eigen::Vector2d(4.0, 4.0)).norm(), 0.1);
    expect_optimised_agrees(sc);
  }
}

TEST(RunSimulation, CoincidenceMergeAtAnEventBoundaryAgreesWithReference) {
  // merge, and the event at 0.201 s moves tb3_1 away: their edge is latched off while
  // they are coincident, before the move; after it they are far apart, so an engine
  // or recorder that missed the latch would keep the edge on (6 active edges, not 5)
  // and pull them back together. Samples, summaries and the batch must agree.
  for (const std::vector<std::string>& timing : kBothTimings) {
    SCOPED_TRACE(timing.empty() ? "continuous" : "sampled");
    const Scenario sc = parse_scenario_text(coincident_at_an_event("merge", "tb3_1"), timing);
    const RunResult ref = run_simulation(sc.setup, {EngineKind::kReference, 1});
    ASSERT_EQ(ref.summary.status, RunStatus::kOk) << ref.summary.message;
    // The first sample after the move (t = 0.22 s): that one edge off (later meetings
    // of the team latch more).
    const auto after = std::find_if(ref.samples.begin(), ref.samples.end(),
                                    [](const TeamSample& x) { return x.t > 0.21; });
    ASSERT_NE(after, ref.samples.end());
    EXPECT_EQ(after->active_edges, 5);
    expect_optimised_agrees(sc);
  }
}

TEST(RunSimulation, CoincidenceMergeBetweenSamplesIsRecordedAsTheReferenceLatchesIt) {
  // delta = 0 with merge: two point masses fly at each other (4 m/s closing speed), meet
  // at a step that is no output sample and no event boundary, and the reference latches
  // their edge off there; with it off nothing pulls them back and they fly apart, so
  // every later state has them far apart. The recorder must latch the merge from that
  // step's state too (ReferenceRecorder::observe_modes): deciding the modes from the
  // samples alone would show the edge active again at the next sample.
  const std::string text = R"(
name: merge_between_samples
robots:
  - {model: {type: point_mass, dim: 2, mass: 1.0}, initial_state: [-1.0, 0.0, 2.0, 0.0]}
  - {model: {type: point_mass, dim: 2, mass: 1.0}, initial_state: [1.1, 0.001, -2.0, 0.0]}
graph: {type: edges, edges: [[0, 1]]}
controller: {k_c: 1, gamma: 0.5}
sensing: {delta: 0, coincidence: merge, coincidence_radius: 0.05}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 1, output_rate_hz: 4}
)";
  const Scenario sc = parse_scenario_text(text, {});
  const RunResult ref = run_simulation(sc.setup, {EngineKind::kReference, 1});
  ASSERT_EQ(ref.summary.status, RunStatus::kOk) << ref.summary.message;
  ASSERT_FALSE(ref.samples.empty());
  EXPECT_EQ(ref.samples.front().active_edges, 1);
  EXPECT_EQ(ref.samples.back().active_edges, 0);
  EXPECT_GT((ref.samples.back().robots[0].q - ref.samples.back().robots[1].q).norm(), 1.0);
  expect_optimised_agrees(sc);
}

}  // namespace
}  // namespace rendezvous
