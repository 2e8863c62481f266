#include "rendezvous/sim/collision_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <memory>
#include <random>
#include <string>
#include <utility>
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

/// The report of docs/bodies.md written as plainly as possible: every pair at every time
/// seen, the gap as |c_j - c_i| - r_i - r_j with the coordinates summed in order.
struct AllPairsReport {
  std::map<std::pair<int, int>, CollisionPair> pairs;
  std::vector<std::pair<int, int>> touching;
  long collisions = 0;
  std::optional<double> first;
  double contact_time = 0.0, max_penetration = 0.0;
  int min_i = -1, min_j = -1;
  double min_gap = 0.0, min_time = 0.0;
  bool seen = false;
  double t_last = 0.0;

  void observe(double t, const std::vector<double>& c, const std::vector<double>& r, int dim) {
    const int n = static_cast<int>(r.size());
    const double dt = seen ? t - t_last : 0.0;
    std::vector<std::pair<int, int>> now;
    int bi = -1, bj = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        double d2 = 0.0;
        for (int k = 0; k < dim; ++k) {
          const double e =
              c[static_cast<std::size_t>(j * dim + k)] - c[static_cast<std::size_t>(i * dim + k)];
          d2 += e * e;
        }
        const double gap =
            std::sqrt(d2) - r[static_cast<std::size_t>(i)] - r[static_cast<std::size_t>(j)];
        if (gap < best) {
          best = gap;
          bi = i;
          bj = j;
        }
        if (gap < 0.0) {
          now.push_back({i, j});
          CollisionPair& p = pairs[{i, j}];
          if (std::find(touching.begin(), touching.end(), std::make_pair(i, j)) == touching.end()) {
            if (p.onsets == 0) {
              p.a = i;
              p.b = j;
              p.first_time = t;
            }
            ++p.onsets;
            ++collisions;
            if (!first) first = t;
          }
          p.contact_time += dt;
          p.max_penetration = std::max(p.max_penetration, -gap);
          max_penetration = std::max(max_penetration, -gap);
        }
      }
    if (!now.empty()) contact_time += dt;
    if (bi >= 0 && (!seen || best < min_gap || min_i < 0)) {
      min_i = bi;
      min_j = bj;
      min_gap = best;
      min_time = t;
    }
    touching = now;
    seen = true;
    t_last = t;
  }
};

SimulationSetup bodies_of(const std::vector<double>& radii, int dim) {
  SimulationSetup s;
  auto model = std::make_shared<PointMassModel>(PointMassParameters{.dim = dim});
  for (std::size_t i = 0; i < radii.size(); ++i) {
    RobotSetup rs;
    rs.name = "b" + std::to_string(i);
    rs.model = model;
    rs.initial_state = Eigen::VectorXd::Zero(2 * dim);
    rs.initial_theta_hat = Eigen::VectorXd::Zero(1);
    rs.footprint_radius = radii[i];
    s.robots.push_back(rs);
  }
  s.graph = std::make_shared<SensingGraph>(static_cast<int>(radii.size()), std::vector<Edge>{},
                                           SensingGraphOptions{.allow_disconnected = true});
  return s;
}

void expect_same_report(const CollisionMonitor& m, const AllPairsReport& o, const std::string& what) {
  RunSummary s;
  m.write(s);
  EXPECT_EQ(s.collisions, o.collisions) << what;
  EXPECT_EQ(s.first_collision_time, o.first) << what;
  EXPECT_EQ(s.contact_time, o.contact_time) << what;
  EXPECT_EQ(s.max_penetration, o.max_penetration) << what;
  ASSERT_EQ(s.collision_pairs.size(), o.pairs.size()) << what;
  std::size_t k = 0;
  for (const auto& [key, p] : o.pairs) {
    const CollisionPair& q = s.collision_pairs[k++];
    EXPECT_EQ(q.a, p.a) << what;
    EXPECT_EQ(q.b, p.b) << what;
    EXPECT_EQ(q.onsets, p.onsets) << what;
    EXPECT_EQ(q.first_time, p.first_time) << what;
    EXPECT_EQ(q.contact_time, p.contact_time) << what;
    EXPECT_EQ(q.max_penetration, p.max_penetration) << what;
  }
  ASSERT_TRUE(s.min_clearance.has_value()) << what;
  EXPECT_EQ(*s.min_clearance, o.min_gap) << what;
  EXPECT_EQ(*s.min_clearance_time, o.min_time) << what;
  EXPECT_EQ(s.min_clearance_pair->first, o.min_i) << what;
  EXPECT_EQ(s.min_clearance_pair->second, o.min_j) << what;
}

TEST(CollisionMonitor, StepByStepReportEqualsEveryPairAtEveryStep) {
  // Teams small (every pair) and large (the grid, candidate pairs between full passes),
  // planar and spatial, in motions that exercise the candidate pairs' displacement
  // budget: a steady contraction towards one point (all bodies end at the same point),
  // a steady drift with one fast body crossing the team, random jumps of varying size,
  // a lattice whose neighbours just touch (gap exactly 0, then -0 and +0 again), and
  // steps with no motion; a dense team in contact from t = 0 drifting slowly (candidate
  // passes with contacts: every candidate not shown apart by its squared distance gets
  // its gap), and a sparse team contracting slowly (a new minimum clearance at most
  // steps: candidates whose squared distance shows a gap >= the minimum are skipped).
  // The report must equal AllPairsReport's bit for bit.
  std::mt19937_64 rng(1224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int cases = 0;
  for (const int dim : {2, 3})
    for (const int n : {5, 8, 9, 40, 300})
      for (int motion = 0; motion < 6; ++motion) {
        std::vector<double> radii(static_cast<std::size_t>(n));
        for (double& r : radii) r = motion == 3 ? 0.5 : 0.05 + 0.1 * std::abs(u(rng));
        const SimulationSetup setup = bodies_of(radii, dim);
        CollisionMonitor m(setup);
        AllPairsReport o;
        std::vector<double> c0(static_cast<std::size_t>(n * dim)), c = c0, v = c0;
        const int side = static_cast<int>(std::ceil(std::pow(n, 1.0 / dim)));
        for (int i = 0; i < n; ++i)
          for (int k = 0, rest = i; k < dim; ++k, rest /= side) {
            const auto at = static_cast<std::size_t>(i * dim + k);
            // lattice of pitch 1: neighbours at distance exactly 2 r = 1 touch
            c0[at] = motion == 3   ? static_cast<double>(rest % side)
                     : motion == 4 ? 0.3 * u(rng) * std::cbrt(n)  // dense: contacts from t = 0
                                   : 3.0 * u(rng) * std::cbrt(n);
            v[at] = u(rng);
          }
        for (int step = 0; step <= 120; ++step) {
          const double t = 1e-3 * step;
          for (std::size_t a = 0; a < c.size(); ++a) {
            switch (motion) {
              case 0: c[a] = c0[a] * std::max(0.0, 1.0 - step / 100.0); break;  // to one point
              case 1:
                c[a] =
                    c0[a] + 0.01 * step * v[a] + (a < static_cast<std::size_t>(dim) ? 0.5 * step : 0.0);
                break;
              case 2: c[a] = c0[a] + (step % 17 == 0 ? 0.3 : 0.002 * step) * u(rng); break;
              case 3: c[a] = c0[a] + (step % 30 < 10 ? 0.0 : 1e-3 * (step % 30 - 10) * v[a]); break;
              case 4: c[a] = c0[a] + 1e-4 * step * v[a]; break;    // in contact, slowly
              default: c[a] = c0[a] * (1.0 - 2e-3 * step); break;  // closing in slowly
            }
          }
          if (step % 11 == 5) {  // a repeated time: the same centres again
            m.observe_centres(t, c);
            o.observe(t, c, radii, dim);
          }
          m.observe_centres(t, c);
          o.observe(t, c, radii, dim);
        }
        expect_same_report(m, o,
                           "dim " + std::to_string(dim) + ", n " + std::to_string(n) + ", motion " +
                               std::to_string(motion));
        ++cases;
      }
  EXPECT_EQ(cases, 60);
}

TEST(CollisionMonitor, InnerStepsInOneCallEqualEveryPairAtEveryStep) {
  // An engine's bursts (src/fast/fast_simulator.cpp): for a step in which the centres
  // moved, observe_centres(); for a run of steps where they stay put, one
  // observe_same_centres(times) call. AllPairsReport is shown every time, one by one;
  // the contact times (sums of the steps, each added in turn) must agree bit for bit.
  // Dense teams, small (the every-pair loop of observe_small) and binned, so pairs touch,
  // part and touch again while most steps are inner ones.
  std::mt19937_64 rng(1225);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> burst(0, 5);
  int cases = 0;
  for (const int dim : {2, 3})
    for (const int n : {2, 6, 8, 9, 30}) {
      std::vector<double> radii(static_cast<std::size_t>(n));
      for (double& r : radii) r = 0.1 + 0.1 * std::abs(u(rng));
      const SimulationSetup setup = bodies_of(radii, dim);
      CollisionMonitor m(setup);
      AllPairsReport o;
      std::vector<double> c(static_cast<std::size_t>(n * dim));
      for (double& x : c) x = 0.4 * u(rng) * std::cbrt(n);
      double t = 0.0;
      std::vector<double> inner;
      for (int step = 0; step < 300; ++step) {
        for (double& x : c) x += 0.02 * u(rng);
        m.observe_centres(t, c);
        o.observe(t, c, radii, dim);
        inner.clear();
        for (int k = burst(rng); k > 0; --k) {
          t += 1e-3 * (1.0 + 0.1 * u(rng));  // uneven steps: the sums' order shows
          inner.push_back(t);
          o.observe(t, c, radii, dim);
        }
        m.observe_same_centres(inner);
        t += 1e-3;
      }
      expect_same_report(m, o, "dim " + std::to_string(dim) + ", n " + std::to_string(n));
      if (n >= 6) EXPECT_GT(o.collisions, 1) << "dim " << dim << ", n " << n;  // onsets again
      ++cases;
    }
  EXPECT_EQ(cases, 10);
}

}  // namespace
}  // namespace rendezvous
