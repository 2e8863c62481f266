#include "rendezvous/graph/sensing_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "rendezvous/error.hpp"

namespace rendezvous {

namespace {

bool valid_weight(double w) { return std::isfinite(w) && w > 0.0; }

// Connected components of the CSR graph by breadth-first search.
int count_components(int num_nodes, const std::vector<int>& offsets,
                     const std::vector<Neighbour>& neighbours) {
  std::vector<char> seen(static_cast<std::size_t>(num_nodes), 0);
  std::vector<int> queue;
  queue.reserve(static_cast<std::size_t>(num_nodes));
  int components = 0;
  for (int root = 0; root < num_nodes; ++root) {
    if (seen[root]) continue;
    ++components;
    seen[root] = 1;
    queue.clear();
    queue.push_back(root);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int u = queue[head];
      for (int k = offsets[u]; k < offsets[u + 1]; ++k) {
        const int v = neighbours[k].j;
        if (!seen[v]) {
          seen[v] = 1;
          queue.push_back(v);
        }
      }
    }
  }
  return components;
}

}  // namespace

SensingGraph::SensingGraph(int num_nodes, std::vector<Edge> edges, Options options)
    : num_nodes_(num_nodes), options_(options) {
  require(num_nodes >= 1, "SensingGraph: num_nodes must be >= 1, got ", num_nodes);
  require(edges.size() <= static_cast<std::size_t>(std::numeric_limits<int>::max() / 2),
          "SensingGraph: too many edges (", edges.size(), ")");

  // Per-edge checks, in input order, reporting the edge as the caller gave it.
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const Edge& edge = edges[e];
    for (const int node : {edge.i, edge.j}) {
      require(node >= 0 && node < num_nodes, "SensingGraph: edge ", e, " (", edge.i, ", ", edge.j,
              "): node ", node, " out of range [0, ", num_nodes, ")");
    }
    require(edge.i != edge.j, "SensingGraph: edge ", e, " (", edge.i, ", ", edge.j, ") is a self-loop");
    require(valid_weight(edge.weight), "SensingGraph: edge ", e, " (", edge.i, ", ", edge.j,
            "): weight a_ij must be positive and finite, got ", edge.weight);
  }

  // CSR: each undirected edge appears in N_i and N_j with the same a_ij (5).
  offsets_.assign(static_cast<std::size_t>(num_nodes) + 1, 0);
  for (const Edge& edge : edges) {
    ++offsets_[edge.i + 1];
    ++offsets_[edge.j + 1];
  }
  for (int i = 0; i < num_nodes; ++i) offsets_[i + 1] += offsets_[i];
  neighbours_.resize(2 * edges.size());
  {
    std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const Edge& edge = edges[e];
      const int id = static_cast<int>(e);
      neighbours_[fill[edge.i]++] = Neighbour{edge.j, edge.weight, id};
      neighbours_[fill[edge.j]++] = Neighbour{edge.i, edge.weight, id};
    }
  }
  for (int i = 0; i < num_nodes; ++i) {
    std::sort(neighbours_.begin() + offsets_[i], neighbours_.begin() + offsets_[i + 1],
              [](const Neighbour& a, const Neighbour& b) {
                return a.j != b.j ? a.j < b.j : a.edge < b.edge;
              });
  }

  // Duplicates are adjacent after sorting by (j, edge). Report the earliest
  // duplicating edge in input order together with the first edge it repeats,
  // as a sequential scan of the input would.
  int dup = -1;
  int original = -1;
  for (int i = 0; i < num_nodes; ++i) {
    int group_start = offsets_[i];
    for (int k = offsets_[i] + 1; k < offsets_[i + 1]; ++k) {
      if (neighbours_[k].j != neighbours_[group_start].j) {
        group_start = k;
      } else if (dup < 0 || neighbours_[k].edge < dup) {
        dup = neighbours_[k].edge;
        original = neighbours_[group_start].edge;
      }
    }
  }
  if (dup >= 0) {
    const Edge& d = edges[dup];
    const Edge& o = edges[original];
    require(false, "SensingGraph: edge ", dup, " (", d.i, ", ", d.j, ") duplicates edge ", original,
            " (", o.i, ", ", o.j, ")");
  }

  num_components_ = count_components(num_nodes, offsets_, neighbours_);
  require(options.allow_disconnected || num_components_ == 1,
          "SensingGraph: graph is disconnected: ", num_components_,
          " components; Assumption 1 requires a connected graph (set allow_disconnected to opt "
          "in)");

  for (Edge& edge : edges) {
    if (edge.i > edge.j) std::swap(edge.i, edge.j);
  }
  edges_ = std::move(edges);
}

void SensingGraph::check_node(int i, const char* what) const {
  require(i >= 0 && i < num_nodes_, "SensingGraph::", what, ": node ", i, " out of range [0, ",
          num_nodes_, ")");
}

std::span<const Neighbour> SensingGraph::neighbours(int i) const {
  check_node(i, "neighbours");
  return {neighbours_.data() + offsets_[i], static_cast<std::size_t>(offsets_[i + 1] - offsets_[i])};
}

int SensingGraph::degree(int i) const {
  check_node(i, "degree");
  return offsets_[i + 1] - offsets_[i];
}

double SensingGraph::weight(int i, int j) const {
  check_node(i, "weight");
  check_node(j, "weight");
  const auto row = neighbours(i);
  const auto it = std::lower_bound(row.begin(), row.end(), j,
                                   [](const Neighbour& n, int value) { return n.j < value; });
  return (it != row.end() && it->j == j) ? it->a_ij : 0.0;
}

Eigen::MatrixXd SensingGraph::adjacency_matrix() const {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(num_nodes_, num_nodes_);
  for (const Edge& edge : edges_) {
    a(edge.i, edge.j) = edge.weight;
    a(edge.j, edge.i) = edge.weight;
  }
  return a;
}

Eigen::MatrixXd SensingGraph::laplacian() const {
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(num_nodes_, num_nodes_);
  for (const Edge& edge : edges_) {
    l(edge.i, edge.j) -= edge.weight;
    l(edge.j, edge.i) -= edge.weight;
    l(edge.i, edge.i) += edge.weight;
    l(edge.j, edge.j) += edge.weight;
  }
  return l;
}

SensingGraph SensingGraph::with_uniform_weight(double w) const {
  require(valid_weight(w),
          "SensingGraph::with_uniform_weight: weight a_ij must be positive and "
          "finite, got ",
          w);
  SensingGraph copy = *this;
  for (Edge& edge : copy.edges_) edge.weight = w;
  for (Neighbour& n : copy.neighbours_) n.a_ij = w;
  return copy;
}

}  // namespace rendezvous
