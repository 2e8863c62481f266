#include "rendezvous/graph/sensing_graph.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

// Runs `fn`, expects InvalidArgument, and checks that its message contains `text`.
void expect_invalid(const std::function<void()>& fn, const std::string& text) {
  try {
    fn();
    ADD_FAILURE() << "expected InvalidArgument containing \"" << text << "\"";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
        << "message \"" << e.what() << "\" lacks \"" << text << "\"";
  }
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Checks CSR symmetry: j in N(i) iff i in N(j), with equal a_ij and edge id,
// rows sorted by j, and every entry matching edges().
void expect_consistent(const SensingGraph& g) {
  int total = 0;
  for (int i = 0; i < g.num_nodes(); ++i) {
    const auto row = g.neighbours(i);
    EXPECT_EQ(static_cast<int>(row.size()), g.degree(i));
    total += g.degree(i);
    for (std::size_t k = 0; k < row.size(); ++k) {
      const Neighbour& n = row[k];
      if (k > 0) {
        EXPECT_LT(row[k - 1].j, n.j) << "row " << i << " not strictly sorted";
      }
      ASSERT_GE(n.edge, 0);
      ASSERT_LT(n.edge, g.num_edges());
      const Edge& e = g.edges()[n.edge];
      EXPECT_EQ(e.i, std::min(i, n.j));
      EXPECT_EQ(e.j, std::max(i, n.j));
      EXPECT_EQ(e.weight, n.a_ij);
      EXPECT_EQ(g.weight(i, n.j), n.a_ij);
      bool found = false;
      for (const Neighbour& back : g.neighbours(n.j)) {
        if (back.j == i) {
          found = true;
          EXPECT_EQ(back.a_ij, n.a_ij);
          EXPECT_EQ(back.edge, n.edge);
        }
      }
      EXPECT_TRUE(found) << i << " in N(" << n.j << ") missing";
    }
  }
  EXPECT_EQ(total, 2 * g.num_edges());
}

TEST(SensingGraph, StoresEdgesNormalisedInInputOrder) {
  const SensingGraph g(4, {{2, 1, 0.5}, {0, 3}, {1, 0, 2.0}});
  EXPECT_EQ(g.num_nodes(), 4);
  EXPECT_EQ(g.num_edges(), 3);
  ASSERT_EQ(g.edges().size(), 3u);
  EXPECT_EQ(g.edges()[0].i, 1);
  EXPECT_EQ(g.edges()[0].j, 2);
  EXPECT_EQ(g.edges()[0].weight, 0.5);
  EXPECT_EQ(g.edges()[1].i, 0);
  EXPECT_EQ(g.edges()[1].j, 3);
  EXPECT_EQ(g.edges()[1].weight, 1.0);
  EXPECT_EQ(g.edges()[2].i, 0);
  EXPECT_EQ(g.edges()[2].j, 1);
  EXPECT_TRUE(g.is_connected());
  expect_consistent(g);
}

TEST(SensingGraph, NeighboursAreSortedCsrRows) {
  const SensingGraph g(5, {{0, 4}, {0, 2}, {3, 0}, {1, 0}, {2, 3, 3.0}});
  const auto row = g.neighbours(0);
  ASSERT_EQ(row.size(), 4u);
  EXPECT_EQ(row[0].j, 1);
  EXPECT_EQ(row[0].edge, 3);
  EXPECT_EQ(row[1].j, 2);
  EXPECT_EQ(row[1].edge, 1);
  EXPECT_EQ(row[2].j, 3);
  EXPECT_EQ(row[3].j, 4);
  EXPECT_EQ(row[3].edge, 0);
  EXPECT_EQ(g.degree(0), 4);
  EXPECT_EQ(g.degree(2), 2);
  EXPECT_EQ(g.weight(2, 3), 3.0);
  EXPECT_EQ(g.weight(3, 2), 3.0);
  EXPECT_EQ(g.weight(1, 2), 0.0);
  EXPECT_EQ(g.weight(4, 4), 0.0);
  expect_consistent(g);
}

TEST(SensingGraph, SingleNodeWithoutEdgesIsConnected) {
  const SensingGraph g(1, {});
  EXPECT_TRUE(g.is_connected());
  EXPECT_EQ(g.num_components(), 1);
  EXPECT_EQ(g.degree(0), 0);
  EXPECT_TRUE(g.neighbours(0).empty());
  EXPECT_EQ(g.laplacian().rows(), 1);
  EXPECT_EQ(g.laplacian()(0, 0), 0.0);
}

TEST(SensingGraph, RejectsBadNodeCount) {
  expect_invalid([] { SensingGraph(0, {}); }, "num_nodes must be >= 1, got 0");
  expect_invalid([] { SensingGraph(-3, {}); }, "num_nodes must be >= 1, got -3");
}

TEST(SensingGraph, RejectsSelfLoop) {
  expect_invalid(
      [] {
        SensingGraph(4, {{0, 1}, {1, 2}, {2, 3}, {2, 2}});
      },
      "edge 3 (2, 2) is a self-loop");
}

TEST(SensingGraph, RejectsOutOfRangeNode) {
  expect_invalid([] { SensingGraph(6, {{0, 1}, {0, 7}}); }, "edge 1 (0, 7): node 7 out of range [0, 6)");
  expect_invalid([] { SensingGraph(6, {{-1, 2}}); }, "edge 0 (-1, 2): node -1 out of range [0, 6)");
}

TEST(SensingGraph, RejectsDuplicateEdgeInEitherOrientation) {
  expect_invalid(
      [] {
        SensingGraph(3, {{0, 1}, {1, 2}, {0, 1}});
      },
      "edge 2 (0, 1) duplicates edge 0 (0, 1)");
  expect_invalid(
      [] {
        SensingGraph(4, {{0, 1}, {1, 2}, {2, 3}, {0, 3}, {1, 0}});
      },
      "edge 4 (1, 0) duplicates edge 0 (0, 1)");
  // The earliest duplicating edge is reported, as a sequential scan would.
  expect_invalid(
      [] {
        SensingGraph(4, {{2, 3}, {0, 1}, {1, 2}, {1, 0}, {3, 2}});
      },
      "edge 3 (1, 0) duplicates edge 1 (0, 1)");
  expect_invalid(
      [] {
        SensingGraph(3, {{0, 1}, {1, 2}, {1, 0}, {0, 1}});
      },
      "edge 2 (1, 0) duplicates edge 0 (0, 1)");
}

TEST(SensingGraph, RejectsNonPositiveOrNonFiniteWeight) {
  expect_invalid(
      [] {
        SensingGraph(3, {{0, 1}, {1, 2, 0.0}});
      },
      "edge 1 (1, 2): weight a_ij must be positive and finite, got 0");
  expect_invalid(
      [] {
        SensingGraph(3, {{0, 1, -1.5}, {1, 2}});
      },
      "edge 0 (0, 1): weight a_ij must be positive and finite, got -1.5");
  expect_invalid([] { SensingGraph(3, {{0, 1}, {1, 2, kInf}}); }, "got inf");
  expect_invalid([] { SensingGraph(3, {{0, 1}, {1, 2, kNaN}}); }, "got nan");
}

TEST(SensingGraph, RejectsDisconnectedGraphUnlessAllowed) {
  expect_invalid(
      [] {
        SensingGraph(4, {{0, 1}, {2, 3}});
      },
      "graph is disconnected: 2 components; Assumption 1 requires a connected graph "
      "(set allow_disconnected to opt in)");
  expect_invalid([] { SensingGraph(3, {}); }, "graph is disconnected: 3 components");

  const SensingGraph g(5, {{0, 1}, {2, 3}}, {.allow_disconnected = true});
  EXPECT_FALSE(g.is_connected());
  EXPECT_EQ(g.num_components(), 3);
  EXPECT_TRUE(g.options().allow_disconnected);
  expect_consistent(g);
}

TEST(SensingGraph, AccessorsRejectOutOfRangeNodes) {
  const SensingGraph g(3, {{0, 1}, {1, 2}});
  expect_invalid([&] { (void)g.neighbours(3); }, "neighbours: node 3 out of range [0, 3)");
  expect_invalid([&] { (void)g.degree(-1); }, "degree: node -1 out of range [0, 3)");
  expect_invalid([&] { (void)g.weight(0, 5); }, "weight: node 5 out of range [0, 3)");
}

TEST(SensingGraph, AdjacencyMatchesWeights) {
  const SensingGraph g(4, {{0, 1, 0.5}, {1, 2, 2.0}, {3, 1}});
  const Eigen::MatrixXd a = g.adjacency_matrix();
  ASSERT_EQ(a.rows(), 4);
  ASSERT_EQ(a.cols(), 4);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) EXPECT_EQ(a(i, j), g.weight(i, j)) << i << "," << j;
  }
  EXPECT_EQ(a(1, 0), 0.5);
  EXPECT_EQ(a(2, 1), 2.0);
  EXPECT_EQ(a(1, 3), 1.0);
  EXPECT_TRUE(a.isApprox(a.transpose()));
}

// The Laplacian of a connected graph is symmetric PSD with a single zero
// eigenvalue; a graph with c components has c zero eigenvalues.
void expect_laplacian_properties(const SensingGraph& g) {
  const Eigen::MatrixXd l = g.laplacian();
  const Eigen::MatrixXd a = g.adjacency_matrix();
  EXPECT_EQ(l, l.transpose());
  EXPECT_LT(l.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12);
  for (int i = 0; i < g.num_nodes(); ++i) {
    EXPECT_NEAR(l(i, i), a.row(i).sum(), 1e-12);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(l);
  ASSERT_EQ(eig.info(), Eigen::Success);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double tol = 1e-9 * std::max(1.0, lambda.cwiseAbs().maxCoeff());
  int zeros = 0;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    EXPECT_GE(lambda(k), -tol);
    if (std::abs(lambda(k)) < tol) ++zeros;
  }
  EXPECT_EQ(zeros, g.num_components());
}

TEST(SensingGraph, LaplacianIsSymmetricPsdWithOneZeroEigenvalueWhenConnected) {
  expect_laplacian_properties(
      SensingGraph(5, {{0, 1, 0.5}, {1, 2, 2.0}, {2, 3}, {3, 4, 4.0}, {4, 0}, {1, 3, 0.25}}));
  expect_laplacian_properties(SensingGraph(2, {{1, 0, 3.0}}));
  expect_laplacian_properties(SensingGraph(1, {}));
}

TEST(SensingGraph, LaplacianHasOneZeroEigenvaluePerComponent) {
  const SensingGraph g(6, {{0, 1}, {1, 2, 2.0}, {3, 4}}, {.allow_disconnected = true});
  EXPECT_EQ(g.num_components(), 3);
  expect_laplacian_properties(g);
}

TEST(SensingGraph, WithUniformWeightKeepsEdgesAndSetsEveryGain) {
  const SensingGraph g(4, {{0, 1, 0.5}, {1, 2, 2.0}, {3, 1}});
  const SensingGraph u = g.with_uniform_weight(0.75);
  ASSERT_EQ(u.num_edges(), g.num_edges());
  for (int e = 0; e < g.num_edges(); ++e) {
    EXPECT_EQ(u.edges()[e].i, g.edges()[e].i);
    EXPECT_EQ(u.edges()[e].j, g.edges()[e].j);
    EXPECT_EQ(u.edges()[e].weight, 0.75);
  }
  for (int i = 0; i < 4; ++i) {
    for (const Neighbour& n : u.neighbours(i)) EXPECT_EQ(n.a_ij, 0.75);
  }
  // The original is untouched (components are immutable).
  EXPECT_EQ(g.weight(0, 1), 0.5);
  expect_consistent(u);
  expect_invalid([&] { (void)g.with_uniform_weight(0.0); },
                 "with_uniform_weight: weight a_ij must be positive and finite, got 0");
  expect_invalid([&] { (void)g.with_uniform_weight(-kInf); }, "got -inf");
}

}  // namespace
}  // namespace rendezvous
