// KinematicLaw ("kinematic"): qd_cmd = sum_j a_ij g_ij on Section V's velocity
// path (issue 16 item 3).

#include "rendezvous/control/kinematic_law.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "sim/sim_fixtures.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using testing::throws_with;

TEST(KinematicLaw, CommandIsTheWeightedBearingSumAndNoForce) {
  const auto model = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  const KinematicLaw law(model);
  EXPECT_EQ(law.name(), "kinematic");
  EXPECT_EQ(law.output(), LawOutput::kVelocity);
  Eigen::VectorXd x(5);
  x << 0.0, 0.0, 0.3, 0.0, 0.0;
  const std::vector<NeighbourMeasurement> nbs{
      {1.0, Eigen::Vector2d(0.6, 0.8), Eigen::Vector2d(0.0, 0.0)},
      {0.5, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0)},  // within delta
      {2.0, Eigen::Vector2d(-1.0, 0.0), Eigen::Vector2d(0.0, 0.0)}};
  const ControllerOutput out = law.compute(x, nbs, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(out.qd_r, Eigen::Vector2d(0.6 - 2.0, 0.8));
  EXPECT_EQ(out.tau, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(out.theta_hat_dot, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(out.active_bearings, 2);
}

SimulationSetup kinematic_team(double duration) {
  SimulationSetup s = testing::experiment1(7, duration);
  s.realism.actuation.command = CommandPath::kVelocity;
  s.realism.actuation.time_constant = 0.0;  // the robot follows the command at once
  for (RobotSetup& r : s.robots) r.law = std::make_shared<KinematicLaw>(r.model);
  return s;
}

TEST(KinematicLaw, HeadVelocityOnTheVelocityPathIsTheBearingSum) {
  const SimulationSetup s = kinematic_team(4.0);
  const RunResult r = Simulator(s).run();
  ASSERT_EQ(r.summary.status, RunStatus::kOk);
  EXPECT_FALSE(r.summary.control_effort.has_value());  // no force output
  // At t = 0 the command is applied exactly: qd_i = sum_j a_ij (q_j - q_i)/|q_j - q_i|
  // from the recorded head points (delta = 0.6 m).
  const TeamSample& t0 = r.samples.front();
  ASSERT_EQ(t0.t, 0.0);
  for (int i = 0; i < 6; ++i) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const Neighbour& nb : s.graph->neighbours(i)) {
      const Eigen::VectorXd d = t0.robots[nb.j].q - t0.robots[i].q;
      if (d.norm() > s.sensing.delta) sum += nb.a_ij * d / d.norm();
    }
    EXPECT_LT((t0.robots[i].qd - sum).norm(), 1e-12) << "robot " << i;
  }
  // The team closes in: the total neighbour distance shrinks.
  EXPECT_LT(r.samples.back().total_distance, 0.5 * t0.total_distance);
}

TEST(KinematicLaw, RefusedOnTheForcePath) {
  SimulationSetup s = kinematic_team(1.0);
  s.realism.actuation.command = CommandPath::kForce;
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] { s.validate(); },
      "robots[0].law: control law 'kinematic' commands a velocity, which only Section V's "
      "velocity path sends to a robot (realism.actuation.command: velocity)"));
}

}  // namespace
}  // namespace rendezvous
