// The general kernels (src/fast/fast_kernels_impl.hpp, FastOptions::lane_kernel = 0)
// give the same bits in every build this process may run (FastOptions::lane_isa:
// baseline, x86-64-v3, AVX-512F, whose node pass takes 8 robots per vector): teams
// whose robots fill vectors of 8, of 4 and single lanes, of the models and a mixed
// team, compared state by state and summary by summary with the baseline build.

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/fast/spatial.hpp"
#include "rendezvous/io/scenario.hpp"

namespace rendezvous::fast {
namespace {

FastProblem shipped(const std::string& name, const std::vector<std::string>& sets) {
  const Scenario sc =
      load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/" + name + ".yaml", sets);
  return to_fast_problem(sc.setup);
}

FastProblem swarm(int n, ModelKind kind) {
  FastProblem p = swarm_problem(random_geometric_swarm(n, 4.0, 3), kind, 0.3, 1.5, 4);
  p.output_rate_hz = 20.0;
  return p;
}

struct Outcome {
  std::vector<std::vector<double>> states;
  std::vector<RunSummary> summaries;
};

/// p on the general kernels of build `isa`; false when this process may not run it.
bool run(const FastProblem& p, int isa, Outcome& out) {
  FastOptions o;
  o.lane_kernel = 0;
  o.lane_isa = isa;
  try {
    FastEngine e(p, o);
    e.run();
    for (int i = 0; i < e.num_robots(); ++i) out.states.push_back(e.state(i));
    out.summaries = e.summaries();
  } catch (const InvalidArgument&) {
    return false;  // not on this processor, not built, or excluded by RENDEZVOUS_MAX_ISA
  }
  return true;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class FastKernelsIsa : public ::testing::TestWithParam<int> {};

TEST_P(FastKernelsIsa, EveryBuildGivesTheBaselineBits) {
  const std::vector<std::pair<std::string, FastProblem>> cases{
      {"arms (5 robots: one vector of 8, two of 4)", shipped("arms", {"simulation.duration=1.5"})},
      {"underwater vehicles, 11 (8 + 4 lanes)",
       shipped("underwater", {"team.count=11", "simulation.duration=1.5"})},
      {"heterogeneous (mixed team)", shipped("heterogeneous", {"simulation.duration=1.5"})},
      {"unicycles, 11 (8 + 4 lanes)", swarm(11, ModelKind::kUnicycle)},
      {"planar point masses, 70 (two chunks)", swarm(70, ModelKind::kPointMass2)},
  };
  for (const auto& [what, p] : cases) {
    SCOPED_TRACE(what);
    Outcome base, other;
    ASSERT_TRUE(run(p, 0, base));
    if (!run(p, GetParam(), other)) GTEST_SKIP() << "lane_isa " << GetParam() << " does not run here";
    ASSERT_EQ(base.states.size(), other.states.size());
    for (std::size_t i = 0; i < base.states.size(); ++i)
      EXPECT_TRUE(same_bits(base.states[i], other.states[i])) << "robot " << i;
    ASSERT_EQ(base.summaries.size(), other.summaries.size());
    for (std::size_t k = 0; k < base.summaries.size(); ++k) {
      const RunSummary &a = base.summaries[k], &b = other.summaries[k];
      EXPECT_EQ(a.steps, b.steps);
      EXPECT_EQ(a.edge_switches, b.edge_switches);
      EXPECT_TRUE(same_bits(a.peak_speed, b.peak_speed));
      EXPECT_TRUE(same_bits(a.max_theta_hat_norm, b.max_theta_hat_norm));
      EXPECT_TRUE(same_bits({a.final_total_distance}, {b.final_total_distance}));
      ASSERT_TRUE(a.control_effort && b.control_effort);
      EXPECT_TRUE(same_bits({*a.control_effort}, {*b.control_effort}));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Builds, FastKernelsIsa, ::testing::Values(1, 2),
                         [](const auto& info) { return info.param == 1 ? "x86_64_v3" : "avx512"; });

}  // namespace
}  // namespace rendezvous::fast
