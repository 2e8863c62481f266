// A mixed team (Remark 3) on the optimised engine: unicycles and planar point masses in
// one problem (FastProblem::kinds), each group of robots stepped by its own kernel and
// coupled through the bearings of their positions. The shipped heterogeneous scenario
// step by step against the reference, a batch of two mixed teams against each run
// alone, and the combinations the engine refuses by name. The whole scenario end to end
// is tests/sim/engine_test.cpp's ShippedScenario.AutoAgreesWithReference/heterogeneous.

#include <algorithm>
#include <cmath>
#include <cstring>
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

/// Robots `who` of mixed team p (point masses that all have num_params parameters) as a
/// homogeneous planar point-mass team, with p's edges among them.
FastProblem point_masses(const FastProblem& p, const std::vector<int>& who, int num_params) {
  FastProblem q = p;
  q.model = ModelKind::kPointMass2;
  q.num_params = num_params;
  q.kinds.clear();
  q.num_params_of.clear();
  q.names.clear();
  q.robots_per_team = static_cast<int>(who.size());
  auto pick = [&](std::vector<double>& v) {
    std::vector<double> out;
    for (const int r : who) out.push_back(v[r]);
    v = out;
  };
  for (auto* v : {&q.mass, &q.inertia, &q.head_offset, &q.drag, &q.k_c, &q.gamma}) pick(*v);
  q.initial_state.resize(4);  // a point mass's q, qd (the mixed layout has 5 rows)
  for (auto& c : q.initial_state) pick(c);
  q.initial_theta_hat.resize(num_params);
  for (auto& c : q.initial_theta_hat) pick(c);
  q.edges.clear();
  for (const FastProblem::TeamEdge& e : p.edges) {
    const auto i = std::find(who.begin(), who.end(), e.i), j = std::find(who.begin(), who.end(), e.j);
    if (i != who.end() && j != who.end())
      q.edges.push_back({static_cast<int>(i - who.begin()), static_cast<int>(j - who.begin()), e.a_ij});
  }
  return q;
}

TEST(FastMixedTeam, PointMassesThatDifferInEbShareAVectorWithTheirOwnBits) {
  // The point masses of a mixed team form one group whether or not they estimate b
  // (pm_small and pm_large do not, pm_drag does): robots 3-6 share a vector of 4 (6 is
  // padding). Each keeps the operations of its own eb: with the bearings among the point
  // masses only (3 ~ 4; 5 alone), robots 3, 4 and 5 have, bit for bit, the states of
  // homogeneous teams {3, 4} (eb = 0) and {5} (eb = 1) on the same kernels.
  FastProblem mixed = to_fast_problem(heterogeneous({"simulation.duration=2"}).setup);
  mixed.rendezvous_hold_s = -1.0;  // no team stops early: every run takes every step
  std::vector<FastProblem::TeamEdge> edges{{3, 4, 1.0}};
  for (const FastProblem::TeamEdge& e : mixed.edges)
    if (e.i < 3 && e.j < 3) edges.push_back(e);  // the unicycles keep theirs
  mixed.edges = edges;
  mixed.initial_state[2][5] = 0.5;  // pm_drag, alone, moves: b's column of Y is its velocity
  FastOptions o;
  o.lane_kernel = 0;  // the general kernels for the one-robot team too
  FastEngine all(mixed, o);
  all.run();
  FastEngine no_b(point_masses(mixed, {3, 4}, 1), o), with_b(point_masses(mixed, {5}, 2), o);
  no_b.run();
  with_b.run();
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  };
  EXPECT_GT(all.steps(), 1900);
  EXPECT_EQ(all.steps(), no_b.steps());
  EXPECT_TRUE(same(all.state(3), no_b.state(0)));
  EXPECT_TRUE(same(all.state(4), no_b.state(1)));
  EXPECT_TRUE(same(all.state(5), with_b.state(0)));
  EXPECT_NE(all.state(5)[5], 0.0);  // pm_drag's b estimate moved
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
