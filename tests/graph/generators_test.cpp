#include "rendezvous/graph/generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

using Pairs = std::vector<std::pair<int, int>>;

void expect_invalid(const std::function<void()>& fn, const std::string& text) {
  try {
    fn();
    ADD_FAILURE() << "expected InvalidArgument containing \"" << text << "\"";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
        << "message \"" << e.what() << "\" lacks \"" << text << "\"";
  }
}

Pairs sorted_pairs(const SensingGraph& g) {
  Pairs pairs;
  for (const Edge& e : g.edges()) pairs.emplace_back(e.i, e.j);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Fixed-seed uniform points in [0, scale)^d.
Eigen::MatrixXd random_points(int d, int n, std::uint64_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd p(d, n);
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < d; ++r) p(r, c) = scale * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }
  return p;
}

// Oracle for k_nearest: full sort of (distance, index) per point.
Pairs brute_k_nearest(const Eigen::MatrixXd& p, int k) {
  const int n = static_cast<int>(p.cols());
  Pairs pairs;
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> all;
    for (int j = 0; j < n; ++j) {
      if (j != i) all.emplace_back((p.col(i) - p.col(j)).squaredNorm(), j);
    }
    std::sort(all.begin(), all.end());
    for (int r = 0; r < k; ++r) {
      pairs.emplace_back(std::min(i, all[r].second), std::max(i, all[r].second));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

// Oracle for random_geometric: every pair closer than radius.
Pairs brute_geometric(const Eigen::MatrixXd& p, double radius) {
  const int n = static_cast<int>(p.cols());
  Pairs pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((p.col(i) - p.col(j)).squaredNorm() < radius * radius) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

constexpr SensingGraph::Options kAllowDisconnected{.allow_disconnected = true};

TEST(Generators, RingHasNEdgesAndDegreeTwo) {
  for (int n : {3, 4, 7, 50}) {
    const SensingGraph g = ring(n, 0.5);
    EXPECT_EQ(g.num_nodes(), n);
    EXPECT_EQ(g.num_edges(), n);
    EXPECT_TRUE(g.is_connected());
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(g.degree(i), 2);
      EXPECT_EQ(g.weight(i, (i + 1) % n), 0.5);
    }
  }
  expect_invalid([] { (void)ring(2); }, "ring: n must be >= 3, got 2");
  expect_invalid([] { (void)ring(5, -1.0); }, "ring: weight a_ij must be positive and finite, got -1");
}

TEST(Generators, PathHasNMinusOneEdges) {
  for (int n : {2, 3, 10}) {
    const SensingGraph g = path(n);
    EXPECT_EQ(g.num_edges(), n - 1);
    EXPECT_TRUE(g.is_connected());
    for (int i = 0; i + 1 < n; ++i) EXPECT_EQ(g.weight(i, i + 1), 1.0);
    EXPECT_EQ(g.degree(0), 1);
    EXPECT_EQ(g.degree(n - 1), 1);
  }
  expect_invalid([] { (void)path(1); }, "path: n must be >= 2, got 1");
  expect_invalid([] { (void)path(3, 0.0); }, "path: weight a_ij must be positive and finite");
}

TEST(Generators, StarHasNMinusOneEdgesAtTheCenter) {
  const SensingGraph g = star(6, 2, 3.0);
  EXPECT_EQ(g.num_edges(), 5);
  EXPECT_EQ(g.degree(2), 5);
  for (int i = 0; i < 6; ++i) {
    if (i != 2) {
      EXPECT_EQ(g.degree(i), 1);
      EXPECT_EQ(g.weight(i, 2), 3.0);
    }
  }
  EXPECT_EQ(star(2).num_edges(), 1);
  expect_invalid([] { (void)star(1); }, "star: n must be >= 2, got 1");
  expect_invalid([] { (void)star(4, 4); }, "star: center must be in [0, 4), got 4");
  expect_invalid([] { (void)star(4, -1); }, "star: center must be in [0, 4), got -1");
}

TEST(Generators, CompleteHasAllPairs) {
  for (int n : {1, 2, 5, 12}) {
    const SensingGraph g = complete(n);
    EXPECT_EQ(g.num_edges(), n * (n - 1) / 2);
    EXPECT_TRUE(g.is_connected());
    for (int i = 0; i < n; ++i) EXPECT_EQ(g.degree(i), n - 1);
  }
  expect_invalid([] { (void)complete(0); }, "complete: n must be >= 1, got 0");
  expect_invalid([] { (void)complete(100000); }, "complete: n must be <= 46340, got 100000");
}

TEST(Generators, RandomConnectedIsConnectedForManySeeds) {
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    for (int n : {1, 2, 3, 9, 40}) {
      for (double p : {0.0, 0.05, 0.5}) {
        const SensingGraph g = random_connected(n, p, seed);
        ASSERT_TRUE(g.is_connected()) << "n " << n << " p " << p << " seed " << seed;
        EXPECT_GE(g.num_edges(), n - 1);
        if (p == 0.0) {
          EXPECT_EQ(g.num_edges(), n - 1);
        }
      }
    }
  }
  EXPECT_EQ(random_connected(10, 1.0, 7).num_edges(), 45);
}

TEST(Generators, RandomConnectedIsReproducible) {
  const SensingGraph a = random_connected(30, 0.2, 1234, 0.5);
  const SensingGraph b = random_connected(30, 0.2, 1234, 0.5);
  ASSERT_EQ(a.num_edges(), b.num_edges());
  for (int e = 0; e < a.num_edges(); ++e) {
    EXPECT_EQ(a.edges()[e].i, b.edges()[e].i);
    EXPECT_EQ(a.edges()[e].j, b.edges()[e].j);
    EXPECT_EQ(a.edges()[e].weight, 0.5);
  }
  // Different seeds give different graphs (overwhelmingly likely for n = 30).
  EXPECT_NE(sorted_pairs(a), sorted_pairs(random_connected(30, 0.2, 1235, 0.5)));
}

TEST(Generators, RandomConnectedMatchesGoldenEdges) {
  // std::mt19937_64 output is fixed by the standard and the draws are our own,
  // so this list must be the same with every compiler and standard library.
  const Pairs golden = sorted_pairs(random_connected(6, 0.3, 42));
  const Pairs expected = {{0, 1}, {0, 3}, {0, 4}, {0, 5}, {1, 4}, {2, 3}, {2, 4}, {2, 5}};
  EXPECT_EQ(golden, expected);
}

TEST(Generators, RandomConnectedSpanningTreeIsUniform) {
  // Cayley: there are 4^2 = 16 labelled trees on 4 nodes, each equally likely
  // from a uniform Pruefer sequence.
  std::map<Pairs, int> counts;
  const int samples = 16000;
  for (int s = 0; s < samples; ++s) ++counts[sorted_pairs(random_connected(4, 0.0, s))];
  EXPECT_EQ(counts.size(), 16u);
  for (const auto& [tree, count] : counts) {
    EXPECT_NEAR(count, samples / 16, 150);  // about 5 standard deviations
  }
}

TEST(Generators, RandomConnectedRejectsBadArguments) {
  expect_invalid([] { (void)random_connected(0, 0.1, 1); }, "random_connected: n must be >= 1, got 0");
  expect_invalid([] { (void)random_connected(5, 1.5, 1); },
                 "random_connected: extra_edge_probability must be in [0, 1], got 1.5");
  expect_invalid([] { (void)random_connected(5, std::nan(""), 1); },
                 "extra_edge_probability must be in [0, 1], got nan");
  expect_invalid([] { (void)random_connected(5, 0.1, 1, 0.0); },
                 "random_connected: weight a_ij must be positive and finite, got 0");
}

TEST(Generators, KNearestMatchesBruteForce) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    for (int d : {1, 2, 3}) {
      const Eigen::MatrixXd p = random_points(d, 60, seed);
      for (int k : {1, 2, 4, 59}) {
        const SensingGraph g = k_nearest(p, k, 1.0, kAllowDisconnected);
        EXPECT_EQ(sorted_pairs(g), brute_k_nearest(p, k)) << "seed " << seed << " d " << d << " k " << k;
        for (int i = 0; i < g.num_nodes(); ++i) EXPECT_GE(g.degree(i), k);
      }
    }
  }
}

TEST(Generators, KNearestCellSearchMatchesBruteForceOnHardLayouts) {
  // The shell search against the full sort: integer lattices (ties everywhere),
  // clusters far apart (most cells empty), a thin strip, points in R^4 (grid on
  // the first three coordinates) and coincident points.
  std::vector<std::pair<std::string, Eigen::MatrixXd>> cases;
  {
    Eigen::MatrixXd p(2, 400);
    for (int c = 0; c < 400; ++c) p.col(c) << c % 20, c / 20;
    cases.emplace_back("2-D lattice", p);
    Eigen::MatrixXd q(3, 343);
    for (int c = 0; c < 343; ++c) q.col(c) << c % 7, (c / 7) % 7, c / 49;
    cases.emplace_back("3-D lattice", q);
  }
  {
    Eigen::MatrixXd p = random_points(2, 600, 3);
    for (int c = 0; c < 300; ++c) p.col(c).array() += 1000.0;
    cases.emplace_back("two clusters", p);
    Eigen::MatrixXd q = random_points(2, 500, 4);
    q.row(1) *= 1e-6;
    cases.emplace_back("thin strip", q);
    cases.emplace_back("R^4", random_points(4, 500, 5));
    Eigen::MatrixXd r = random_points(2, 300, 6);
    for (int c = 0; c < 300; c += 3) r.col(c) = r.col(0);
    cases.emplace_back("coincident points", r);
    cases.emplace_back("uniform 3000", random_points(2, 3000, 7, 50.0));
  }
  for (const auto& [name, p] : cases)
    for (int k : {1, 3, 6, 17}) {
      const SensingGraph g = k_nearest(p, k, 1.0, kAllowDisconnected);
      EXPECT_EQ(sorted_pairs(g), brute_k_nearest(p, k)) << name << ", k = " << k;
    }
}

TEST(Generators, KNearestBreaksTiesByIndex) {
  // Points 0..4 on a line at x = 0, 1, -1, 2, -2: from node 0, nodes 1 and 2
  // tie at distance 1, and with k = 1 the smaller index, 1, wins.
  Eigen::MatrixXd p(1, 5);
  p << 0.0, 1.0, -1.0, 2.0, -2.0;
  const SensingGraph g = k_nearest(p, 1, 1.0, kAllowDisconnected);
  EXPECT_EQ(g.weight(0, 1), 1.0);
  // 0's nearest is 1; 1's is 0; 2's is 0; 3's is 1; 4's is 2.
  EXPECT_EQ(sorted_pairs(g), (Pairs{{0, 1}, {0, 2}, {1, 3}, {2, 4}}));
}

TEST(Generators, KNearestThrowsWhenDisconnectedUnlessAllowed) {
  // Two far-apart clusters of three: 2-nearest stays inside each cluster.
  Eigen::MatrixXd p(2, 6);
  p << 0, 0.1, 0.2, 100, 100.1, 100.2, 0, 0.1, 0.0, 0, 0.1, 0.0;
  expect_invalid([&] { (void)k_nearest(p, 2); }, "graph is disconnected: 2 components");
  EXPECT_EQ(k_nearest(p, 2, 1.0, kAllowDisconnected).num_components(), 2);
  EXPECT_TRUE(k_nearest(p, 3).is_connected());
}

TEST(Generators, KNearestIsExactForHugeSpans) {
  // Spans near 1e150 in three coordinates: the cell volume (1e450) and the cell
  // counts overflowed before (signed overflow converting to int64), while every
  // squared distance still fits a double.
  Eigen::MatrixXd p = random_points(3, 40, 11);
  p.row(0) *= 1e150;
  p.row(1) *= 3e149;
  p.row(2) *= 1e-300;
  for (int k : {1, 2, 5}) {
    EXPECT_EQ(sorted_pairs(k_nearest(p, k, 1.0, kAllowDisconnected)), brute_k_nearest(p, k))
        << "k = " << k;
  }
  // One far point on an otherwise unit-scale team (the mutated scenarios' 1e308 case,
  // scaled so squared distances stay finite).
  Eigen::MatrixXd q = random_points(3, 5, 12, 3.0);
  q(0, 2) = -1e150;
  EXPECT_EQ(sorted_pairs(k_nearest(q, 2, 1.0, kAllowDisconnected)), brute_k_nearest(q, 2));
}

TEST(Generators, KNearestRefusesSpansWhoseSquaresOverflow) {
  Eigen::MatrixXd p(2, 3);
  p << -1e308, 0, 1, 0, 10, 0;
  expect_invalid([&] { (void)k_nearest(p, 1, 1.0, kAllowDisconnected); },
                 "k_nearest: positions span 1e+308 in coordinate 0, so squared distances "
                 "overflow (spans up to about 1e150 are supported)");
}

TEST(Generators, KNearestRejectsBadArguments) {
  const Eigen::MatrixXd p = random_points(2, 5, 3);
  expect_invalid([&] { (void)k_nearest(p, 0); }, "k_nearest: k must be in [1, 4] for 5 points, got 0");
  expect_invalid([&] { (void)k_nearest(p, 5); }, "k_nearest: k must be in [1, 4] for 5 points, got 5");
  expect_invalid([] { (void)k_nearest(Eigen::MatrixXd::Zero(2, 1), 1); },
                 "k_nearest: positions must have at least 2 columns (points), got 1");
  expect_invalid([] { (void)k_nearest(Eigen::MatrixXd::Zero(0, 4), 1); },
                 "k_nearest: positions must be d x n with d >= 1, got d = 0");
  Eigen::MatrixXd bad = p;
  bad(1, 3) = std::numeric_limits<double>::infinity();
  expect_invalid([&] { (void)k_nearest(bad, 2); },
                 "k_nearest: position of point 3 must be finite, got inf in coordinate 1");
  expect_invalid([&] { (void)k_nearest(p, 2, -2.0); },
                 "k_nearest: weight a_ij must be positive and finite, got -2");
}

TEST(Generators, RandomGeometricMatchesBruteForce) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    for (int d : {1, 2, 3, 4}) {
      const Eigen::MatrixXd p = random_points(d, 300, 100 + seed, 10.0);
      for (double radius : {0.3, 1.0, 2.5, 30.0}) {
        const SensingGraph g = random_geometric(p, radius, 1.0, kAllowDisconnected);
        EXPECT_EQ(sorted_pairs(g), brute_geometric(p, radius))
            << "seed " << seed << " d " << d << " radius " << radius;
      }
    }
  }
}

TEST(Generators, RandomGeometricHandlesWideSpreadAndDuplicatePoints) {
  // Tight clusters 1e12 apart force the enlarged-cell path; repeated points
  // are at distance 0 < radius.
  Eigen::MatrixXd p = random_points(2, 200, 9, 1e-2);
  for (int c = 100; c < 200; ++c) p.col(c).array() += 1e12;
  p.col(5) = p.col(4);
  const SensingGraph g = random_geometric(p, 2e-3, 1.0, kAllowDisconnected);
  EXPECT_EQ(sorted_pairs(g), brute_geometric(p, 2e-3));
  EXPECT_GT(g.weight(4, 5), 0.0);
}

// Speed is measured by the benchmarks (bench/), never asserted in a test.
TEST(Generators, RandomGeometricOfHundredThousandPointsMatchesBruteForceDegrees) {
  const int n = 100000;
  const Eigen::MatrixXd p = random_points(2, n, 77);
  const double radius = std::sqrt(10.0 / (3.14159 * n));  // mean degree about 10
  const SensingGraph g = random_geometric(p, radius, 1.0, kAllowDisconnected);
  const double mean_degree = 2.0 * g.num_edges() / n;
  EXPECT_GT(mean_degree, 8.0);
  EXPECT_LT(mean_degree, 11.0);
  // Spot-check degrees of some nodes against brute force over all points.
  for (int i = 0; i < n; i += 997) {
    int expected = 0;
    for (int j = 0; j < n; ++j) {
      if (j != i && (p.col(i) - p.col(j)).squaredNorm() < radius * radius) ++expected;
    }
    EXPECT_EQ(g.degree(i), expected) << "node " << i;
  }
}

TEST(Generators, RandomGeometricThrowsWhenDisconnectedUnlessAllowed) {
  Eigen::MatrixXd p(2, 4);
  p << 0, 0.5, 10, 10.5, 0, 0, 0, 0;
  expect_invalid([&] { (void)random_geometric(p, 1.0); },
                 "graph is disconnected: 2 components; Assumption 1");
  EXPECT_TRUE(random_geometric(p, 11.0).is_connected());
  EXPECT_TRUE(random_geometric(Eigen::MatrixXd::Zero(3, 1), 1.0).is_connected());
}

TEST(Generators, RandomGeometricRejectsBadArguments) {
  const Eigen::MatrixXd p = random_points(2, 5, 3);
  expect_invalid([&] { (void)random_geometric(p, 0.0); },
                 "random_geometric: radius must be positive and finite, got 0");
  expect_invalid([&] { (void)random_geometric(p, std::numeric_limits<double>::infinity()); },
                 "random_geometric: radius must be positive and finite, got inf");
  expect_invalid([] { (void)random_geometric(Eigen::MatrixXd::Zero(2, 0), 1.0); },
                 "random_geometric: positions must have at least 1 columns (points), got 0");
  Eigen::MatrixXd bad = p;
  bad(0, 2) = std::nan("");
  expect_invalid([&] { (void)random_geometric(bad, 1.0); },
                 "random_geometric: position of point 2 must be finite, got nan in coordinate 0");
  expect_invalid([&] { (void)random_geometric(p, 1.0, 0.0); },
                 "random_geometric: weight a_ij must be positive and finite, got 0");
}

TEST(Generators, DescribeNamesTheTopology) {
  EXPECT_EQ(describe(ring(6)), "ring(6), 6 edges");
  EXPECT_EQ(describe(path(4)), "path(4), 3 edges");
  EXPECT_EQ(describe(path(2)), "path(2), 1 edge");
  EXPECT_EQ(describe(star(5, 2)), "star(5, center 2), 4 edges");
  EXPECT_EQ(describe(complete(5)), "complete(5), 10 edges");
  EXPECT_EQ(describe(complete(1)), "graph(1), 0 edges");
  EXPECT_EQ(describe(ring(4, 0.5)), "ring(4), 4 edges, a_ij = 0.5");
  EXPECT_EQ(describe(SensingGraph(5, {{0, 1}, {1, 2}, {1, 3}, {3, 4}})), "tree(5), 4 edges");
  EXPECT_EQ(describe(SensingGraph(5, {{0, 1, 0.5}, {2, 3, 2.0}}, kAllowDisconnected)),
            "graph(5), 2 edges, 3 components, a_ij in [0.5, 2]");
}

}  // namespace
}  // namespace rendezvous
