#pragma once

#include <span>
#include <vector>

#include <Eigen/Dense>

namespace rendezvous {

/// One undirected sensing channel between robots i and j (Section II,
/// edge set E). The weight is the gain a_ij = a_ji > 0 of (5).
struct Edge {
  int i;
  int j;
  double weight = 1.0;
};

/// One entry of a robot's neighbour set N_i: the neighbour j, the gain a_ij of
/// (5) and the index of the undirected edge in SensingGraph::edges().
struct Neighbour {
  int j;
  double a_ij;
  int edge;
};

/// Construction options of SensingGraph, spelled SensingGraph::Options. (Declared
/// at namespace scope so that `Options options = {}` works as a default
/// argument inside the class with GCC.)
struct SensingGraphOptions {
  /// Accept a graph that violates Assumption 1 (e.g. to study what fails).
  bool allow_disconnected = false;
};

/// The fixed undirected sensing graph G = (V, E) of Section II, with the
/// weights a_ij of (5). Nodes are 0-based: robot i of the paper is node i - 1.
///
/// Immutable after construction. The constructor validates the edge list and,
/// unless Options::allow_disconnected is set, Assumption 1 (G is connected).
/// Neighbour sets are stored in compressed sparse row form (one offset array
/// plus one flat array), each N_i sorted by j, so neighbours(i) is a
/// contiguous span suitable for the per-step sum of (5).
class SensingGraph {
 public:
  using Options = SensingGraphOptions;

  /// Throws InvalidArgument when num_nodes < 1, or an edge is a self-loop,
  /// has a node outside [0, num_nodes), duplicates an earlier edge (in either
  /// orientation), has a non-positive or non-finite weight, or when the graph
  /// is disconnected and options.allow_disconnected is false.
  SensingGraph(int num_nodes, std::vector<Edge> edges, Options options = {});

  int num_nodes() const { return num_nodes_; }
  int num_edges() const { return static_cast<int>(edges_.size()); }

  /// The edges in input order, each normalised so that i < j.
  const std::vector<Edge>& edges() const { return edges_; }

  /// N_i, sorted by j. Throws InvalidArgument when i is out of range.
  std::span<const Neighbour> neighbours(int i) const;
  /// |N_i|. Throws InvalidArgument when i is out of range.
  int degree(int i) const;
  /// a_ij of (5): the edge weight when i and j are adjacent, 0 otherwise.
  /// Throws InvalidArgument when i or j is out of range.
  double weight(int i, int j) const;

  /// Assumption 1.
  bool is_connected() const { return num_components_ == 1; }
  int num_components() const { return num_components_; }
  const Options& options() const { return options_; }

  /// Dense A = [a_ij], num_nodes() x num_nodes(), symmetric, zero diagonal.
  Eigen::MatrixXd adjacency_matrix() const;
  /// Dense weighted Laplacian L = D - A with D = diag(sum_j a_ij).
  Eigen::MatrixXd laplacian() const;

  /// The same edges with every a_ij = w (the experiment of Section V uses
  /// a_ij = 1). Throws InvalidArgument unless w is positive and finite.
  SensingGraph with_uniform_weight(double w) const;

 private:
  void check_node(int i, const char* what) const;

  int num_nodes_;
  Options options_;
  std::vector<Edge> edges_;
  std::vector<int> offsets_;           // size num_nodes_ + 1
  std::vector<Neighbour> neighbours_;  // size 2 * num_edges()
  int num_components_ = 0;
};

}  // namespace rendezvous
