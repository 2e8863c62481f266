#include "rendezvous/fast/fast_simulator.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "rendezvous/sim/simulator.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous::fast {
namespace {

SimulationSetup experiment1_60s(std::uint64_t seed) {
  SimulationSetup s = testing::experiment1(seed, 60.0);
  s.output.rate_hz = 50.0;
  s.output.record = false;
  return s;
}

TEST(FastSimulator, SmokeRuns) {
  const SimulationSetup s = experiment1_60s(1);
  const RunSummary fast = FastSimulator(s).run();
  const RunSummary ref = Simulator(s).run().summary;
  EXPECT_EQ(fast.steps, ref.steps);
  EXPECT_EQ(fast.rendezvous_reached, ref.rendezvous_reached);
  ASSERT_TRUE(fast.rendezvous_time && ref.rendezvous_time);
  EXPECT_NEAR(*fast.rendezvous_time, *ref.rendezvous_time, 1e-9);
  EXPECT_NEAR(fast.final_spread, ref.final_spread, 1e-9);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(fast.peak_speed[i], ref.peak_speed[i], 1e-9);
}

}  // namespace
}  // namespace rendezvous::fast
