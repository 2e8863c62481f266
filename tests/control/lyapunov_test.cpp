#include "rendezvous/control/lyapunov.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

// Two planar robots on one edge of weight 2, written out by hand from (7):
// V = a_12 |q1 - q2| + 1/2 s1^T M1 s1 + 1/2 s2^T M2 s2 + sum 1/(2 gamma_i) |theta_tilde_i|^2
TEST(Lyapunov, MatchesHandComputationOfEquation7) {
  const SensingGraph graph(2, {{0, 1, 2.0}});
  std::vector<LyapunovRobotTerms> r(2);
  r[0].q = Eigen::Vector2d(0, 0);
  r[1].q = Eigen::Vector2d(3, 4);
  r[0].s = Eigen::Vector2d(1, 0);
  r[1].s = Eigen::Vector2d(0, 2);
  r[0].M = 2.0 * Eigen::Matrix2d::Identity();
  r[1].M = Eigen::Matrix2d::Identity();
  r[0].theta_tilde = Eigen::VectorXd::Constant(1, 1.0);
  r[1].theta_tilde = Eigen::VectorXd::Constant(1, -2.0);
  r[0].gamma = 0.5;
  r[1].gamma = 2.0;
  r[0].k_c = 5.0;
  r[1].k_c = 3.0;
  r[0].qd_r = Eigen::Vector2d(0.6, 0.8);
  r[1].qd_r = Eigen::Vector2d(-1.2, -1.6);
  const LyapunovValue v = lyapunov_function(graph, r);
  EXPECT_DOUBLE_EQ(v.distance, 2.0 * 5.0);
  EXPECT_DOUBLE_EQ(v.kinetic, 0.5 * 2.0 * 1.0 + 0.5 * 4.0);
  EXPECT_DOUBLE_EQ(v.estimation, 0.5 / 0.5 * 1.0 + 0.5 / 2.0 * 4.0);
  EXPECT_DOUBLE_EQ(v.total, v.distance + v.kinetic + v.estimation);
  // (8) as corrected: -sum (k_c |s|^2 + |qd_r|^2)
  EXPECT_DOUBLE_EQ(lyapunov_derivative(r), -(5.0 * 1.0 + 1.0) - (3.0 * 4.0 + 4.0));
}

TEST(Lyapunov, KeptScratchGivesTheBitsOfTheTemporaryProduct) {
  // The per-step check evaluates (7) with a scratch vector kept between calls; its value
  // must be that of 1/2 s^T (M s) with M s a temporary, the formula of earlier sessions,
  // written here on its own. M is not symmetric, so M^T s in its place would differ.
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd scratch;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 7, d = 1 + trial % 3;
    std::vector<Edge> edges;
    for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1, 0.5 + std::abs(u(rng))});
    const SensingGraph graph(n, edges);
    std::vector<LyapunovRobotTerms> r(n);
    for (LyapunovRobotTerms& t : r) {
      t.q = Eigen::VectorXd::NullaryExpr(d, [&] { return 100.0 * u(rng); });
      t.s = Eigen::VectorXd::NullaryExpr(d, [&] { return u(rng); });
      t.M = Eigen::MatrixXd::NullaryExpr(d, d, [&] { return u(rng); });
      t.theta_tilde = Eigen::VectorXd::NullaryExpr(1 + trial % 2, [&] { return u(rng); });
      t.gamma = 0.1 + std::abs(u(rng));
    }
    LyapunovValue expected;
    for (const Edge& e : edges) expected.distance += e.weight * (r[e.i].q - r[e.j].q).norm();
    for (const LyapunovRobotTerms& t : r) {
      const Eigen::VectorXd Ms = t.M * t.s;
      expected.kinetic += 0.5 * t.s.dot(Ms);
      expected.estimation += 0.5 / t.gamma * t.theta_tilde.squaredNorm();
    }
    expected.total = expected.distance + expected.kinetic + expected.estimation;
    const LyapunovValue v = lyapunov_function(graph, r, scratch);
    EXPECT_EQ(v.distance, expected.distance) << trial;
    EXPECT_EQ(v.kinetic, expected.kinetic) << trial;
    EXPECT_EQ(v.estimation, expected.estimation) << trial;
    EXPECT_EQ(v.total, expected.total) << trial;
    EXPECT_EQ(lyapunov_function(graph, r).total, v.total) << trial;
  }
}

TEST(Lyapunov, RejectsATeamOfTheWrongSize) {
  const SensingGraph graph(2, {{0, 1, 1.0}});
  std::vector<LyapunovRobotTerms> r(3);
  EXPECT_TRUE(testing::throws_with<InvalidArgument>([&] { lyapunov_function(graph, r); },
                                                    "expected 2 robots, got 3"));
}

}  // namespace
}  // namespace rendezvous
