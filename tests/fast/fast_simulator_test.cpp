#include "rendezvous/fast/fast_simulator.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "rendezvous/io/scenario.hpp"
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
  }
}

}  // namespace
}  // namespace rendezvous::fast
