// A mixed team (Remark 3) on the optimised engine: unicycles and planar point masses in
// one problem (FastProblem::kinds), each group of robots stepped by its own kernel and
// coupled through the bearings of their positions. The shipped heterogeneous scenario
// step by step against the reference, a batch of two mixed teams against each run
// alone, and the combinations the engine refuses by name. The whole scenario end to end
// is tests/sim/engine_test.cpp's ShippedScenario.AutoAgreesWithReference/heterogeneous.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fast/step_by_step.hpp"
#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/simulator.hpp"

namespace rendezvous::fast {
namespace {

Scenario heterogeneous(const std::vector<std::string>& sets) {
  return load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/heterogeneous.yaml", sets);
}

TEST(FastMixedTeam, HeterogeneousIsSupportedAsOneProblem) {
  const Scenario sc = heterogeneous({});
  const Support s = FastSimulator::supports(sc.setup);
  ASSERT_TRUE(s.supported) << s.reason;
  const FastProblem p = to_fast_problem(sc.setup);
  ASSERT_EQ(p.kinds.size(), 6u);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(p.kinds[r], ModelKind::kUnicycle) << r;
  for (int r = 3; r < 6; ++r) EXPECT_EQ(p.kinds[r], ModelKind::kPointMass2) << r;
  EXPECT_EQ(p.num_params_of, (std::vector<int>{2, 2, 2, 1, 1, 2}));  // pm_drag: [m, b]
}

TEST(FastMixedTeam, StepsMatchTheReferenceStepByStep) {
  // Every output sample of the first 2 s (1 kHz: every RK4 step) against the reference,
  // robot by robot in its own layout (unicycle: 5 states + 2 parameters; point mass: 4
  // states + 1 or 2 parameters). A group run by the wrong kernel, with the wrong
  // estimate_b or the wrong parameters is off by far more than 1e-12.
  const Scenario sc = heterogeneous({"simulation.duration=2", "simulation.output_rate_hz=1000"});
  ASSERT_GT(sc.setup.stop.duration * sc.setup.output.rate_hz, 1000.0);
  const double worst = expect_steps_near_reference(sc.setup, 1e-12);
  EXPECT_GT(worst, 0.0) << "bit-identical: the tolerance above can be tightened";
}

TEST(FastMixedTeam, BatchOfMixedTeamsMatchesEachRunAlone) {
  // Two mixed teams (other gains for the second) in one engine: each team's summary is
  // that of its run alone, and close to the reference's.
  Scenario a = heterogeneous({"simulation.duration=3"});
  Scenario b = heterogeneous({"simulation.duration=3"});
  b.setup.robots[0].gains.k_c = 4.0;
  b.setup.robots[4].gains.gamma = 0.3;
  const std::vector<SimulationSetup> setups{a.setup, b.setup};
  ASSERT_TRUE(batch_mismatch(to_fast_problem(a.setup), to_fast_problem(b.setup)).empty());
  const std::vector<RunSummary> batch = run_batch(setups);
  ASSERT_EQ(batch.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const RunSummary alone = FastSimulator(setups[k]).run();
    const RunSummary ref = Simulator(setups[k]).run().summary;
    EXPECT_EQ(batch[k].steps, alone.steps) << k;
    EXPECT_EQ(batch[k].final_total_distance, alone.final_total_distance) << k;
    EXPECT_EQ(batch[k].steps, ref.steps) << k;
    EXPECT_EQ(batch[k].edge_switches, ref.edge_switches) << k;
    EXPECT_NEAR(batch[k].final_total_distance, ref.final_total_distance,
                1e-9 * std::max(1.0, ref.final_total_distance))
        << k;
    ASSERT_EQ(batch[k].peak_speed.size(), ref.peak_speed.size());
    for (std::size_t i = 0; i < ref.peak_speed.size(); ++i) {
      EXPECT_NEAR(batch[k].peak_speed[i], ref.peak_speed[i], 1e-9 * std::max(1.0, ref.peak_speed[i]));
      EXPECT_NEAR(batch[k].max_theta_hat_norm[i], ref.max_theta_hat_norm[i],
                  1e-9 * std::max(1.0, ref.max_theta_hat_norm[i]));
      EXPECT_EQ(batch[k].peak_linear_speed[i] == 0.0, i >= 3) << "robot " << i;  // point masses: 0
    }
  }
  EXPECT_NE(batch[0].final_total_distance, batch[1].final_total_distance);
}

TEST(FastMixedTeam, RefusesSampledTimingByName) {
  const Scenario sc =
      heterogeneous({"controller.timing=sampled", "controller.rate_hz=100", "simulation.duration=1"});
  const Support s = FastSimulator::supports(sc.setup);
  EXPECT_FALSE(s.supported);
  EXPECT_NE(s.reason.find("sampled controller timing with a mixed team"), std::string::npos) << s.reason;
}

}  // namespace
}  // namespace rendezvous::fast
