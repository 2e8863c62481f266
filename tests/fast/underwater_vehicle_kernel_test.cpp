// The optimised engine's underwater-vehicle kernel (ModelKind::kUnderwater in
// src/fast/fast_kernels_impl.hpp) against the reference: its dynamics against
// UnderwaterVehicleModel::state_derivative, its RK4 steps against rendezvous::Simulator's
// step by step, and its step loop's allocations. The shipped scenario end to end is
// tests/sim/engine_test.cpp's ShippedScenario.AutoAgreesWithReference/underwater (1e-9).

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "fast/allocation_counter.hpp"  // g_allocations, for the allocation guard below
#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/model/underwater_vehicle.hpp"
#include "rendezvous/model/underwater_vehicle_terms.hpp"
#include "rendezvous/sim/simulator.hpp"

namespace rendezvous::fast {
namespace {

Scenario underwater(const std::vector<std::string>& sets) {
  return load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/underwater.yaml", sets);
}

TEST(UnderwaterVehicleTerms, AccelerationIsTheModelsStateDerivative) {
  // (1) from theta in the model's order of operations: bit for bit.
  const Scenario sc = underwater({});
  const RobotModel& model = *sc.setup.robots[0].model;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd x(6), tau(3);
    for (int c = 0; c < 6; ++c) x[c] = u(rng);
    for (int c = 0; c < 3; ++c) tau[c] = 50.0 * u(rng);
    const Eigen::VectorXd ref = model.state_derivative(x, tau);
    const double qd[3] = {x[3], x[4], x[5]}, tv[3] = {tau[0], tau[1], tau[2]};
    double qdd[3];
    underwater_vehicle::acceleration(model.theta().data(), qd, tv, qdd);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(qdd[c], ref[3 + c]) << "case " << k << " axis " << c;
  }
}

TEST(UnderwaterVehicleKernel, StepsMatchTheReferenceStepByStep) {
  // Every RK4 step of the first 0.5 s against the reference's state at the same time: the
  // law (4)-(5) and the bearings (22) in another order of operations leave the states
  // within 1e-12.
  const Scenario sc = underwater({"simulation.duration=0.5", "simulation.output_rate_hz=1000"});
  ASSERT_TRUE(FastSimulator::supports(sc.setup).supported) << FastSimulator::supports(sc.setup).reason;
  const RunResult ref = Simulator(sc.setup).run();
  FastEngine engine(to_fast_problem(sc.setup), {});
  const int n = static_cast<int>(sc.setup.robots.size());
  std::vector<double> y(static_cast<std::size_t>(n) * 16);
  double worst = 0.0;
  for (std::size_t k = 1; k < ref.samples.size(); ++k) {
    engine.advance(ref.samples[k].t);
    ASSERT_NEAR(engine.time(), ref.samples[k].t, 1e-12);
    engine.team_state(0, y.data());
    for (int i = 0; i < n; ++i) {
      const RobotSample& r = ref.samples[k].robots[i];
      for (int c = 0; c < 16; ++c) {
        const double want = c < 6 ? r.x[c] : r.theta_hat[c - 6];
        const double err = std::abs(y[i * 16 + c] - want) / std::max(1.0, std::abs(want));
        worst = std::max(worst, err);
        ASSERT_LE(err, 1e-12) << "t = " << ref.samples[k].t << " robot " << i << " component " << c;
      }
    }
  }
  EXPECT_GT(worst, 0.0) << "bit-identical: the tolerance above can be tightened";
}

TEST(UnderwaterVehicleKernel, StepLoopDoesNotAllocate) {
  const Scenario sc = underwater({"simulation.duration=2"});
  FastEngine e(to_fast_problem(sc.setup), {});
  e.advance(0.01);  // warm-up
  const long before = g_allocations.load();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  e.advance(1.0);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(e.steps(), 900);
}

}  // namespace
}  // namespace rendezvous::fast
