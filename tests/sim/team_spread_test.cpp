#include "rendezvous/sim/team_spread.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

using Points = std::vector<Eigen::VectorXd>;

/// The O(n^2) oracle: the recorder's loop over every pair before team_spread.
double every_pair(const Points& q) {
  double spread = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = i + 1; j < q.size(); ++j) spread = std::max(spread, (q[i] - q[j]).norm());
  return spread;
}

void expect_bits_of_every_pair(const Points& q, const char* what) {
  const double oracle = every_pair(q);
  const double got = team_spread(q);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(oracle))
      << what << ": n = " << q.size() << ", team_spread " << got << ", every pair " << oracle;
}

Points uniform(int n, int d, double box, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-box, box);
  Points q(n, Eigen::VectorXd(d));
  for (auto& p : q)
    for (int c = 0; c < d; ++c) p[c] = u(rng);
  return q;
}

TEST(TeamSpread, EqualsEveryPairOnRandomTeamsIn1D2DAnd3D) {
  std::mt19937_64 rng(13);
  for (int d = 1; d <= 3; ++d)
    for (int n : {0, 1, 2, 3, 64, 65, 100, 1000, 3000})
      for (double box : {1e-3, 1.0, 500.0, 1e6})
        expect_bits_of_every_pair(uniform(n, d, box, rng), "uniform");
}

TEST(TeamSpread, EqualsEveryPairOnClustersAndGaussians) {
  std::mt19937_64 rng(14);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int d = 2; d <= 3; ++d) {
    Points q(2000, Eigen::VectorXd(d));
    for (auto& p : q)
      for (int c = 0; c < d; ++c) p[c] = g(rng);
    expect_bits_of_every_pair(q, "gaussian");
    // Two tight clusters far apart (two groups of robots), one of them a single point
    // repeated.
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (i % 2 == 0) q[i] = q[i] * 1e-3 + Eigen::VectorXd::Constant(d, 100.0);
      else q[i] = Eigen::VectorXd::Constant(d, -7.25);
    }
    expect_bits_of_every_pair(q, "two clusters");
  }
}

TEST(TeamSpread, EqualsEveryPairOnDegenerateTeams) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int d = 1; d <= 3; ++d) {
    const int n = 1500;
    // All equal: every distance 0.
    Points q(n, Eigen::VectorXd::Constant(d, 3.5));
    expect_bits_of_every_pair(q, "all equal");
    EXPECT_EQ(team_spread(q), 0.0);
    // +0 and -0 coordinates (equal, different bits).
    for (int i = 0; i < n; ++i) q[i] = Eigen::VectorXd::Constant(d, i % 2 ? 0.0 : -0.0);
    expect_bits_of_every_pair(q, "signed zeros");
    // Collinear: on a line through the origin, and with duplicates.
    Eigen::VectorXd dir = Eigen::VectorXd::LinSpaced(d, 1.0, 2.0).normalized();
    for (int i = 0; i < n; ++i) q[i] = u(rng) * dir;
    expect_bits_of_every_pair(q, "collinear");
    for (int i = 0; i < n; ++i) q[i] = q[i % 7];
    expect_bits_of_every_pair(q, "seven duplicated points");
    // Axis-aligned lattice: many pairs attain the maximum.
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c) q[i][c] = static_cast<double>((i >> (4 * c)) % 16);
    expect_bits_of_every_pair(q, "lattice");
    // A point far away from a crowd: one pair per crowd robot attains nearly the max.
    for (int i = 0; i < n; ++i) q[i] = Eigen::VectorXd::Constant(d, 1e-6 * u(rng));
    q[n / 2] = Eigen::VectorXd::Constant(d, 1e3);
    expect_bits_of_every_pair(q, "one outlier");
  }
}

/// Near ties: points on a circle (2-D) or a sphere (3-D) of radius 1 + tiny noise, so
/// many pairs have distances within a few ulp of the maximum, where a pruning that
/// kept no margin (or compared the wrong way) would pick another pair's bits.
TEST(TeamSpread, EqualsEveryPairWhenManyPairsTieToTheLastBits) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double noise : {0.0, 1e-15, 1e-12}) {
    Points circle(2000, Eigen::VectorXd(2));
    for (std::size_t i = 0; i < circle.size(); ++i) {
      // Antipodal pairs: the maximum is attained (nearly) by every pair i, i + n/2.
      const double phi = 2.0 * std::numbers::pi * static_cast<double>(i % 1000) / 1000.0 +
                         (i >= 1000 ? std::numbers::pi : 0.0);
      const double r = 1.0 + noise * (u(rng) - 0.5);
      circle[i] << r * std::cos(phi), r * std::sin(phi);
    }
    expect_bits_of_every_pair(circle, "circle");
    Points sphere(2000, Eigen::VectorXd(3));
    for (std::size_t i = 0; i < sphere.size(); i += 2) {
      Eigen::Vector3d v(g(rng), g(rng), g(rng));
      v.normalize();
      sphere[i] = v * (1.0 + noise * (u(rng) - 0.5));
      sphere[i + 1] = -v * (1.0 + noise * (u(rng) - 0.5));
    }
    expect_bits_of_every_pair(sphere, "sphere");
  }
}

/// The vertices of a regular polygon with an odd number of sides, each a tight
/// cluster of robots: every vertex's farthest robots lie in the two opposite clusters,
/// so the two farthest-robot sweeps end on one long diagonal and the maximum (set by the
/// jitter, in the last bits) may be on another. The k-d tree's leaves are then tiny
/// boxes whose largest distances are within ~1e-13 of the diagonals: a pruning whose
/// margin were wrong by more than that would skip the pair that attains the maximum.
TEST(TeamSpread, EqualsEveryPairWhenTheSweepsEndOnAnotherDiagonal) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> jitter(-1e-13, 1e-13);
  for (int sides : {5, 7, 9})
    for (int d = 2; d <= 3; ++d)
      for (int trial = 0; trial < 20; ++trial) {
        Points q;
        for (int v = 0; v < sides; ++v)
          for (int k = 0; k < 16; ++k) {
            const double phi = 2.0 * std::numbers::pi * v / sides;
            Eigen::VectorXd p = Eigen::VectorXd::Zero(d);
            p[0] = std::cos(phi);
            p[1] = std::sin(phi);
            for (int c = 0; c < d; ++c) p[c] += jitter(rng);
            q.push_back(p);
          }
        std::shuffle(q.begin(), q.end(), rng);
        expect_bits_of_every_pair(q, "odd polygon of clusters");
      }
}

TEST(TeamSpread, FallsBackToEveryPairForNonFiniteAndExtremeScales) {
  std::mt19937_64 rng(17);
  Points q = uniform(500, 2, 1.0, rng);
  q[123][1] = std::numeric_limits<double>::quiet_NaN();
  expect_bits_of_every_pair(q, "a NaN");
  q[123][1] = std::numeric_limits<double>::infinity();
  expect_bits_of_every_pair(q, "an infinity");
  for (double scale : {1e-160, 1e-120, 1e120, 1e150}) {
    Points s = uniform(500, 3, 1.0, rng);
    for (auto& p : s) p *= scale;
    expect_bits_of_every_pair(s, "extreme scale");
  }
}

}  // namespace
}  // namespace rendezvous
