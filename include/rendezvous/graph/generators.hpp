#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Dense>

#include "rendezvous/graph/sensing_graph.hpp"

namespace rendezvous {

// Generators of sensing graphs G (Section II). Every generator validates its
// arguments and throws InvalidArgument with a message naming the bad value.
// `weight` is the uniform gain a_ij of (5) on every edge; it must be positive
// and finite. Nodes are 0-based.

/// Cycle 0 - 1 - ... - (n-1) - 0: n edges. Requires n >= 3.
SensingGraph ring(int n, double weight = 1.0);

/// Path 0 - 1 - ... - (n-1): n - 1 edges. Requires n >= 2.
SensingGraph path(int n, double weight = 1.0);

/// Star with every other node joined to `center`: n - 1 edges.
/// Requires n >= 2 and center in [0, n).
SensingGraph star(int n, int center = 0, double weight = 1.0);

/// Complete graph: n (n - 1) / 2 edges. Requires n >= 1.
SensingGraph complete(int n, double weight = 1.0);

/// A uniformly random labelled spanning tree (decoded from a random Pruefer
/// sequence), so the result always satisfies Assumption 1, plus every other
/// pair (i, j), visited in lexicographic order, with probability
/// `extra_edge_probability` in [0, 1]. Uses std::mt19937_64 with the
/// project's own integer and real draws, so equal (n, p, seed) give the same
/// graph on every platform and standard library. Requires n >= 1. The extra
/// edges cost O(n^2) time when extra_edge_probability > 0; O(n) otherwise.
SensingGraph random_connected(int n, double extra_edge_probability, std::uint64_t seed,
                              double weight = 1.0);

/// Symmetric k-nearest-neighbour graph of the columns of `positions` (d x n):
/// edge (i, j) when j is among the k nearest points to i, or i among the k
/// nearest to j. Distance ties are broken by the smaller index. Requires
/// d >= 1, n >= 2, 1 <= k <= n - 1 and finite positions. Throws when the
/// result is disconnected unless options.allow_disconnected. Exact, by a search of
/// growing shells in a cell grid on the first min(d, 3) coordinates: O(n k) time for
/// points of bounded density (10^6 uniform planar points with k = 6: 1.9 s,
/// bench/README.md).
SensingGraph k_nearest(const Eigen::Ref<const Eigen::MatrixXd>& positions, int k, double weight = 1.0,
                       SensingGraph::Options options = {});

/// Random geometric (disc) graph: edge (i, j) when ||p_i - p_j|| < radius,
/// for the columns of `positions` (d x n). Uses a uniform cell list on the
/// first min(d, 3) coordinates, so the cost is O(n log n + number of close
/// pairs) for points of bounded density. Requires d >= 1, n >= 1, finite
/// positions and a positive finite radius. Throws when the result is
/// disconnected unless options.allow_disconnected.
SensingGraph random_geometric(const Eigen::Ref<const Eigen::MatrixXd>& positions, double radius,
                              double weight = 1.0, SensingGraph::Options options = {});

/// Short human-readable summary, e.g. "ring(6), 6 edges",
/// "star(5, center 2), 4 edges", "graph(7), 9 edges, 2 components, a_ij in [0.5, 2]".
/// The topology is recognised from the edges (ring, path, star, complete, tree)
/// rather than remembered from the generator.
std::string describe(const SensingGraph& graph);

}  // namespace rendezvous
