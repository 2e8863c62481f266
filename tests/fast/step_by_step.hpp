#pragma once

// The optimised engine against the reference Simulator step by step (shared by the
// fast tests): every output sample of `setup` (record at the step rate to compare every
// RK4 step) against the engine advanced to the same time, each robot in its own width
// (its model's states, then its theta_hat), relative to max(1, |reference|).

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/sim/simulator.hpp"

namespace rendezvous::fast {

/// Asserts every component within `tolerance` and returns the largest relative
/// difference seen (0 when the two engines gave the same bits).
inline double expect_steps_near_reference(const SimulationSetup& setup, double tolerance) {
  const RunResult ref = Simulator(setup).run();
  FastEngine engine(to_fast_problem(setup), {});
  const int n = static_cast<int>(setup.robots.size());
  std::vector<int> nx(n), off(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    const RobotModel& m = *setup.robots[i].model;
    nx[i] = m.num_states();
    off[i + 1] = off[i] + nx[i] + m.num_params();
  }
  std::vector<double> y(static_cast<std::size_t>(off[n]));
  double worst = 0.0;
  EXPECT_GT(ref.samples.size(), 1u);
  for (std::size_t k = 1; k < ref.samples.size(); ++k) {
    engine.advance(ref.samples[k].t);
    EXPECT_NEAR(engine.time(), ref.samples[k].t, 1e-12);
    engine.team_state(0, y.data());
    for (int i = 0; i < n; ++i) {
      const RobotSample& r = ref.samples[k].robots[i];
      EXPECT_EQ(static_cast<int>(engine.state(i).size()), off[i + 1] - off[i]) << "robot " << i;
      for (int c = 0; c < off[i + 1] - off[i]; ++c) {
        const double want = c < nx[i] ? r.x[c] : r.theta_hat[c - nx[i]];
        const double err = std::abs(y[off[i] + c] - want) / std::max(1.0, std::abs(want));
        worst = std::max(worst, err);
        if (!(err <= tolerance)) {
          ADD_FAILURE() << "t = " << ref.samples[k].t << " robot " << i << " component " << c << ": "
                        << y[off[i] + c] << " vs " << want;
          return worst;
        }
      }
    }
  }
  return worst;
}

}  // namespace rendezvous::fast
