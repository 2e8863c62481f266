// rendezvous::ReferenceRecorder (include/rendezvous/sim/reference_recorder.hpp): a
// recorded sample's law outputs (the applied u, the recorded tau, V of (7) and its rate
// (8)) come from the sample's own evaluation of the adaptive law (references (5) in
// place, tau by the law's adaptive_force_into, no theta_hat_dot). They are held bit for
// bit to the reference computation written here with the library's public parts:
// sense()'s ideal measurements of every active edge, bearing_references, tau of (4) as
// the one expression -k_c s + qd_r + Y theta_hat, u = input_from_force(x, tau), the
// recorded tau = force_from_input(x, u); and to AdaptiveLaw::compute, for every model
// the optimised engine records. On Section V's velocity path the law runs on the pose and
// the virtual velocity eta and the sample applies the held input.

#include "rendezvous/sim/reference_recorder.hpp"

#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/control/adaptive_law.hpp"
#include "rendezvous/control/bearing_references.hpp"
#include "rendezvous/control/lyapunov.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous {
namespace {

using testing::random_state;

/// Section V's velocity path: the virtual velocity eta and the held input u of every
/// robot (2 each), as the engine hands them over (ReferenceRecorder::set_velocity_inputs).
struct VelocityInputs {
  std::vector<double> eta, u;
};

/// What the reference computes for one sample at y.
struct Expected {
  std::vector<Eigen::VectorXd> u, tau;
  double V_dot = 0.0;
  LyapunovValue V;
};

/// On the velocity path (`vel`) the law runs on the pose and eta (x with its last two
/// states replaced), the sensed bearings and V's kinetic term come from the robot's own
/// state, and the sample applies the held u.
Expected reference_sample(const SimulationSetup& s, const Eigen::VectorXd& y,
                          const VelocityInputs* vel = nullptr) {
  const int n = static_cast<int>(s.robots.size());
  std::vector<Eigen::VectorXd> x(n), th(n), q(n), qd(n);
  for (int i = 0, off = 0; i < n; ++i) {
    const RobotModel& m = *s.robots[i].model;
    x[i] = y.segment(off, m.num_states());
    th[i] = y.segment(off + m.num_states(), m.num_params());
    off += m.num_states() + m.num_params();
    q[i] = m.q(x[i]);
    qd[i] = m.qd(x[i]);
  }
  // Measurements as ClosedLoop::sense() forms them: an edge is active when longer than
  // delta; its bearing (2) and rate from the lower end, negated at the upper end.
  std::vector<std::vector<NeighbourMeasurement>> meas(n);
  for (int i = 0; i < n; ++i) {
    const int d = static_cast<int>(q[i].size());
    for (const Neighbour& nb : s.graph->neighbours(i))
      meas[i].push_back({nb.a_ij, Eigen::VectorXd::Zero(d), Eigen::VectorXd::Zero(d)});
  }
  for (int i = 0; i < n; ++i) {
    const auto nbs = s.graph->neighbours(i);
    for (std::size_t k = 0; k < nbs.size(); ++k) {
      const int j = nbs[k].j;
      if (j < i || (q[j] - q[i]).norm() <= s.sensing.delta) continue;
      Eigen::VectorXd g = q[j] - q[i];
      const double dist = g.norm();
      g /= dist;
      const Eigen::VectorXd rel = qd[j] - qd[i];
      const Eigen::VectorXd gd = (rel - g * g.dot(rel)) / dist;
      meas[i][k].g_ij = g;
      meas[i][k].gd_ij = gd;
      const auto nbs_j = s.graph->neighbours(j);
      for (std::size_t kj = 0; kj < nbs_j.size(); ++kj)
        if (nbs_j[kj].edge == nbs[k].edge) {
          meas[j][kj].g_ij = -g;
          meas[j][kj].gd_ij = -gd;
        }
    }
  }
  Expected e;
  std::vector<LyapunovRobotTerms> terms(n);
  for (int i = 0; i < n; ++i) {
    const RobotSetup& r = s.robots[i];
    const RobotModel& m = *r.model;
    Eigen::VectorXd xl = x[i];  // the law's state
    if (vel) xl.tail<2>() = Eigen::Vector2d(vel->eta[2 * i], vel->eta[2 * i + 1]);
    const BearingReferences ref = bearing_references(m, xl, meas[i], th[i], "test");
    Eigen::VectorXd tau;
    if (ref.active_bearings == 0 && s.isolated == IsolatedPolicy::kZeroForce) {
      tau = Eigen::VectorXd::Zero(m.num_dofs());
    } else {
      const Eigen::MatrixXd Y = m.regressor(xl, ref.qdd_r, ref.qd_r);
      tau = -r.gains.k_c * ref.s + ref.qd_r + Y * th[i];  // (4), as one expression
    }
    const ControllerOutput law = AdaptiveLaw(r.model, r.gains, s.isolated).compute(xl, meas[i], th[i]);
    for (int k = 0; k < m.num_dofs(); ++k) {
      EXPECT_EQ(law.tau[k], tau[k]) << "robot " << i << " tau " << k;
      EXPECT_EQ(law.s[k], ref.s[k]) << "robot " << i << " s " << k;
      EXPECT_EQ(law.qd_r[k], ref.qd_r[k]) << "robot " << i << " qd_r " << k;
    }
    e.u.push_back(vel ? Eigen::VectorXd(Eigen::Vector2d(vel->u[2 * i], vel->u[2 * i + 1]))
                      : m.input_from_force(x[i], tau));
    e.tau.push_back(m.force_from_input(x[i], e.u.back()));
    terms[i] = {q[i], ref.s, m.M(x[i]), th[i] - m.theta(), ref.qd_r, r.gains.k_c, r.gains.gamma};
  }
  e.V_dot = lyapunov_derivative(terms);
  e.V = lyapunov_function(*s.graph, terms);
  return e;
}

/// Random eta and held u for every robot of s.
VelocityInputs random_velocity_inputs(const SimulationSetup& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  VelocityInputs v;
  for (std::size_t i = 0; i < 2 * s.robots.size(); ++i) {
    v.eta.push_back(testing::uniform(rng, -0.3, 0.3));
    v.u.push_back(testing::uniform(rng, -2.0, 2.0));
  }
  return v;
}

/// Several random states of the team, each twice (the recorder's kept storage is reused);
/// with `velocity`, random virtual velocities and held inputs with each state.
void expect_matches(const SimulationSetup& s, bool velocity = false) {
  ReferenceRecorder recorder(s);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Eigen::VectorXd y = random_state(s, seed);
    const VelocityInputs vel = random_velocity_inputs(s, seed + 100);
    const Expected e = reference_sample(s, y, velocity ? &vel : nullptr);
    for (int pass = 0; pass < 2; ++pass) {
      if (velocity) recorder.set_velocity_inputs(vel.eta, vel.u, {}, {});
      const TeamSample got = recorder.sample(0.0, y);
      ASSERT_EQ(got.robots.size(), s.robots.size());
      for (std::size_t i = 0; i < s.robots.size(); ++i) {
        const RobotSample& r = got.robots[i];
        ASSERT_EQ(r.u.size(), e.u[i].size());
        ASSERT_EQ(r.tau.size(), e.tau[i].size());
        for (Eigen::Index k = 0; k < r.u.size(); ++k)
          EXPECT_EQ(r.u[k], e.u[i][k]) << "state " << seed << " robot " << i << " u " << k;
        for (Eigen::Index k = 0; k < r.tau.size(); ++k)
          EXPECT_EQ(r.tau[k], e.tau[i][k]) << "state " << seed << " robot " << i << " tau " << k;
      }
      EXPECT_EQ(got.V_dot, e.V_dot) << "state " << seed;
      EXPECT_EQ(got.V.distance, e.V.distance) << "state " << seed;
      EXPECT_EQ(got.V.kinetic, e.V.kinetic) << "state " << seed;
      EXPECT_EQ(got.V.estimation, e.V.estimation) << "state " << seed;
      EXPECT_EQ(got.V.total, e.V.total) << "state " << seed;
    }
  }
}

/// The team with delta = `delta` and the isolated-robot policy `policy`.
SimulationSetup with(SimulationSetup s, double delta, IsolatedPolicy policy) {
  s.sensing.delta = delta;
  s.isolated = policy;
  return s;
}

// With threads, a team of kThreadedRobots or more forms the closest pair and the spread
// beside the rest of the sample: every field has the one-thread bits (the team's default
// footprints give a closest pair), twice on the same recorders (kept storage reused).
TEST(ReferenceRecorder, ThreadedSampleHasTheOneThreadBits) {
  const SimulationSetup s =
      testing::team(ReferenceRecorder::kThreadedRobots + 11, 41,
                    [](int, std::mt19937_64& rng) { return testing::point_mass(2, rng, true); });
  ReferenceRecorder one(s), two(s, 2);
  for (std::uint64_t seed = 42; seed <= 43; ++seed) {
    const Eigen::VectorXd y = random_state(s, seed);
    const TeamSample a = one.sample(0.5, y);
    const TeamSample b = two.sample(0.5, y);
    ASSERT_TRUE(a.min_clearance.has_value());
    EXPECT_EQ(b.min_clearance, a.min_clearance);
    EXPECT_EQ(b.spread, a.spread);
    EXPECT_GT(a.spread, 0.0);
    EXPECT_EQ(b.total_distance, a.total_distance);
    EXPECT_EQ(b.V.total, a.V.total);
    EXPECT_EQ(b.V_dot, a.V_dot);
    ASSERT_EQ(b.robots.size(), a.robots.size());
    for (std::size_t i = 0; i < a.robots.size(); ++i) {
      ASSERT_EQ(b.robots[i].u, a.robots[i].u) << i;
      ASSERT_EQ(b.robots[i].tau, a.robots[i].tau) << i;
      ASSERT_EQ(b.robots[i].x, a.robots[i].x) << i;
    }
  }
}

TEST(ReferenceRecorder, PlanarPointMassSampleMatchesTheReferenceBitForBit) {
  for (const SimulationSetup& s : testing::planar_point_mass_teams()) expect_matches(s);
}

TEST(ReferenceRecorder, SpatialPointMassSampleMatchesTheReferenceBitForBit) {
  expect_matches(testing::spatial_point_mass_team());
}

TEST(ReferenceRecorder, UnicycleSampleMatchesTheReferenceBitForBit) {
  expect_matches(testing::unicycle_team());
}

TEST(ReferenceRecorder, TwoLinkArmSampleMatchesTheReferenceBitForBit) {
  expect_matches(testing::two_link_arm_team());
}

// Section V's velocity path (experiment1.yaml's): V's references (5) from the law at the
// pose and eta, the applied u the held one, tau = force_from_input(x, u).
TEST(ReferenceRecorder, VelocityPathSampleMatchesTheReferenceBitForBit) {
  SimulationSetup s = testing::unicycle_team();
  s.realism.actuation.command = CommandPath::kVelocity;
  expect_matches(s, /*velocity=*/true);
  expect_matches(with(s, 4.0, IsolatedPolicy::kZeroForce), /*velocity=*/true);
}

TEST(ReferenceRecorder, MixedTeamSampleMatchesTheReferenceBitForBit) {
  expect_matches(testing::mixed_team());
}

// Some edges off (delta = 4 m in a 10 m box) and every edge off (delta = 20 m): the
// isolated robots' force under either policy (kZeroForce: tau = 0).
TEST(ReferenceRecorder, SampleWithEdgesOffMatchesTheReferenceBitForBit) {
  const SimulationSetup mixed = testing::mixed_team();
  for (IsolatedPolicy policy : {IsolatedPolicy::kDampToRest, IsolatedPolicy::kZeroForce}) {
    expect_matches(with(mixed, 4.0, policy));
    expect_matches(with(mixed, 20.0, policy));
  }
}

}  // namespace
}  // namespace rendezvous
