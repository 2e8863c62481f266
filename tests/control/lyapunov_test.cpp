#include "rendezvous/control/lyapunov.hpp"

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

TEST(Lyapunov, RejectsATeamOfTheWrongSize) {
  const SensingGraph graph(2, {{0, 1, 1.0}});
  std::vector<LyapunovRobotTerms> r(3);
  EXPECT_TRUE(testing::throws_with<InvalidArgument>([&] { lyapunov_function(graph, r); },
                                                    "expected 2 robots, got 3"));
}

}  // namespace
}  // namespace rendezvous
