#include "rendezvous/sim/simulator.hpp"

#include <cmath>
#include <iostream>
#include <limits>

#include <gtest/gtest.h>

#include "rendezvous/control/adaptive_law.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/underwater_vehicle.hpp"
#include "sim/sim_fixtures.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using rendezvous::testing::throws_with;

bool all_finite(const RunResult& r) {
  for (const TeamSample& s : r.samples) {
    if (!std::isfinite(s.total_distance) || !std::isfinite(s.V.total)) return false;
    for (const RobotSample& rs : s.robots)
      if (!rs.x.allFinite() || !rs.tau.allFinite() || !rs.theta_hat.allFinite()) return false;
  }
  return true;
}

TEST(Simulator, Experiment1ReachesRendezvous) {
  const RunResult r = Simulator(testing::experiment1(1, 15.0)).run();
  EXPECT_EQ(r.summary.status, RunStatus::kOk);
  EXPECT_TRUE(r.summary.rendezvous_reached);
  ASSERT_TRUE(r.summary.rendezvous_time.has_value());
  EXPECT_GT(*r.summary.rendezvous_time, 0.0);
  EXPECT_TRUE(r.summary.rendezvous_at_end);
  // NOTES: the total distance settles below |E| delta once every edge is off.
  EXPECT_LE(r.summary.final_total_distance, 8 * 0.6);
  EXPECT_TRUE(all_finite(r));
}

// The closed loop's V of (7) obeys (8): dV/dt = -sum(k_c |s|^2 + |qd_r|^2) while every
// bearing is the ideal one (all edges active). Checked against a fourth-order central
// difference of the recorded V (error O(h^4); a plain central difference is O(h^2) and
// too coarse for the Burger's fast turning), for each model family.
void expect_lyapunov_rate_matches(SimulationSetup s) {
  s.integrator.kind = IntegratorKind::kDormandPrince54;
  s.integrator.rtol = 1e-12;
  s.integrator.atol = 1e-13;
  s.integrator.max_step = 2.5e-4;
  s.output.rate_hz = 4000.0;
  const RunResult r = Simulator(s).run();
  const int edges = s.graph->num_edges();
  int checked = 0;
  for (std::size_t k = 2; k + 2 < r.samples.size(); ++k) {
    bool all_active = true;
    for (std::size_t m = k - 2; m <= k + 2; ++m) all_active &= r.samples[m].active_edges == edges;
    if (!all_active) break;
    const double h = r.samples[k + 1].t - r.samples[k].t;
    const double fd = (-r.samples[k + 2].V.total + 8.0 * r.samples[k + 1].V.total -
                       8.0 * r.samples[k - 1].V.total + r.samples[k - 2].V.total) /
                      (12.0 * h);
    const double v_dot = r.samples[k].V_dot;
    EXPECT_NEAR(fd, v_dot, 1e-5 * (1.0 + std::abs(v_dot))) << "t = " << r.samples[k].t;
    EXPECT_LE(v_dot, 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_TRUE(r.summary.lyapunov_nonincreasing) << r.summary.lyapunov_max_increase;
}

TEST(Simulator, LyapunovRateMatchesEquation8ForPointMasses) {
  expect_lyapunov_rate_matches(testing::point_masses(5, 3, 1e-3, 0.5));
}

TEST(Simulator, LyapunovRateMatchesEquation8ForUnicycles) {
  SimulationSetup s = testing::experiment1(4, 0.1);
  s.sensing.delta = 0.05;
  for (RobotSetup& r : s.robots) r.initial_theta_hat = Eigen::Vector2d(0.5, 2.0);
  expect_lyapunov_rate_matches(s);
}

// Four two-link arms at rest on a ring, delta = 1e-3.
SimulationSetup four_arms(double duration) {
  SimulationSetup s;
  const auto arm = std::make_shared<TwoLinkArmModel>(TwoLinkArmParameters{});
  const Eigen::Vector2d poses[] = {{0.0, 0.5}, {1.0, -0.5}, {-0.5, 1.2}, {0.7, 1.0}};
  for (int i = 0; i < 4; ++i) {
    s.robots.push_back({"arm" + std::to_string(i),
                        arm,
                        {3.0, 0.2},
                        arm->rest_state(poses[i]),
                        Eigen::VectorXd::Zero(arm->num_params())});
  }
  s.graph = std::make_shared<SensingGraph>(4, std::vector<Edge>{{0, 1}, {1, 2}, {2, 3}, {3, 0}});
  s.sensing.delta = 1e-3;
  s.stop.duration = duration;
  return s;
}

TEST(Simulator, LyapunovRateMatchesEquation8ForTwoLinkArms) {
  expect_lyapunov_rate_matches(four_arms(0.2));
}

TEST(Simulator, LyapunovRateMatchesEquation8ForUnderwaterVehicles) {
  // Damping and trim enter (1) through G and are estimated like the masses: (8) holds.
  SimulationSetup s;
  const auto rov =
      std::make_shared<UnderwaterVehicleModel>(UnderwaterVehicleParameters::bluerov2_heavy());
  const Eigen::Vector3d poses[] = {{0.0, 0.0, -1.0},
                                   {3.0, 1.0, -2.0},
                                   {1.0, 4.0, -0.5},
                                   {-2.0, 2.0, -3.0}};
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd theta_hat = Eigen::VectorXd::Constant(rov->num_params(), 5.0);
    s.robots.push_back(
        {"rov" + std::to_string(i), rov, {20.0, 10.0}, rov->rest_state(poses[i]), theta_hat});
  }
  s.graph = std::make_shared<SensingGraph>(4, std::vector<Edge>{{0, 1}, {1, 2}, {2, 3}, {3, 0}});
  s.sensing.delta = 1e-3;
  s.stop.duration = 0.3;
  expect_lyapunov_rate_matches(s);
}

// AdaptiveLaw behind a law type the simulator does not know: its per-step Lyapunov
// check then evaluates the whole law, not only bearing_references().
class OpaqueAdaptiveLaw final : public ControlLaw {
 public:
  OpaqueAdaptiveLaw(std::shared_ptr<const RobotModel> model, ControllerGains gains)
      : ControlLaw(model), law_(std::move(model), gains) {}

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& x,
                              std::span<const NeighbourMeasurement> neighbours,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override {
    return law_.compute(x, neighbours, theta_hat);
  }
  std::string do_name() const override { return "opaque adaptive"; }
  AdaptiveLaw law_;
};

// The per-step check of V (7) from the references of (5) alone equals the check from
// the full law, bit for bit, for every model family. A coarse RK4 step makes V rise
// on some steps, so lyapunov_max_increase is a value, not its default 0.
TEST(Simulator, LyapunovCheckFromTheReferencesEqualsTheFullLaw) {
  std::vector<SimulationSetup> setups;
  setups.push_back(testing::point_masses(6, 2, 1e-3, 2.0));
  setups.push_back(testing::experiment1(4, 2.0));
  setups.push_back(four_arms(2.0));
  {
    SimulationSetup s;
    const auto rov =
        std::make_shared<UnderwaterVehicleModel>(UnderwaterVehicleParameters::bluerov2_heavy());
    const Eigen::Vector3d poses[] = {{0.0, 0.0, -1.0}, {3.0, 1.0, -2.0}, {1.0, 4.0, -0.5}};
    for (int i = 0; i < 3; ++i)
      s.robots.push_back({"rov" + std::to_string(i),
                          rov,
                          {20.0, 10.0},
                          rov->rest_state(poses[i]),
                          Eigen::VectorXd::Constant(rov->num_params(), 5.0)});
    s.graph = std::make_shared<SensingGraph>(3, std::vector<Edge>{{0, 1}, {1, 2}, {2, 0}});
    s.sensing.delta = 1e-3;
    s.stop.duration = 2.0;
    setups.push_back(s);
  }
  int rising = 0;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    SimulationSetup s = setups[k];
    s.integrator.kind = IntegratorKind::kRk4;
    s.integrator.step = 0.1;
    s.output.record = false;
    SimulationSetup opaque = s;
    for (RobotSetup& r : opaque.robots) r.law = std::make_shared<OpaqueAdaptiveLaw>(r.model, r.gains);
    const RunSummary a = Simulator(s).run().summary;
    const RunSummary b = Simulator(opaque).run().summary;
    EXPECT_EQ(a.lyapunov_nonincreasing, b.lyapunov_nonincreasing) << "setup " << k;
    EXPECT_EQ(a.lyapunov_max_increase, b.lyapunov_max_increase) << "setup " << k;
    EXPECT_EQ(a.final_total_distance, b.final_total_distance) << "setup " << k;
    rising += a.lyapunov_max_increase > 0.0 ? 1 : 0;
    std::cout << "setup " << k << ": max increase " << a.lyapunov_max_increase << "\n";
  }
  EXPECT_GE(rising, 2);
}

TEST(Simulator, PointMassesWithTinyDeltaKeepVNonIncreasingUntilTheFirstSwitch) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SimulationSetup s = testing::point_masses(6, seed, 1e-3, 6.0);
    s.integrator.kind = IntegratorKind::kDormandPrince54;
    s.integrator.rtol = 1e-9;
    s.integrator.atol = 1e-12;
    s.output.rate_hz = 200.0;
    const RunResult r = Simulator(s).run();
    ASSERT_EQ(r.summary.status, RunStatus::kOk) << r.summary.message;
    // Step by step, over every step with all edges active and none switching.
    EXPECT_TRUE(r.summary.lyapunov_nonincreasing)
        << "seed " << seed << " max increase " << r.summary.lyapunov_max_increase;
    // And on the recorded series up to the first switch-off.
    ASSERT_TRUE(r.summary.first_switch_off_time.has_value());
    double previous = std::numeric_limits<double>::infinity();
    int checked = 0;
    for (const TeamSample& sample : r.samples) {
      if (sample.t >= *r.summary.first_switch_off_time) break;
      EXPECT_LE(sample.V.total, previous + 1e-9 * std::abs(previous))
          << "seed " << seed << " t " << sample.t;
      previous = sample.V.total;
      ++checked;
    }
    EXPECT_GT(checked, 20);
    for (double norm : r.summary.max_theta_hat_norm) EXPECT_LT(norm, 10.0);  // bounded (Theorem 1)
    EXPECT_TRUE(all_finite(r));
  }
}

TEST(Simulator, Rk4AndDormandPrinceAgree) {
  SimulationSetup s = testing::point_masses(6, 2, 0.3, 3.0);
  s.integrator.step = 1e-4;
  const RunResult fine = Simulator(s).run();
  s.integrator.kind = IntegratorKind::kDormandPrince54;
  s.integrator.rtol = 1e-9;
  s.integrator.atol = 1e-11;
  const RunResult adaptive = Simulator(s).run();
  ASSERT_EQ(fine.samples.size(), adaptive.samples.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < fine.samples.size(); ++k)
    for (std::size_t i = 0; i < s.robots.size(); ++i)
      worst = std::max(worst, (fine.samples[k].robots[i].q - adaptive.samples[k].robots[i].q).norm());
  // The tolerance comes from the convergence study in docs/simulator.md.
  EXPECT_LT(worst, 1e-3);
}

TEST(Simulator, SameSetupGivesBitIdenticalResults) {
  const SimulationSetup s = testing::experiment1(9, 5.0);
  const RunResult a = Simulator(s).run(), b = Simulator(s).run();
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].V.total, b.samples[k].V.total);
    for (std::size_t i = 0; i < s.robots.size(); ++i)
      EXPECT_EQ(a.samples[k].robots[i].x, b.samples[k].robots[i].x);
  }
  EXPECT_EQ(a.summary.steps, b.summary.steps);
}

TEST(Simulator, RelocationEventLosesAndRegainsRendezvous) {
  SimulationSetup s = testing::experiment1(2, 40.0);
  s.events.push_back({20.0, 5, Eigen::Vector3d(4.0, 4.0, 0.0)});
  const RunResult r = Simulator(s).run();
  ASSERT_EQ(r.summary.events.size(), 1u);
  EXPECT_LT(*r.summary.rendezvous_time, 20.0);
  EXPECT_TRUE(r.summary.events[0].lost);
  ASSERT_TRUE(r.summary.events[0].regained_time.has_value());
  EXPECT_GT(*r.summary.events[0].regained_time, 20.0);
  // The relocated robot is at rest at the new pose right after the event.
  for (const TeamSample& sample : r.samples) {
    if (sample.t == 20.0) {
      const RobotSample& moved = sample.robots[5];
      EXPECT_EQ(moved.x.head(3), Eigen::Vector3d(4.0, 4.0, 0.0));
      EXPECT_EQ(moved.x.tail(2), Eigen::Vector2d::Zero());
    }
  }
}

TEST(Simulator, StopsOnceRendezvousHeld) {
  SimulationSetup s = testing::experiment1(3, 60.0);
  s.stop.rendezvous_hold_s = 2.0;
  const RunResult r = Simulator(s).run();
  EXPECT_TRUE(r.summary.rendezvous_at_end);
  EXPECT_LT(r.summary.end_time, 60.0);
}

TEST(Simulator, SampledControllerReachesRendezvous) {
  SimulationSetup s = testing::experiment1(5, 20.0);
  s.controller.mode = ControllerTiming::kSampled;
  s.controller.rate_hz = 100.0;
  const RunResult r = Simulator(s).run();
  EXPECT_EQ(r.summary.status, RunStatus::kOk);
  EXPECT_TRUE(r.summary.rendezvous_reached);
  EXPECT_TRUE(all_finite(r));
}

TEST(Simulator, SampledControllerHoldsTheInputBetweenTicks) {
  SimulationSetup s = testing::point_masses(3, 1, 0.1, 0.2);
  s.controller.mode = ControllerTiming::kSampled;
  s.controller.rate_hz = 10.0;  // ticks at 0, 0.1, 0.2 s
  s.output.rate_hz = 100.0;
  const RunResult r = Simulator(s).run();
  for (const TeamSample& sample : r.samples) {
    if (sample.t > 0.0 && sample.t < 0.1 - 1e-9) {
      EXPECT_EQ(sample.robots[0].u, r.samples[0].robots[0].u) << "t = " << sample.t;
    }
  }
}

TEST(Simulator, IdealLawIsRefusedByDefault) {
  SimulationSetup s = testing::experiment1(1, 5.0);
  s.sensing.delta = 0.0;
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { Simulator{s}; }, "singular where robots meet"));
}

TEST(Simulator, IdealLawWithStopPolicyStopsAtCoincidenceWithoutNaN) {
  SimulationSetup s = testing::point_masses(4, 1, 0.0, 20.0);
  s.sensing.coincidence = CoincidencePolicy::kStop;
  const RunResult r = Simulator(s).run();
  EXPECT_EQ(r.summary.status, RunStatus::kCoincidence);
  EXPECT_NE(r.summary.message.find("where the ideal bearing (2) is singular"), std::string::npos);
  ASSERT_TRUE(r.summary.failed_time.has_value());
  EXPECT_LT(*r.summary.failed_time, 20.0);
  EXPECT_TRUE(all_finite(r));
}

TEST(Simulator, IdealLawWithMergePolicyNeverProducesNaN) {
  SimulationSetup s = testing::point_masses(4, 1, 0.0, 20.0);
  s.sensing.coincidence = CoincidencePolicy::kMerge;
  const RunResult r = Simulator(s).run();
  EXPECT_NE(r.summary.status, RunStatus::kCoincidence);
  EXPECT_TRUE(all_finite(r));
  if (r.summary.status == RunStatus::kOk) EXPECT_TRUE(r.summary.rendezvous_reached);
}

TEST(Simulator, CoincidentStartIsHandled) {
  SimulationSetup s = testing::point_masses(3, 1, 0.2, 5.0);
  s.robots[1].initial_state = s.robots[0].initial_state;
  const RunResult practical = Simulator(s).run();
  EXPECT_EQ(practical.summary.status, RunStatus::kOk);
  EXPECT_TRUE(all_finite(practical));
  s.sensing.delta = 0.0;
  s.sensing.coincidence = CoincidencePolicy::kStop;
  const RunResult stopped = Simulator(s).run();
  EXPECT_EQ(stopped.summary.status, RunStatus::kCoincidence);
  EXPECT_EQ(*stopped.summary.failed_time, 0.0);
  EXPECT_TRUE(all_finite(stopped));
}

TEST(Simulator, DivergenceIsDetectedAndReported) {
  SimulationSetup s = testing::experiment1(1, 5.0);
  s.stop.divergence_bound = 2.6;  // the team starts inside |x| <= 2.5 and must move out
  s.robots[2].initial_theta_hat = Eigen::Vector2d(-40.0, -40.0);  // drives robot tb3_2 away
  const RunResult r = Simulator(s).run();
  EXPECT_EQ(r.summary.status, RunStatus::kDiverged);
  ASSERT_TRUE(r.summary.failed_robot.has_value());
  EXPECT_NE(r.summary.message.find("diverged at t = "), std::string::npos);
  EXPECT_TRUE(all_finite(r));
}

TEST(Simulator, ValuesThatOverflowDuringTheRunEndItAsDivergedWithItsOutputs) {
  for (const auto& [name, yaml] : testing::overflowing_scenarios()) {
    SCOPED_TRACE(name);
    const Scenario sc = parse_scenario_text(yaml);
    RunResult r;
    ASSERT_NO_THROW(r = Simulator(sc.setup).run());
    EXPECT_EQ(r.summary.status, RunStatus::kDiverged) << r.summary.message;
    EXPECT_FALSE(r.summary.message.empty());
    // Not yet held: with a weight or noise of 1e308 the force overflows at t = 0, so
    // no sample is recorded; with drag 1e308 a recorded sample holds an infinite
    // force (issue 15 follow-up).
  }
}

TEST(Simulator, RejectsBadSetupsNamingTheField) {
  SimulationSetup s = testing::experiment1(1, 5.0);
  s.robots[3].gains.k_c = -1.0;
  EXPECT_TRUE(
      throws_with<InvalidArgument>([&] { Simulator{s}; }, "robots[3].gains.k_c: must be > 0, got -1"));
  s = testing::experiment1(1, 5.0);
  s.events.push_back({1.0, 9, Eigen::Vector3d::Zero()});
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { Simulator{s}; }, "events[0].robot: out of range"));
  s = testing::experiment1(1, 5.0);
  s.robots[0].initial_theta_hat = Eigen::VectorXd::Zero(3);
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { Simulator{s}; },
                                           "robots[0].theta_hat: expected 2 entries, got 3"));
}

}  // namespace
}  // namespace rendezvous
