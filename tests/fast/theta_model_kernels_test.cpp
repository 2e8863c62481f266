// The optimised engine's kernels of the models given by their true theta
// (ModelKind::kTwoLinkArm and kUnderwater in src/fast/fast_kernels_impl.hpp) against the
// reference: their dynamics against the models' state_derivative, their RK4 steps against
// rendezvous::Simulator's step by step, the shipped arms scenario end to end (underwater's
// is tests/sim/engine_test.cpp's ShippedScenario.AutoAgreesWithReference/underwater,
// 1e-9), and their step loops' allocations.

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "fast/allocation_counter.hpp"  // g_allocations, for the allocation guard below
#include "fast/step_by_step.hpp"
#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/two_link_arm_terms.hpp"
#include "rendezvous/model/underwater_vehicle_terms.hpp"
#include "rendezvous/sim/engine.hpp"
#include "rendezvous/sim/simulator.hpp"

namespace rendezvous::fast {
namespace {

Scenario shipped(const std::string& name, const std::vector<std::string>& sets) {
  return load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/" + name + ".yaml", sets);
}
Scenario arms(const std::vector<std::string>& sets) { return shipped("arms", sets); }
Scenario underwater(const std::vector<std::string>& sets) { return shipped("underwater", sets); }

TEST(TwoLinkArmTerms, AccelerationMatchesModelStateDerivative) {
  // The closed-form 2 x 2 solve of the kernel against the model's LDLT: the same M, C, G
  // (two_link_arm_terms.hpp), so they agree to rounding.
  const Scenario sc = arms({});
  const auto& model = dynamic_cast<const TwoLinkArmModel&>(*sc.setup.robots[1].model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd x(4), tau(2);
    for (int c = 0; c < 4; ++c) x[c] = u(rng);
    tau << 5.0 * u(rng), 5.0 * u(rng);
    const Eigen::VectorXd ref = model.state_derivative(x, tau);
    const Eigen::VectorXd& th = model.theta();
    double qdd[2];
    const double tv[2] = {tau[0], tau[1]};
    two_link_arm::acceleration(th.data(), model.gravity(), two_link_arm::trig(x[0], x[1]), x[2], x[3],
                               tv, qdd);
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(qdd[c], ref[2 + c], 1e-12 * std::max(1.0, std::abs(ref[2 + c]))) << "case " << k;
  }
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

/// A shipped scenario of one model and how long its steps are compared.
struct KernelCase {
  const char* scenario;
  const char* duration;  ///< simulation.duration of the step-by-step comparison
};

class ThetaModelKernel : public ::testing::TestWithParam<KernelCase> {};

TEST_P(ThetaModelKernel, StepsMatchTheReferenceStepByStep) {
  // Every RK4 step (arms: the first 0.2 s, all edges active then some switching off;
  // underwater: 0.5 s) against the reference's state at the same time: the law (4)-(5),
  // the bearings (22) and (1) in another order of operations and the arm's sin/cos
  // (sincos_poly, within 2 ulp of libm) leave the states within 1e-12.
  const Scenario sc =
      shipped(GetParam().scenario, {std::string("simulation.duration=") + GetParam().duration,
                                    "simulation.output_rate_hz=1000"});
  ASSERT_TRUE(FastSimulator::supports(sc.setup).supported) << FastSimulator::supports(sc.setup).reason;
  const double worst = expect_steps_near_reference(sc.setup, 1e-12);
  EXPECT_GT(worst, 0.0) << "bit-identical: the tolerance above can be tightened";
}

TEST_P(ThetaModelKernel, StepLoopDoesNotAllocate) {
  const Scenario sc = shipped(GetParam().scenario, {"simulation.duration=2"});
  FastEngine e(to_fast_problem(sc.setup), {});
  e.advance(0.01);  // warm-up
  const long before = g_allocations.load();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  e.advance(1.0);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(e.steps(), 900);
}

INSTANTIATE_TEST_SUITE_P(Models, ThetaModelKernel,
                         ::testing::Values(KernelCase{"arms", "0.2"}, KernelCase{"underwater", "0.5"}),
                         [](const auto& info) { return std::string(info.param.scenario); });

TEST(TwoLinkArmKernel, ArmsScenarioAgreesWithReference) {
  // The whole shipped scenario (30 s, with the edges chattering about delta once the arms
  // have met): the same steps and switches, and the final quantities within 1e-6
  // relative. The differences grow from ~1e-15 while every edge is active to ~1e-7
  // relative over 30 s of sliding along |q_i - q_j| = delta (measured: 3.4e-7 in tau,
  // 2e-8 in final_total_distance).
  Scenario sc = arms({});
  sc.setup.output.record = false;
  const RunResult ref = run_simulation(sc.setup, {EngineKind::kReference, 1});
  const RunResult fast = run_simulation(sc.setup, {EngineKind::kAuto, 1});
  EXPECT_EQ(fast.engine, "optimised");
  EXPECT_EQ(fast.summary.steps, ref.summary.steps);
  EXPECT_EQ(fast.summary.edge_switches, ref.summary.edge_switches);
  EXPECT_EQ(fast.summary.rendezvous_reached, ref.summary.rendezvous_reached);
  ASSERT_TRUE(ref.summary.rendezvous_time.has_value());
  EXPECT_NEAR(*fast.summary.rendezvous_time, *ref.summary.rendezvous_time, 1e-12);
  auto near = [](double a, double r, const char* what) {
    EXPECT_LE(std::abs(a - r), 1e-6 * std::max(1.0, std::abs(r))) << what << ": " << a << " vs " << r;
  };
  near(fast.summary.final_total_distance, ref.summary.final_total_distance, "final_total_distance");
  near(fast.summary.final_spread, ref.summary.final_spread, "final_spread");
  for (std::size_t i = 0; i < ref.summary.peak_speed.size(); ++i) {
    near(fast.summary.peak_speed[i], ref.summary.peak_speed[i], "peak_speed");
    near(fast.summary.max_theta_hat_norm[i], ref.summary.max_theta_hat_norm[i], "max_theta_hat_norm");
  }
}

}  // namespace
}  // namespace rendezvous::fast
