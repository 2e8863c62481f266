// FrozenAdaptationLaw ("frozen"): law (4) with theta_hat_dot = 0 (issue 16 item 3).

#include "rendezvous/control/frozen_adaptation_law.hpp"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous {
namespace {

TEST(FrozenAdaptationLaw, TauIsLawFourWithTheGivenThetaHatAndTheRateIsZero) {
  const auto model = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  const ControllerGains gains{5.0, 0.5};
  const FrozenAdaptationLaw law(model, gains);
  EXPECT_EQ(law.name(), "frozen");
  EXPECT_EQ(law.output(), LawOutput::kForce);
  Eigen::VectorXd x(5);
  x << 0.2, -0.4, 0.7, 0.15, -0.3;  // [x_o, y_o, phi, v, omega]
  const Eigen::VectorXd th = Eigen::Vector2d(0.9, 0.35);
  const std::vector<NeighbourMeasurement> nbs{{1.0, Eigen::Vector2d(0.6, 0.8),
                                               Eigen::Vector2d(0.1, -0.2)},
                                              {0.5, Eigen::Vector2d(0.0, -1.0),
                                               Eigen::Vector2d(0.3, 0.0)}};
  const ControllerOutput out = law.compute(x, nbs, th);
  // Independent: qd_r, qdd_r by hand; Y theta_hat = M_th qdd_r + C_th qd_r (Property 3,
  // G = 0) with M and C of a unicycle whose parameters are theta_hat.
  const Eigen::Vector2d qd_r(0.6, 0.8 - 0.5), qdd_r(0.1 + 0.15, -0.2);
  const auto est = model->with_theta(th);
  const Eigen::VectorXd s = model->qd(x) - qd_r;
  const Eigen::VectorXd tau = -gains.k_c * s + qd_r + est->M(x) * qdd_r + est->C(x) * qd_r;
  EXPECT_TRUE(out.qd_r.isApprox(qd_r, 1e-15));
  EXPECT_LT((out.tau - tau).norm(), 1e-12);
  EXPECT_EQ(out.theta_hat_dot, Eigen::VectorXd::Zero(2));
}

TEST(FrozenAdaptationLaw, ThetaHatStaysAtItsInitialValueBitForBit) {
  SimulationSetup s = testing::experiment1(4, 3.0);
  for (RobotSetup& r : s.robots) {
    r.initial_theta_hat = Eigen::Vector2d(0.7, 0.02);
    r.law = std::make_shared<FrozenAdaptationLaw>(r.model, r.gains);
  }
  const RunResult r = Simulator(s).run();
  ASSERT_EQ(r.summary.status, RunStatus::kOk);
  ASSERT_GT(r.samples.size(), 10u);
  bool moved = false;
  for (const TeamSample& t : r.samples)
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      EXPECT_EQ(t.robots[i].theta_hat, s.robots[i].initial_theta_hat);
      moved = moved || t.robots[i].q != r.samples.front().robots[i].q;
    }
  EXPECT_TRUE(moved);  // the robots did move under the frozen law
  // The adaptive law from the same start does change theta_hat.
  for (RobotSetup& rs : s.robots) rs.law = nullptr;
  const RunResult a = Simulator(s).run();
  EXPECT_NE(a.samples.back().robots[0].theta_hat, s.robots[0].initial_theta_hat);
}

}  // namespace
}  // namespace rendezvous
