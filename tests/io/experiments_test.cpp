// Section V's Experiments 1 and 2, from the shipped scenario files, over 20 seeds;
// and the boundedness of theta_hat in every shipped scenario (Theorem 1).

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/simulator.hpp"

namespace rendezvous {
namespace {

std::string scenario_path(const std::string& file) {
  return std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/" + file;
}

class ExperimentSeeds : public ::testing::TestWithParam<int> {};

TEST_P(ExperimentSeeds, Experiment1ReachesRendezvous) {
  const int seed = GetParam();
  const Scenario sc =
      load_scenario(scenario_path("experiment1_ideal.yaml"),
                    {"seed=" + std::to_string(seed), "simulation.stop_after_rendezvous_s=2"});
  const RunSummary s = Simulator(sc.setup).run().summary;
  EXPECT_EQ(s.status, RunStatus::kOk) << s.message;
  EXPECT_TRUE(s.rendezvous_reached) << "seed " << seed;
  EXPECT_TRUE(s.rendezvous_at_end) << "seed " << seed;
}

TEST_P(ExperimentSeeds, Experiment2LosesRendezvousAtTheEventAndRegainsIt) {
  const int seed = GetParam();
  const Scenario sc =
      load_scenario(scenario_path("experiment2_ideal.yaml"),
                    {"seed=" + std::to_string(seed), "simulation.stop_after_rendezvous_s=2"});
  ASSERT_EQ(sc.setup.events.size(), 1u);
  const double t_event = sc.setup.events[0].time;
  EXPECT_EQ(t_event, 28.0);
  const RunSummary s = Simulator(sc.setup).run().summary;
  EXPECT_EQ(s.status, RunStatus::kOk) << s.message;
  ASSERT_TRUE(s.rendezvous_time.has_value()) << "seed " << seed;
  EXPECT_LT(*s.rendezvous_time, t_event) << "seed " << seed;
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_TRUE(s.events[0].lost) << "seed " << seed;
  ASSERT_TRUE(s.events[0].regained_time.has_value()) << "seed " << seed;
  EXPECT_GT(*s.events[0].regained_time, t_event);
  EXPECT_TRUE(s.rendezvous_at_end);
}

INSTANTIATE_TEST_SUITE_P(TwentySeeds, ExperimentSeeds, ::testing::Range(1, 21));

TEST(ShippedScenarios, ThetaHatStaysBoundedAndRunsStayFinite) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(RENDEZVOUS_SOURCE_DIR "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const Scenario sc = load_scenario(entry.path().string());
    const RunResult r = Simulator(sc.setup).run();
    EXPECT_EQ(r.summary.status, RunStatus::kOk) << entry.path() << ": " << r.summary.message;
    for (double norm : r.summary.max_theta_hat_norm) {
      EXPECT_TRUE(std::isfinite(norm)) << entry.path();
      EXPECT_LT(norm, 1e3) << entry.path();
    }
    for (const TeamSample& sample : r.samples)
      for (const RobotSample& rs : sample.robots) ASSERT_TRUE(rs.theta_hat.allFinite());
    ++count;
  }
  EXPECT_GE(count, 5);
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {

// RK4 at a fine step and Dormand-Prince agree on experiment1_ideal.yaml. The tolerance,
// 1e-3 m on every head point over the first 5 s, comes from the convergence study
// in docs/simulator.md (measured: 2.6e-4 m for h = 1e-4 against rtol 1e-12; RK4's
// error is first order because edges switch at step ends).
TEST(ShippedScenarios, Rk4AndDormandPrinceAgreeOnExperiment1) {
  const std::vector<std::string> common{"simulation.duration=5", "simulation.output_rate_hz=100"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return Simulator(load_scenario(scenario_path("experiment1_ideal.yaml"), extra).setup).run();
  };
  const RunResult rk4 = with({"integrator.type=rk4", "integrator.step=1e-4"});
  const RunResult dp = with({"integrator.type=dopri5", "integrator.rtol=1e-9", "integrator.atol=1e-12"});
  ASSERT_EQ(rk4.samples.size(), dp.samples.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < rk4.samples.size(); ++k)
    for (std::size_t i = 0; i < rk4.samples[k].robots.size(); ++i)
      worst = std::max(worst, (rk4.samples[k].robots[i].q - dp.samples[k].robots[i].q).norm());
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(*rk4.summary.rendezvous_time, *dp.summary.rendezvous_time, 1e-3);
}

}  // namespace
}  // namespace rendezvous
