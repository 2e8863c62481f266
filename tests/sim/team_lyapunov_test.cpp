// rendezvous::TeamLyapunov (include/rendezvous/sim/team_lyapunov.hpp): V of (7) of a
// whole team from its flat state, against the reference's evaluation bit for bit
// (ReferenceRecorder::sample, i.e. Run::lyapunov in src/sim/simulator.cpp) and against
// an independent one (the ideal bearing (2) of sensing/bearing.hpp, the model's own q,
// qd and M, and lyapunov_function), for every model the optimised engine records.

#include "rendezvous/sim/team_lyapunov.hpp"

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/control/lyapunov.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sensing/bearing.hpp"
#include "rendezvous/sim/lyapunov_trend.hpp"
#include "fast/allocation_counter.hpp"  // g_allocations, for the allocation guard below
#include "rendezvous/sim/reference_recorder.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous {
namespace {

using testing::point_mass;
using testing::random_state;
using testing::team;

/// V of (7) written out from the paper with the library's parts: q, qd and M from the
/// model, the ideal bearing (2), qd_r and s of (5), then lyapunov_function.
LyapunovValue independent_lyapunov(const SimulationSetup& s, const Eigen::VectorXd& y) {
  const int n = static_cast<int>(s.robots.size());
  std::vector<Eigen::VectorXd> x(n), q(n);
  std::vector<LyapunovRobotTerms> terms(n);
  int off = 0;
  for (int i = 0; i < n; ++i) {
    const RobotModel& m = *s.robots[i].model;
    x[i] = y.segment(off, m.num_states());
    terms[i].theta_tilde = y.segment(off + m.num_states(), m.num_params()) - m.theta();
    off += m.num_states() + m.num_params();
    q[i] = m.q(x[i]);
  }
  for (int i = 0; i < n; ++i) {
    const RobotModel& m = *s.robots[i].model;
    Eigen::VectorXd qd_r = Eigen::VectorXd::Zero(m.num_dofs());
    for (const Neighbour& nb : s.graph->neighbours(i)) qd_r += nb.a_ij * ideal_bearing(q[i], q[nb.j]);
    terms[i].q = q[i];
    terms[i].qd_r = qd_r;
    terms[i].s = m.qd(x[i]) - qd_r;
    terms[i].M = m.M(x[i]);
    terms[i].k_c = s.robots[i].gains.k_c;
    terms[i].gamma = s.robots[i].gains.gamma;
  }
  return lyapunov_function(*s.graph, terms);
}

/// TeamLyapunov against the reference's bits and the independent evaluation (1e-12
/// relative: ideal_bearing and lyapunov_function's own temporaries may round
/// differently), over several random states of the same team.
void expect_matches(const SimulationSetup& s) {
  TeamLyapunov team_v(s);
  ReferenceRecorder reference(s);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd y = random_state(s, seed);
    ASSERT_TRUE(reference.all_edges_active(y));
    const LyapunovValue v = team_v.value({y.data(), static_cast<std::size_t>(y.size())});
    const LyapunovValue ref = reference.sample(0.0, y).V;  // bit for bit
    EXPECT_EQ(v.distance, ref.distance) << "state " << seed;
    EXPECT_EQ(v.kinetic, ref.kinetic) << "state " << seed;
    EXPECT_EQ(v.estimation, ref.estimation) << "state " << seed;
    EXPECT_EQ(v.total, ref.total) << "state " << seed;
    const LyapunovValue ind = independent_lyapunov(s, y);
    const double tol = 1e-12 * std::max(1.0, std::abs(ind.total));
    EXPECT_NEAR(v.distance, ind.distance, tol) << "state " << seed;
    EXPECT_NEAR(v.kinetic, ind.kinetic, tol) << "state " << seed;
    EXPECT_NEAR(v.estimation, ind.estimation, tol) << "state " << seed;
    EXPECT_NEAR(v.total, ind.total, tol) << "state " << seed;
    EXPECT_GT(v.kinetic, 0.0);
    EXPECT_GT(v.estimation, 0.0);
  }
}

TEST(TeamLyapunov, PlanarPointMassesMatchReferenceBitForBit) {
  for (const SimulationSetup& s : testing::planar_point_mass_teams()) expect_matches(s);
}

TEST(TeamLyapunov, SpatialPointMassesMatchReferenceBitForBit) {
  expect_matches(testing::spatial_point_mass_team());
}

TEST(TeamLyapunov, UnicyclesMatchReferenceBitForBit) { expect_matches(testing::unicycle_team()); }

TEST(TeamLyapunov, MixedTeamMatchesReferenceBitForBit) { expect_matches(testing::mixed_team()); }

TEST(TeamLyapunov, TwoLinkArmsMatchReferenceBitForBit) { expect_matches(testing::two_link_arm_team()); }

// A point-mass team of kThreadedRobots or more is split over the threads (edges, then
// robots, in contiguous parts; the robots' terms summed in robot order afterwards): V and
// its parts have the one-thread bits for every thread count, on planar teams (with and
// without estimated drag) and a spatial one. The ring's chords cross every part's
// boundary, so each part reads bearings the other parts formed. A mixed team that large
// stays on one thread (the same bits too).
TEST(TeamLyapunov, ThreadedValueHasTheOneThreadBits) {
  const int n = TeamLyapunov::kThreadedRobots + 905;
  const auto burger = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  const SimulationSetup teams[] = {
      team(n, 21, [](int, std::mt19937_64& rng) { return point_mass(2, rng, false); }),
      team(n, 22, [](int, std::mt19937_64& rng) { return point_mass(2, rng, true); }),
      team(n, 23, [](int, std::mt19937_64& rng) { return point_mass(3, rng, true); }),
      team(n, 24, [&](int i, std::mt19937_64& rng) -> std::shared_ptr<const RobotModel> {
        if (i % 5 == 0) return burger;
        return point_mass(2, rng, false);
      })};
  for (const SimulationSetup& s : teams) {
    TeamLyapunov one(s);
    for (int threads : {2, 3}) {
      TeamLyapunov several(s, threads);
      for (std::uint64_t seed = 31; seed <= 33; ++seed) {
        const Eigen::VectorXd y = random_state(s, seed);
        const std::span<const double> ys(y.data(), static_cast<std::size_t>(y.size()));
        const LyapunovValue a = one.value(ys);
        const LyapunovValue b = several.value(ys);
        EXPECT_EQ(b.distance, a.distance) << threads << " threads, state " << seed;
        EXPECT_EQ(b.kinetic, a.kinetic) << threads << " threads, state " << seed;
        EXPECT_EQ(b.estimation, a.estimation) << threads << " threads, state " << seed;
        EXPECT_EQ(b.total, a.total) << threads << " threads, state " << seed;
        EXPECT_GT(a.kinetic, 0.0);
      }
    }
  }
}

// The check runs after every step of a recorded run: after the first call, value()
// takes no memory from operator new (a point-mass team reads y in place; the other
// models' Eigen buffers keep their sizes, and Eigen allocates through malloc, which this
// counter does not see: the mixed team covers the vectors only).
TEST(TeamLyapunov, ValueDoesNotAllocateAfterTheFirstCall) {
  const auto burger = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  const SimulationSetup teams[] = {
      team(40, 9, [](int, std::mt19937_64& rng) { return point_mass(2, rng, false); }),
      team(12, 10, [&](int i, std::mt19937_64& rng) -> std::shared_ptr<const RobotModel> {
        if (i % 2) return burger;
        return point_mass(2, rng, true);
      })};
  for (const SimulationSetup& s : teams) {
    TeamLyapunov team_v(s);
    const Eigen::VectorXd y = random_state(s, 11);
    const std::span<const double> ys(y.data(), static_cast<std::size_t>(y.size()));
    const double first = team_v.value(ys).total;
    const long before = g_allocations.load();
    ASSERT_GT(before, 0) << "the counting operator new is not in use";
    for (int k = 0; k < 3; ++k) EXPECT_EQ(team_v.value(ys).total, first);
    EXPECT_EQ(g_allocations.load() - before, 0);
  }
}

TEST(LyapunovTrend, FlagsAnIncreaseOnlyBetweenStepsWithEveryEdgeActive) {
  RunSummary sum;
  LyapunovTrend trend;
  trend.observe(2.0, sum);
  trend.observe(1.5, sum);  // a decrease
  EXPECT_TRUE(sum.lyapunov_nonincreasing);
  EXPECT_EQ(sum.lyapunov_max_increase, 0.0);
  trend.restart();  // an inactive edge or an event in between: no comparison
  trend.observe(4.0, sum);
  EXPECT_TRUE(sum.lyapunov_nonincreasing);
  trend.observe(4.0 + 1e-9, sum);  // within 1e-9 max(1, |V|) = 4e-9: tolerated
  EXPECT_TRUE(sum.lyapunov_nonincreasing);
  EXPECT_GT(sum.lyapunov_max_increase, 0.0);
  trend.observe(4.0 + 1e-9 + 2e-8, sum);  // 2e-8 > 4e-9: an increase
  EXPECT_FALSE(sum.lyapunov_nonincreasing);
  EXPECT_DOUBLE_EQ(sum.lyapunov_max_increase, (4.0 + 1e-9 + 2e-8) - (4.0 + 1e-9));
}

}  // namespace
}  // namespace rendezvous
