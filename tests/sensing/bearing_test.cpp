#include "rendezvous/sensing/bearing.hpp"

#include <random>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using rendezvous::testing::throws_with;

Eigen::VectorXd random_vector(std::mt19937_64& rng, int d) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd v(d);
  for (int k = 0; k < d; ++k) v[k] = n(rng);
  return v;
}

TEST(IdealBearing, IsUnitAndPointsFromIToJ) {
  std::mt19937_64 rng(7);
  for (int d = 2; d <= 4; ++d) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd qi = random_vector(rng, d), qj = random_vector(rng, d);
      const Eigen::VectorXd g = ideal_bearing(qi, qj);
      EXPECT_NEAR(g.norm(), 1.0, 1e-14);
      // (2): q_j = q_i + |q_j - q_i| g
      EXPECT_TRUE(((qi + (qj - qi).norm() * g) - qj).norm() < 1e-12);
      EXPECT_TRUE((ideal_bearing(qj, qi) + g).norm() < 1e-15);  // g_ji = -g_ij
    }
  }
}

TEST(IdealBearing, IsZeroAtCoincidence) {
  const Eigen::Vector3d q(1.0, -2.0, 0.5);
  EXPECT_EQ(ideal_bearing(q, q), Eigen::VectorXd::Zero(3));
  EXPECT_EQ(bearing_rate(q, q, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)),
            Eigen::VectorXd::Zero(3));
}

TEST(PracticalBearing, SwitchesOffWithinDeltaAndKeepsCorrectedSign) {
  const Eigen::Vector2d pi(0.0, 0.0);
  // (22) with the sign of NOTES item 6: the bearing points towards the neighbour.
  EXPECT_TRUE(
      (practical_bearing(pi, Eigen::Vector2d(2.0, 0.0), 0.6) - Eigen::Vector2d(1.0, 0.0)).norm() == 0.0);
  EXPECT_EQ(practical_bearing(pi, Eigen::Vector2d(0.6, 0.0), 0.6), Eigen::VectorXd::Zero(2));
  EXPECT_EQ(practical_bearing(pi, Eigen::Vector2d(0.3, 0.4), 0.6), Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(practical_bearing(pi, Eigen::Vector2d(0.61, 0.0), 0.6).norm(), 1.0, 1e-15);
}

TEST(BearingRate, MatchesFiniteDifferenceOfTheBearing) {
  std::mt19937_64 rng(11);
  for (int d = 2; d <= 4; ++d) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd qi = random_vector(rng, d), qj = random_vector(rng, d);
      const Eigen::VectorXd vi = random_vector(rng, d), vj = random_vector(rng, d);
      const double h = 1e-6;
      const Eigen::VectorXd fd =
          (ideal_bearing(qi + h * vi, qj + h * vj) - ideal_bearing(qi - h * vi, qj - h * vj)) / (2 * h);
      const Eigen::VectorXd gd = bearing_rate(qi, qj, vi, vj);
      EXPECT_LT((fd - gd).norm(), 1e-7 * (1.0 + gd.norm())) << "d = " << d;
      EXPECT_NEAR(gd.dot(ideal_bearing(qi, qj)), 0.0, 1e-12);  // g^T gd = 0 on the sphere
    }
  }
}

TEST(SenseBearing, ReportsZeroRateWhileSwitchedOff) {
  const Eigen::Vector2d qi(0, 0), qj(0.5, 0), vi(0, 1), vj(1, 0);
  const BearingReading off = sense_bearing(qi, qj, vi, vj, 0.6);
  EXPECT_FALSE(off.active);
  EXPECT_EQ(off.g, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(off.gd, Eigen::VectorXd::Zero(2));
  const BearingReading on = sense_bearing(qi, qj, vi, vj, 0.4);
  EXPECT_TRUE(on.active);
  EXPECT_TRUE((on.gd - bearing_rate(qi, qj, vi, vj)).norm() == 0.0);
}

TEST(Bearing, RejectsBadInputWithAClearMessage) {
  const Eigen::Vector2d a(0, 0);
  const Eigen::Vector3d b(1, 0, 0);
  EXPECT_TRUE(
      throws_with<InvalidArgument>([&] { ideal_bearing(a, b); }, "different dimensions (2 and 3)"));
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { practical_bearing(a, Eigen::Vector2d(1, 1), -0.1); },
                                           "delta must be >= 0, got -0.1"));
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] { ideal_bearing(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)); },
      "dimension must be >= 2, got 1"));
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { ideal_bearing(a, Eigen::Vector2d(std::nan(""), 0)); },
                                           "must be finite"));
}

}  // namespace
}  // namespace rendezvous
