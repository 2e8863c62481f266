// The middleware-free cores: bearing service, agent and plant, separately and
// closed in one loop (no DDS) to check the deployed gains against the plant.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "rendezvous_deploy/agent_core.hpp"
#include "rendezvous_deploy/bearing_service_core.hpp"
#include "rendezvous_deploy/fleet_plant.hpp"

namespace rd = rendezvous::deploy;

namespace {
rd::FleetConfig experiment2() {
  return rd::load_fleet_config(std::string(RENDEZVOUS_SOURCE_DIR) + "/deploy/config/experiment2.yaml");
}
rd::ReceivedMeasurements to_received(const rd::FleetConfig& c, int i, const rd::MeasurementSet& m) {
  rd::ReceivedMeasurements r;
  r.robot = c.robots[i];
  r.stamp = m.stamp;
  r.pose_valid = m.pose_valid;
  r.heading = m.heading;
  r.turn_rate = m.turn_rate;
  for (const auto& nb : m.neighbours)
    r.neighbours.push_back({c.robots[nb.j], nb.valid, nb.active, nb.g, nb.g_dot});
  return r;
}
/// A bearing message for tb3_0 of experiment2.yaml: its three neighbours, each active
/// at bearing (1, 0), its own pose valid.
rd::ReceivedMeasurements tb3_0_message(double stamp) {
  rd::ReceivedMeasurements m;
  m.robot = "tb3_0";
  m.stamp = stamp;
  m.pose_valid = true;
  for (const char* n : {"tb3_1", "tb3_3", "tb3_5"})
    m.neighbours.push_back({n, true, true, {1, 0}, {0, 0}});
  return m;
}

/// A planar motion-capture pose [x, y, yaw] stamped `stamp`.
rd::PoseSample pose_at(double stamp, const Eigen::Vector3d& xy_yaw) {
  rd::PoseSample p;
  p.stamp = stamp;
  p.position = {xy_yaw[0], xy_yaw[1], 0.0};
  p.orientation = {0.0, 0.0, std::sin(0.5 * xy_yaw[2]), std::cos(0.5 * xy_yaw[2])};
  return p;
}
}  // namespace

TEST(BearingServiceCore, DuplicateAndReorderedPosesAreRejectedByStamp) {
  const auto c = experiment2();
  rd::BearingServiceCore core(c);
  EXPECT_EQ(core.on_pose(0, pose_at(10.00, {0, 0, 0}), 100.0, 10.00), rd::SampleVerdict::kAccepted);
  EXPECT_EQ(core.on_pose(0, pose_at(10.01, {0.001, 0, 0}), 100.01, 10.01), rd::SampleVerdict::kAccepted);
  EXPECT_EQ(core.on_pose(0, pose_at(10.01, {5, 5, 0}), 100.02, 10.01), rd::SampleVerdict::kDuplicate);
  EXPECT_EQ(core.on_pose(0, pose_at(10.00, {5, 5, 0}), 100.02, 10.00), rd::SampleVerdict::kReordered);
  EXPECT_EQ(core.on_pose(0, pose_at(10.02, {NAN, 0, 0}), 100.02, 10.02), rd::SampleVerdict::kNonFinite);
  // The rejected samples did not move the track: head point = centroid + l = 0.101.
  EXPECT_NEAR(core.head_point(0)[0], 0.101, 1e-12);
  // Velocity from the stamps: 0.001 m in 0.01 s.
  core.on_pose(1, pose_at(10.01, {1, 0, 0}), 100.01, 10.01);
  const auto m = core.measurement(0, 100.02);
  ASSERT_FALSE(m.neighbours.empty());
}

TEST(BearingServiceCore, BearingsFlagAndStaleness) {
  const auto c = experiment2();
  rd::BearingServiceCore core(c);
  for (int i = 0; i < c.num_robots(); ++i) core.on_pose(i, pose_at(1.0, {0.1 * i, 0, 0}), 5.0, 1.0);
  auto s = core.status(5.1);
  EXPECT_EQ(s.stale_robots, 0);
  EXPECT_TRUE(s.rendezvous);  // all within delta = 0.6
  // 2.5 m in 3 s (a jump would be refused: BoundaryLimits).
  core.on_pose(5, pose_at(4.0, {3.0, 0, 0}), 5.01, 4.0);
  s = core.status(5.1);
  EXPECT_FALSE(s.rendezvous);
  EXPECT_EQ(s.active_edges, 2);  // tb3_5 - tb3_4 and tb3_5 - tb3_0
  const auto m = core.measurement(5, 5.1);
  for (const auto& nb : m.neighbours) {
    EXPECT_TRUE(nb.valid && nb.active);
    EXPECT_NEAR(nb.g[0], -1.0, 1e-12);  // (22): points from tb3_5 back to the group
  }
  // 1 s later with no poses everything is stale: no bearings, no flag.
  s = core.status(6.5);
  EXPECT_EQ(s.stale_robots, 6);
  EXPECT_FALSE(s.rendezvous);
  EXPECT_FALSE(core.measurement(5, 6.5).pose_valid);
}

TEST(AgentCore, RejectsMessagesThatDoNotFitTheConfiguration) {
  const auto c = experiment2();
  const rd::AgentCore agent(c, "tb3_0");
  EXPECT_EQ(agent.neighbour_names(), (std::vector<std::string>{"tb3_1", "tb3_3", "tb3_5"}));
  auto state = agent.initial_state();
  auto m = tb3_0_message(1.0);
  EXPECT_EQ(agent.step(state, m, m.stamp).verdict, rd::SampleVerdict::kAccepted);
  m.stamp = 1.01;
  auto bad = m;
  bad.robot = "tb3_1";
  EXPECT_EQ(agent.step(state, bad, bad.stamp).verdict, rd::SampleVerdict::kWrongRobot);
  bad = m;
  bad.neighbours.pop_back();
  EXPECT_EQ(agent.step(state, bad, bad.stamp).verdict, rd::SampleVerdict::kWrongSize);
  bad = m;
  bad.neighbours[2].neighbour = "tb3_4";
  EXPECT_EQ(agent.step(state, bad, bad.stamp).verdict, rd::SampleVerdict::kUnknownNeighbour);
  bad = m;
  bad.neighbours[0].g_dot[1] = INFINITY;
  EXPECT_EQ(agent.step(state, bad, bad.stamp).verdict, rd::SampleVerdict::kNonFinite);
  bad = m;
  bad.stamp = 1.0;
  EXPECT_EQ(agent.step(state, bad, bad.stamp).verdict, rd::SampleVerdict::kDuplicate);
  bad.stamp = 0.5;
  EXPECT_EQ(agent.step(state, bad, bad.stamp).verdict, rd::SampleVerdict::kReordered);
  EXPECT_EQ(state.last_stamp, 1.0);
  const auto ok = agent.step(state, m, m.stamp);
  EXPECT_EQ(ok.verdict, rd::SampleVerdict::kAccepted);
  EXPECT_NEAR(ok.dt, 0.01, 1e-12);
}

TEST(AgentCore, CommandsStayWithinTheBurgerLimits) {
  const auto c = experiment2();
  const rd::AgentCore agent(c, "tb3_0");
  auto state = agent.initial_state();
  auto m = tb3_0_message(0.0);
  double vmax = 0, wmax = 0;
  for (int k = 0; k < 2000; ++k) {
    m.stamp = 0.01 * k;
    m.heading = 0.3 * std::sin(0.01 * k);
    const auto s = agent.step(state, m, m.stamp);
    vmax = std::max(vmax, std::abs(s.command[0]));
    wmax = std::max(wmax, std::abs(s.command[1]));
  }
  EXPECT_LE(vmax, 0.22 + 1e-12);
  EXPECT_LE(wmax, 2.84 + 1e-12);
  EXPECT_GT(vmax, 0.1);  // it does drive towards the bearings
}

TEST(AgentCore, SafetyFilterTakesTheLawsHeadPointAndLimits) {
  auto c = experiment2();
  c.agent.head_offset = 0.08;
  c.agent.limits = {0.2, 2.5};
  c.safety.margin = 0.07;
  c.safety.body_radius = 0.12;
  c.safety.sensor_offset = {-0.032, 0.0};
  const auto p = rd::safety_filter_parameters(c);
  EXPECT_EQ(p.sensor_offset, Eigen::Vector2d(-0.032, 0.0));
  EXPECT_EQ(p.head_offset, 0.08);
  EXPECT_EQ(p.limits.max_linear, 0.2);
  EXPECT_EQ(p.limits.max_angular, 2.5);
  EXPECT_EQ(p.margin, 0.07);
  EXPECT_EQ(p.body_radius, 0.12);
  EXPECT_EQ(p.alpha, c.safety.alpha);
  EXPECT_EQ(p.num_sectors, c.safety.num_sectors);
}

TEST(AgentCore, ThetaHatStateFileRoundTripAndForeignFile) {
  const auto dir = std::filesystem::temp_directory_path() / "rendezvous_theta_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "tb3_0.theta_hat").string();
  rd::save_theta_hat(path, "tb3_0", {0.25, -1.5});
  std::string why;
  const auto th = rd::load_theta_hat(path, "tb3_0", why);
  ASSERT_TRUE(th.has_value());
  EXPECT_EQ((*th)[0], 0.25);
  EXPECT_EQ((*th)[1], -1.5);
  EXPECT_FALSE(rd::load_theta_hat(path, "tb3_1", why).has_value());
  EXPECT_EQ(why, "state file " + path + " belongs to robot 'tb3_0'");
  EXPECT_FALSE(rd::load_theta_hat((dir / "none").string(), "tb3_0", why).has_value());
}

TEST(FleetPlant, StopsARobotWhoseCommandsStop) {
  const auto c = experiment2();
  rd::FleetPlant plant(c);
  plant.set_command(0, {0.2, 0.0}, 0.0);
  double t = 0.0;
  for (; t < 0.45; t += 0.005) plant.step(0.005, t);
  EXPECT_GT(plant.state(0)[3], 0.19);  // lag 0.1 s: ~99% of 0.2 after 0.45 s
  for (; t < 1.5; t += 0.005) plant.step(0.005, t);
  EXPECT_TRUE(plant.stopped(0, t));
  EXPECT_LT(std::abs(plant.state(0)[3]), 1e-3);
  plant.relocate(0, {4, 4, 0});
  EXPECT_EQ(plant.state(0)[0], 4.0);
}

// The deployed chain without middleware: plant -> bearing service -> six agents
// -> plant at 100 Hz with the shipped gains; rendezvous (23) must hold within 30 s.
TEST(DeployedGains, SixBurgersReachRendezvousUnderSaturation) {
  const auto c = experiment2();
  rd::FleetPlant plant(c);
  rd::BearingServiceCore service(c);
  std::vector<rd::AgentCore> agents;
  std::vector<rd::AgentState> states;
  for (const auto& r : c.robots) {
    agents.emplace_back(c, r);
    states.push_back(agents.back().initial_state());
  }
  double t = 0.0, reached = -1.0;
  for (int k = 0; k < 3000 && reached < 0; ++k) {
    for (int s = 0; s < 2; ++s) plant.step(0.005, t + 0.005 * s);
    t += 0.01;
    for (int i = 0; i < 6; ++i) {
      const auto& x = plant.state(i);
      service.on_pose(i, pose_at(t, {x[0], x[1], x[2]}), t, t);
    }
    for (int i = 0; i < 6; ++i) {
      const auto step = agents[i].step(states[i], to_received(c, i, service.measurement(i, t)), t);
      ASSERT_EQ(step.verdict, rd::SampleVerdict::kAccepted);
      plant.set_command(i, step.command, t);
    }
    if (service.status(t).rendezvous) reached = t;
  }
  EXPECT_GT(reached, 0.0);
  EXPECT_LT(reached, 30.0);
  std::cout << "in-process rendezvous at t = " << reached << " s\n";
}

TEST(BearingServiceCore, KeepsItsTrackThroughBadPosesAndReacquiresARelocatedRobot) {
  const auto c = experiment2();
  rd::BearingServiceCore core(c);
  ASSERT_EQ(core.on_pose(0, pose_at(100.0, {1.0, 2.0, 0.0}), 5.0, 100.0), rd::SampleVerdict::kAccepted);
  const Eigen::Vector2d head = core.head_point(0);
  auto tilted = pose_at(100.01, {1.0, 2.0, 0.0});
  tilted.orientation = {0.0, 0.0, 0.0, 0.9};
  EXPECT_EQ(core.on_pose(0, tilted, 5.01, 100.01), rd::SampleVerdict::kNonUnitQuaternion);
  EXPECT_EQ(core.on_pose(0, pose_at(105.0, {1.0, 2.0, 0.0}), 5.01, 100.01),
            rd::SampleVerdict::kFutureStamp);
  EXPECT_EQ(core.on_pose(0, pose_at(100.01, {9.0, 2.0, 0.0}), 5.01, 100.01),
            rd::SampleVerdict::kImpossibleJump);
  EXPECT_EQ(core.head_point(0), head);
  EXPECT_EQ(core.on_pose(0, pose_at(100.02, {1.002, 2.0, 0.0}), 5.02, 100.02),
            rd::SampleVerdict::kAccepted);
  // Put down 8 m away: refused at the first pose there, re-acquired at the second,
  // with no velocity from the jump (a restart: no finite difference).
  EXPECT_EQ(core.on_pose(0, pose_at(100.03, {9.0, 2.0, 0.0}), 5.03, 100.03),
            rd::SampleVerdict::kImpossibleJump);
  EXPECT_EQ(core.on_pose(0, pose_at(100.04, {9.0, 2.0, 0.0}), 5.04, 100.04),
            rd::SampleVerdict::kAccepted);
  EXPECT_NEAR(core.head_point(0)[0], 9.0 + c.agent.head_offset, 1e-12);
  EXPECT_TRUE(core.fresh(0, 5.05));
  EXPECT_EQ(core.on_pose(0, pose_at(100.05, {9.001, 2.0, 0.0}), 5.05, 100.05),
            rd::SampleVerdict::kAccepted);
  core.on_pose(1, pose_at(100.05, {9.5, 2.0, 0.0}), 5.05, 100.05);
  const auto m = core.measurement(0, 5.05);
  for (const auto& nb : m.neighbours) EXPECT_TRUE(nb.g_dot.allFinite() && nb.g_dot.norm() < 1.0);
}

TEST(AgentCore, RefusesStampsOutsideTheWindowUnknownRobotsAndHugeBearings) {
  const auto c = experiment2();
  const rd::AgentCore agent(c, "tb3_0");
  auto state = agent.initial_state();
  auto m = tb3_0_message(1000.0);
  EXPECT_EQ(agent.step(state, m, 1000.0).verdict, rd::SampleVerdict::kAccepted);
  auto bad = m;
  bad.stamp = 1000.0 + c.boundary.max_future + 1.0;
  EXPECT_EQ(agent.step(state, bad, 1000.0).verdict, rd::SampleVerdict::kFutureStamp);
  bad.stamp = 1000.0 - c.boundary.max_age - 1.0;
  EXPECT_EQ(agent.step(state, bad, 1000.0).verdict, rd::SampleVerdict::kOldStamp);
  bad = m;
  bad.robot = "intruder";
  EXPECT_EQ(agent.step(state, bad, 1000.0).verdict, rd::SampleVerdict::kUnknownRobot);
  // Found by fuzz_dds_messages: a huge "bearing" made the law's command non-finite.
  bad = m;
  bad.stamp = 1000.005;
  bad.neighbours[0].g = {1e300, 1e300};
  EXPECT_EQ(agent.step(state, bad, 1000.0).verdict, rd::SampleVerdict::kOutOfRange);
  bad.neighbours[0].g = {1, 0};
  bad.turn_rate = 1e300;
  EXPECT_EQ(agent.step(state, bad, 1000.0).verdict, rd::SampleVerdict::kOutOfRange);
  EXPECT_EQ(state.last_stamp, 1000.0);  // nothing refused moved the state
  m.stamp = 1000.01;
  EXPECT_EQ(agent.step(state, m, 1000.01).verdict, rd::SampleVerdict::kAccepted);
}
