// The realism block of SimulationSetup (docs/realism.md): sensing, actuation,
// plant mismatch and theta_hat projection inside the closed loop.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/sim/sensor_pipeline.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous {
namespace {

using testing::experiment1;

void expect_same_run(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.summary.steps, b.summary.steps);
  EXPECT_EQ(a.summary.rendezvous_time, b.summary.rendezvous_time);
  EXPECT_EQ(a.summary.final_spread, b.summary.final_spread);
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    for (std::size_t i = 0; i < a.samples[k].robots.size(); ++i) {
      ASSERT_EQ(a.samples[k].robots[i].x, b.samples[k].robots[i].x) << "sample " << k;
      ASSERT_EQ(a.samples[k].robots[i].theta_hat, b.samples[k].robots[i].theta_hat);
    }
  }
}

SimulationSetup burger_limits(SimulationSetup s) {
  s.realism.actuation.command = CommandPath::kVelocity;
  s.realism.actuation.max_speed = 0.22;
  s.realism.actuation.max_turn_rate = 2.84;
  return s;
}

TEST(Realism, ZeroNoiseReproducesTheNoiselessRunBitForBit) {
  const SimulationSetup base = experiment1(3, 8.0);
  SimulationSetup s = base;
  s.realism.sensing.noise_std_deg = 0.0;
  s.realism.sensing.bias_std_deg = 0.0;
  s.realism.seed = 12345;
  expect_same_run(Simulator(base).run(), Simulator(s).run());
  // Also on the velocity path with a 50 Hz camera and 100 ms latency.
  SimulationSetup v = burger_limits(base);
  v.realism.sensing.sample_rate_hz = 50;
  v.realism.sensing.latency_s = 0.1;
  SimulationSetup v0 = v;
  v0.realism.sensing.noise_std_deg = 0.0;
  v0.realism.seed = 777;  // no noise: the seed cannot matter
  expect_same_run(Simulator(v).run(), Simulator(v0).run());
  // ... and noise does change the run (the comparison above can fail).
  SimulationSetup vn = v;
  vn.realism.sensing.noise_std_deg = 2.0;
  EXPECT_NE(Simulator(v).run().summary.final_spread, Simulator(vn).run().summary.final_spread);
}

TEST(Realism, PipelineAtEveryStepWithoutErrorsMatchesTheIdealSensorClosely) {
  SimulationSetup base = experiment1(4, 10.0);
  SimulationSetup s = base;
  s.realism.sensing.range = 1e9;  // activates the pipeline; held for one step only
  const RunResult a = Simulator(base).run(), b = Simulator(s).run();
  EXPECT_GT(b.summary.sensor_samples, 9000);
  ASSERT_TRUE(a.summary.rendezvous_time && b.summary.rendezvous_time);
  EXPECT_NEAR(*a.summary.rendezvous_time, *b.summary.rendezvous_time, 0.05);
  EXPECT_FALSE(b.summary.sensing_disconnected);
}

TEST(Realism, SameSeedSameRunOtherSeedOtherNoise) {
  SimulationSetup s = burger_limits(experiment1(5, 6.0));
  s.output.record = false;
  s.realism.sensing.noise_std_deg = 5.0;
  s.realism.sensing.sample_rate_hz = 50;
  s.realism.seed = 1;
  const RunResult a = Simulator(s).run(), b = Simulator(s).run();
  EXPECT_EQ(a.summary.final_spread, b.summary.final_spread);
  s.realism.seed = 2;
  EXPECT_NE(a.summary.final_spread, Simulator(s).run().summary.final_spread);
}

/// A scripted world: robot i moves on a circle of its own.
struct ScriptedWorld {
  std::vector<Eigen::VectorXd> q, qd;
  std::vector<double> heading;
  std::vector<char> active;
  void at(double t, int n, int edges) {
    q.resize(n);
    qd.resize(n);
    heading.assign(n, 0.0);
    active.assign(edges, 1);
    for (int i = 0; i < n; ++i) {
      const double w = 0.3 + 0.1 * i, r = 1.0 + i;
      q[i] = Eigen::Vector2d(r * std::cos(w * t + i), r * std::sin(w * t + i));
      qd[i] = Eigen::Vector2d(-r * w * std::sin(w * t + i), r * w * std::cos(w * t + i));
    }
  }
};

std::vector<std::vector<NeighbourMeasurement>> sized(const SensingGraph& g) {
  std::vector<std::vector<NeighbourMeasurement>> m(g.num_nodes());
  for (int i = 0; i < g.num_nodes(); ++i) m[i].resize(g.degree(i));
  return m;
}

TEST(Realism, LatencyShiftsTheMeasuredBearingsByExactlyTheDelay) {
  const auto graph = testing::six_node_graph();
  SensingRealism noisy;
  noisy.noise_std_deg = 3.0;
  noisy.bias_std_deg = 2.0;
  SensingRealism delayed = noisy;
  const double T = 0.02;
  const int L = 7;
  delayed.latency_s = L * T;
  SensorPipeline now(*graph, noisy, T, 99, 2), late(*graph, delayed, T, 99, 2);
  EXPECT_EQ(late.latency_samples(), L);
  auto m_now = sized(*graph), m_late = sized(*graph);
  std::vector<decltype(m_now)> history;
  ScriptedWorld w;
  for (int k = 0; k < 60; ++k) {
    w.at(k * T, 6, graph->num_edges());
    const SensorWorld world{w.q, w.qd, w.heading, w.active};
    now.sample(k * T, world, m_now);
    late.sample(k * T, world, m_late);
    history.push_back(m_now);
    for (int i = 0; i < 6; ++i) {
      for (std::size_t j = 0; j < m_late[i].size(); ++j) {
        if (k < L) {
          EXPECT_EQ(m_late[i][j].g_ij, Eigen::Vector2d::Zero()) << "nothing arrives before L";
        } else {
          // bit for bit the sample taken L periods earlier, noise included
          ASSERT_EQ(m_late[i][j].g_ij, history[k - L][i][j].g_ij) << "k " << k;
          ASSERT_EQ(m_late[i][j].gd_ij, history[k - L][i][j].gd_ij);
        }
      }
    }
  }
  // and the delayed bearing differs from the current one (the robots move)
  EXPECT_GT((m_late[0][0].g_ij - m_now[0][0].g_ij).norm(), 1e-3);
}

TEST(Realism, EstimatedRateTracksTheExactRateWithoutNoise) {
  const auto graph = testing::six_node_graph();
  SensingRealism exact, est;
  exact.sample_rate_hz = 100;  // activates the pipeline
  est.rate = BearingRateSource::kEstimated;
  est.rate_cutoff_hz = 0.0;
  const double T = 0.001;
  SensorPipeline pe(*graph, exact, T, 1, 2), ps(*graph, est, T, 1, 2);
  auto me = sized(*graph), ms = sized(*graph);
  ScriptedWorld w;
  for (int k = 0; k < 200; ++k) {
    w.at(k * T, 6, graph->num_edges());
    const SensorWorld world{w.q, w.qd, w.heading, w.active};
    pe.sample(k * T, world, me);
    ps.sample(k * T, world, ms);
  }
  for (int i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < me[i].size(); ++j)
      EXPECT_NEAR((me[i][j].gd_ij - ms[i][j].gd_ij).norm(), 0.0, 2e-3 * me[i][j].gd_ij.norm() + 1e-3);
}

TEST(Realism, FieldOfViewHidesNeighboursBehindTheRobot) {
  const SensingGraph graph(2, {{0, 1}});
  SensingRealism s;
  s.fov_deg = 90.0;
  SensorPipeline p(graph, s, 0.01, 1, 2);
  auto m = sized(graph);
  std::vector<Eigen::VectorXd> q{Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0)};
  std::vector<Eigen::VectorXd> qd{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::vector<double> heading{0.0, 0.0};  // robot 1 faces away from robot 0
  std::vector<char> active{1};
  const SensorSampleReport r = p.sample(0.0, {q, qd, heading, active}, m);
  EXPECT_EQ(m[0][0].g_ij, Eigen::Vector2d(1, 0));
  EXPECT_EQ(m[1][0].g_ij, Eigen::Vector2d::Zero());
  EXPECT_EQ(r.components, 1);  // one end sees the other
  heading[0] = M_PI;
  EXPECT_EQ(p.sample(0.01, {q, qd, heading, active}, m).components, 2);
}

TEST(Realism, RangeLimitThatDisconnectsTheGraphIsDetectedAndRecorded) {
  // A path 0 - 1 - 2 with the last link 3 m long and a 2 m range.
  auto model = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  SimulationSetup s;
  const double xs[] = {0.0, 1.5, 4.5};
  for (int i = 0; i < 3; ++i) {
    RobotSetup r;
    r.name = "r" + std::to_string(i);
    r.model = model;
    r.initial_state = model->rest_state(Eigen::Vector3d(xs[i], 0.0, 0.0));
    r.initial_theta_hat = Eigen::VectorXd::Zero(2);
    s.robots.push_back(r);
  }
  s.graph = std::make_shared<SensingGraph>(3, std::vector<Edge>{{0, 1}, {1, 2}});
  s.stop.duration = 3.0;
  s = burger_limits(s);
  s.realism.sensing.sample_rate_hz = 20;
  s.realism.sensing.range = 2.0;
  const RunResult r = Simulator(s).run();
  EXPECT_TRUE(r.summary.sensing_disconnected);
  ASSERT_TRUE(r.summary.first_disconnected_time);
  EXPECT_EQ(*r.summary.first_disconnected_time, 0.0);
  EXPECT_EQ(r.summary.max_sensing_components, 2);
  EXPECT_NEAR(r.summary.disconnected_duration, 3.05, 1e-9);  // 61 samples of 0.05 s
  EXPECT_FALSE(r.summary.rendezvous_at_end);
  // With a 4 m range the same team stays connected.
  s.realism.sensing.range = 4.0;
  const RunResult ok = Simulator(s).run();
  EXPECT_FALSE(ok.summary.sensing_disconnected);
  EXPECT_EQ(ok.summary.max_sensing_components, 1);
}

TEST(Realism, VelocityPathNeverExceedsTheBurgerLimitsAndStillMeets) {
  SimulationSetup s = burger_limits(experiment1(2, 40.0));
  s.stop.rendezvous_hold_s = 1.0;
  const RunResult r = Simulator(s).run();
  EXPECT_TRUE(r.summary.rendezvous_at_end);
  for (const TeamSample& t : r.samples)
    for (const RobotSample& rs : t.robots) {
      ASSERT_LE(std::abs(*rs.v), 0.22);
      ASSERT_LE(std::abs(*rs.omega), 2.84);
    }
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(r.summary.peak_linear_speed[i], 0.22);
    EXPECT_LE(r.summary.peak_angular_speed[i], 2.84);
  }
  // the limits are active: the unsaturated law goes far beyond them
  const RunResult free = Simulator(experiment1(2, 5.0)).run();
  double peak = 0;
  for (double v : free.summary.peak_linear_speed) peak = std::max(peak, v);
  EXPECT_GT(peak, 1.0);
}

TEST(Realism, ForcePathSaturatesForceTorqueAndSpeed) {
  SimulationSetup s = experiment1(6, 6.0);
  s.realism.actuation.max_force = 0.5;
  s.realism.actuation.max_torque = 0.02;
  s.realism.actuation.max_speed = 0.3;
  s.realism.actuation.max_turn_rate = 2.0;
  s.output.rate_hz = 100;
  const RunResult r = Simulator(s).run();
  ASSERT_EQ(r.summary.status, RunStatus::kOk);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(r.summary.peak_input[i][0], 0.5);
    EXPECT_LE(r.summary.peak_input[i][1], 0.02);
    EXPECT_LE(r.summary.peak_linear_speed[i], 0.3);
    EXPECT_LE(r.summary.peak_angular_speed[i], 2.0);
  }
  bool saturated = false;
  for (const TeamSample& t : r.samples)
    for (const RobotSample& rs : t.robots) {
      ASSERT_LE(std::abs(rs.u[0]), 0.5);
      ASSERT_LE(std::abs(rs.u[1]), 0.02);
      saturated = saturated || std::abs(rs.u[0]) == 0.5;
    }
  EXPECT_TRUE(saturated);
}

TEST(Realism, AllDropoutsWithAbsentPolicyLeaveTheTeamWhereItStarted) {
  SimulationSetup s = burger_limits(experiment1(7, 2.0));
  s.realism.sensing.dropout_probability = 1.0;
  s.realism.sensing.dropout = DropoutPolicy::kAbsent;
  s.realism.sensing.sample_rate_hz = 50;
  const RunResult r = Simulator(s).run();
  EXPECT_EQ(r.samples.front().spread, r.samples.back().spread);
  for (double v : r.summary.peak_linear_speed) EXPECT_EQ(v, 0.0);
}

TEST(Realism, ThetaProjectionKeepsTheEstimateInItsBox) {
  SimulationSetup s = burger_limits(experiment1(2, 15.0));
  s.realism.projection.enabled = true;
  s.realism.projection.bounds = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 0.5)};
  const RunResult r = Simulator(s).run();
  for (const TeamSample& t : r.samples)
    for (const RobotSample& rs : t.robots) {
      ASSERT_GE(rs.theta_hat.minCoeff(), 0.0);
      ASSERT_LE(rs.theta_hat[0], 2.0);
      ASSERT_LE(rs.theta_hat[1], 0.5);
    }
  // without projection this run's estimate leaves the box
  SimulationSetup off = s;
  off.realism.projection.enabled = false;
  double mx = 0;
  for (double v : Simulator(off).run().summary.max_theta_hat_norm) mx = std::max(mx, v);
  EXPECT_GT(mx, 2.1);
}

TEST(Realism, PlantMismatchChangesTheRunAndRendezvousSurvivesIt) {
  SimulationSetup s = experiment1(8, 20.0);
  s.stop.rendezvous_hold_s = 1.0;
  s.realism.plant.mass_scale = 1.5;
  s.realism.plant.linear_friction = 0.5;
  s.realism.plant.angular_friction = 0.005;
  s.realism.plant.linear_offset = 0.01;
  const RunResult r = Simulator(s).run();
  EXPECT_TRUE(r.summary.rendezvous_at_end);
  EXPECT_NE(r.summary.final_spread, Simulator(experiment1(8, 20.0)).run().summary.final_spread);
}

void expect_message(SimulationSetup s, const std::string& message) {
  try {
    Simulator{s};
    ADD_FAILURE() << "no error for " << message;
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(Realism, BadSettingsGiveOneClearError) {
  SimulationSetup s = experiment1(1, 1.0);
  SimulationSetup b = s;
  b.realism.sensing.noise_std_deg = -1.0;
  expect_message(b, "realism.sensing.noise_std_deg: must be >= 0, got -1");
  b = s;
  b.realism.sensing.latency_s = 0.0015;
  expect_message(b,
                 "realism.sensing.latency_s: 0.0015 s is not a whole number of sensor "
                 "periods (0.001 s, i.e. 1 / sample_rate_hz or the integrator step); use a "
                 "multiple such as 0.002 s");
  b = s;
  b.realism.sensing.dropout_probability = 1.5;
  expect_message(b, "realism.sensing.dropout_probability: must be in [0, 1], got 1.5");
  b = s;
  b.realism.actuation.max_speed = 0.0;
  expect_message(b, "realism.actuation.max_speed: must be > 0, got 0");
  b = testing::point_masses(3, 1, 0.1, 1.0);
  b.realism.actuation.command = CommandPath::kVelocity;
  expect_message(b,
                 "realism.actuation / realism.plant: supported for unicycle robots only, "
                 "robots[0] is point_mass");
}

}  // namespace
}  // namespace rendezvous
