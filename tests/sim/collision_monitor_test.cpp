#include "rendezvous/sim/collision_monitor.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/engine.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous {
namespace {

/// Two unit point masses on the x axis moving towards each other at 1 m/s each, with
/// every bearing off (delta = 10, zero force): they pass through each other (ghost).
SimulationSetup crossing(double r) {
  SimulationSetup s;
  auto model = std::make_shared<PointMassModel>(PointMassParameters{});
  for (int i = 0; i < 2; ++i) {
    RobotSetup rs;
    rs.name = i == 0 ? "left" : "right";
    rs.model = model;
    rs.gains = {1.0, 1.0};
    rs.initial_state.resize(4);
    rs.initial_state << (i == 0 ? -1.0 : 1.0), 0.0, (i == 0 ? 1.0 : -1.0), 0.0;
    rs.initial_theta_hat = Eigen::VectorXd::Zero(1);
    rs.footprint_radius = r;
    s.robots.push_back(rs);
  }
  s.graph = std::make_shared<SensingGraph>(2, std::vector<Edge>{{0, 1}});
  s.isolated = IsolatedPolicy::kZeroForce;
  s.sensing.delta = 10.0;
  s.stop.duration = 2.0;
  s.output.rate_hz = 100.0;
  return s;
}

TEST(CollisionMonitor, GhostsPassingThroughEachOtherAreOneCollision) {
  // |x_0 - x_1| = 2 - 2t < 0.2 for t in (0.9, 1.1): one onset just after 0.9 s, 0.2 s
  // in contact, the centres coincide at t = 1 (clearance -0.2).
  for (const EngineKind kind : {EngineKind::kReference, EngineKind::kAuto}) {
    const RunResult r = run_simulation(crossing(0.1), {.kind = kind});
    const RunSummary& s = r.summary;
    EXPECT_EQ(s.collisions, 1) << r.engine;
    EXPECT_NEAR(s.first_collision_time.value(), 0.9, 1.001e-3);
    EXPECT_NEAR(s.contact_time, 0.2, 2.001e-3);
    ASSERT_EQ(s.collision_pairs.size(), 1u);
    EXPECT_EQ(s.collision_pairs[0].a, 0);
    EXPECT_EQ(s.collision_pairs[0].b, 1);
    EXPECT_EQ(s.collision_pairs[0].onsets, 1);
    EXPECT_NEAR(s.collision_pairs[0].max_penetration, 0.2, 1e-9);
    EXPECT_NEAR(s.min_clearance.value(), -0.2, 1e-9);
    EXPECT_NEAR(s.min_clearance_time.value(), 1.0, 1e-9);
    EXPECT_EQ(s.min_clearance_pair->first, 0);
    // The time series: clearance 2 - 2t - 0.2 at each sample.
    for (const TeamSample& x : r.samples)
      EXPECT_NEAR(x.min_clearance.value(), std::abs(2.0 - 2.0 * x.t) - 0.2, 1e-9) << x.t;
    if (kind == EngineKind::kAuto) EXPECT_EQ(r.engine, "optimised");
  }
}

TEST(CollisionMonitor, CountsEveryOnsetOfEveryPair) {
  // Hand-made states: three bodies on a line, r = 0.1 each.
  SimulationSetup s = crossing(0.1);
  s.robots.push_back(s.robots[0]);
  s.robots[2].name = "third";
  s.graph = std::make_shared<SensingGraph>(3, std::vector<Edge>{{0, 1}, {1, 2}});
  CollisionMonitor m(s);
  auto state = [](double x0, double x1, double x2) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(15);
    y[0] = x0;
    y[5] = x1;
    y[10] = x2;
    return y;
  };
  m.observe(0.0, state(0.0, 1.0, 2.0));    // apart
  m.observe(0.5, state(0.0, 0.15, 2.0));   // 0-1 touch (onset)
  m.observe(1.0, state(0.0, 0.15, 0.3));   // 0-1 still, 1-2 onset
  m.observe(1.5, state(0.0, 1.0, 1.125));  // 0-1 apart, 1-2 still
  m.observe(2.0, state(0.0, 0.1, 3.0));    // 0-1 again
  m.observe(2.5, state(0.0, 0.1, 3.0));
  RunSummary sum;
  m.write(sum);
  EXPECT_EQ(sum.collisions, 3);
  EXPECT_EQ(sum.first_collision_time.value(), 0.5);
  // The team is in contact over the steps ending at 0.5, 1.0, 1.5, 2.0 and 2.5.
  EXPECT_DOUBLE_EQ(sum.contact_time, 2.5);
  ASSERT_EQ(sum.collision_pairs.size(), 2u);
  EXPECT_EQ(sum.collision_pairs[0].onsets, 2);
  EXPECT_DOUBLE_EQ(sum.collision_pairs[0].contact_time, 1.0 + 1.0);
  EXPECT_EQ(sum.collision_pairs[1].a, 1);
  EXPECT_EQ(sum.collision_pairs[1].first_time, 1.0);
  EXPECT_DOUBLE_EQ(sum.collision_pairs[1].contact_time, 1.0);
  EXPECT_NEAR(sum.min_clearance.value(), -0.1, 1e-12);
  EXPECT_EQ(sum.min_clearance_time.value(), 2.0);
  EXPECT_EQ(sum.min_clearance_pair->first, 0);
  EXPECT_EQ(sum.min_clearance_pair->second, 1);
  EXPECT_NEAR(sum.max_penetration, 0.1, 1e-12);
}

TEST(CollisionMonitor, CentresGivenDirectlyGiveTheSameReport) {
  // A ghost run of three point masses on a line, shown as states (observe) and as body
  // centres (observe_centres, the optimised engine's path): the same report, field by
  // field, with contacts, a minimum reached twice (the first is kept) and re-approaches.
  SimulationSetup s = crossing(0.1);
  s.robots.push_back(s.robots[0]);
  s.graph = std::make_shared<SensingGraph>(3, std::vector<Edge>{{0, 1}, {1, 2}});
  CollisionMonitor by_state(s), by_centre(s);
  ASSERT_EQ(by_centre.centre_slice(), 0);
  ASSERT_EQ(by_centre.dim(), 2);
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.01 * k;
    const double x[3] = {std::cos(t), 0.3 * std::sin(2.0 * t), 0.5 - 0.2 * t};
    Eigen::VectorXd y = Eigen::VectorXd::Zero(15);
    std::vector<double> c(6, 0.0);
    for (int i = 0; i < 3; ++i) {
      y[5 * i] = x[i];
      y[5 * i + 1] = 0.01 * i;
      c[2 * i] = x[i];
      c[2 * i + 1] = 0.01 * i;
    }
    by_state.observe(t, y);
    by_centre.observe_centres(t, c);
  }
  RunSummary a, b;
  by_state.write(a);
  by_centre.write(b);
  EXPECT_GT(a.collisions, 3);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.first_collision_time, b.first_collision_time);
  EXPECT_EQ(a.contact_time, b.contact_time);
  EXPECT_EQ(a.max_penetration, b.max_penetration);
  EXPECT_EQ(a.min_clearance, b.min_clearance);
  EXPECT_EQ(a.min_clearance_time, b.min_clearance_time);
  EXPECT_EQ(a.min_clearance_pair, b.min_clearance_pair);
  ASSERT_EQ(a.collision_pairs.size(), b.collision_pairs.size());
  for (std::size_t k = 0; k < a.collision_pairs.size(); ++k) {
    EXPECT_EQ(a.collision_pairs[k].a, b.collision_pairs[k].a);
    EXPECT_EQ(a.collision_pairs[k].b, b.collision_pairs[k].b);
    EXPECT_EQ(a.collision_pairs[k].onsets, b.collision_pairs[k].onsets);
    EXPECT_EQ(a.collision_pairs[k].first_time, b.collision_pairs[k].first_time);
    EXPECT_EQ(a.collision_pairs[k].contact_time, b.collision_pairs[k].contact_time);
    EXPECT_EQ(a.collision_pairs[k].max_penetration, b.collision_pairs[k].max_penetration);
  }
  // Wrong size: one clear error.
  EXPECT_THROW(by_centre.observe_centres(5.0, std::vector<double>(4, 0.0)), std::exception);
}

TEST(CollisionMonitor, UnicycleBodiesAreCentredAtTheCentroid) {
  // Two Burgers facing each other: head points (l = 0.1) 0.1 m apart, centroids 0.3 m.
  const UnicycleModel m(UnicycleParameters::turtlebot3_burger());
  const Eigen::VectorXd a = m.rest_state(Eigen::Vector3d(0.0, 0.0, 0.0));
  const Eigen::VectorXd b = m.rest_state(Eigen::Vector3d(0.3, 0.0, 3.14159265358979));
  EXPECT_NEAR((m.q(a) - m.q(b)).norm(), 0.1, 1e-6);
  EXPECT_NEAR((m.body_centre(a) - m.body_centre(b)).norm(), 0.3, 1e-12);
  EXPECT_EQ(m.default_footprint_radius(), 0.113);
  // A force at the centroid: its component along the heading, no torque.
  const Eigen::VectorXd x = m.rest_state(Eigen::Vector3d(0.0, 0.0, 0.5));
  const Eigen::VectorXd u = m.input_from_body_force(x, Eigen::Vector2d(2.0, 1.0));
  EXPECT_NEAR(u[0], 2.0 * std::cos(0.5) + std::sin(0.5), 1e-15);
  EXPECT_EQ(u[1], 0.0);
}

TEST(CollisionMonitor, BothEnginesReportTheSameOnExperimentOne) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SimulationSetup s = testing::experiment1(seed, 6.0);
    const RunResult ref = run_simulation(s, {.kind = EngineKind::kReference});
    const RunResult opt = run_simulation(s, {.kind = EngineKind::kOptimised});
    s.output.record = false;
    const RunSummary batch = run_simulations(std::span<const SimulationSetup>(&s, 1)).front();
    for (const RunSummary* o : {&opt.summary, &batch}) {
      EXPECT_EQ(o->collisions, ref.summary.collisions) << seed;
      EXPECT_EQ(o->collision_pairs.size(), ref.summary.collision_pairs.size());
      EXPECT_NEAR(o->contact_time, ref.summary.contact_time, 1e-9);
      EXPECT_NEAR(o->min_clearance.value(), ref.summary.min_clearance.value(), 1e-6);
      EXPECT_EQ(o->min_clearance_pair, ref.summary.min_clearance_pair);
    }
  }
}

}  // namespace
}  // namespace rendezvous
