#include "rendezvous/graph/generators.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include "rendezvous/error.hpp"

namespace rendezvous {

namespace {

// Largest n whose complete graph keeps 2 * num_edges within int.
constexpr int kMaxCompleteNodes = 46340;

void check_weight(const char* generator, double weight) {
  require(std::isfinite(weight) && weight > 0.0, generator,
          ": weight a_ij must be positive and finite, got ", weight);
}

void check_positions(const char* generator, const Eigen::Ref<const Eigen::MatrixXd>& positions,
                     int min_points) {
  require(positions.rows() >= 1, generator,
          ": positions must be d x n with d >= 1, got d = ", positions.rows());
  require(positions.cols() >= min_points, generator, ": positions must have at least ", min_points,
          " columns (points), got ", positions.cols());
  require(positions.cols() <= std::numeric_limits<int>::max(), generator, ": too many points, got ",
          positions.cols());
  for (Eigen::Index c = 0; c < positions.cols(); ++c) {
    for (Eigen::Index r = 0; r < positions.rows(); ++r) {
      require(std::isfinite(positions(r, c)), generator, ": position of point ", c,
              " must be finite, got ", positions(r, c), " in coordinate ", r);
    }
  }
}

std::vector<Edge> to_edges(const std::vector<std::pair<int, int>>& pairs, double weight) {
  std::vector<Edge> edges;
  edges.reserve(pairs.size());
  for (const auto& [i, j] : pairs) edges.push_back(Edge{i, j, weight});
  return edges;
}

// Portable draws from std::mt19937_64 (whose output sequence is fixed by the
// standard, unlike std::uniform_*_distribution).

// Uniform integer in [0, m), m >= 1, by rejection of the biased low range.
std::uint64_t draw_index(std::mt19937_64& rng, std::uint64_t m) {
  const std::uint64_t threshold = (0 - m) % m;  // 2^64 mod m
  for (;;) {
    const std::uint64_t x = rng();
    if (x >= threshold) return x % m;
  }
}

// Uniform real in [0, 1) with 53 random bits.
double draw_unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

SensingGraph ring(int n, double weight) {
  require(n >= 3, "ring: n must be >= 3, got ", n);
  check_weight("ring", weight);
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) edges.push_back(Edge{i, (i + 1) % n, weight});
  return SensingGraph(n, std::move(edges));
}

SensingGraph path(int n, double weight) {
  require(n >= 2, "path: n must be >= 2, got ", n);
  check_weight("path", weight);
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(n - 1));
  for (int i = 0; i + 1 < n; ++i) edges.push_back(Edge{i, i + 1, weight});
  return SensingGraph(n, std::move(edges));
}

SensingGraph star(int n, int center, double weight) {
  require(n >= 2, "star: n must be >= 2, got ", n);
  require(center >= 0 && center < n, "star: center must be in [0, ", n, "), got ", center);
  check_weight("star", weight);
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(n - 1));
  for (int i = 0; i < n; ++i) {
    if (i != center) edges.push_back(Edge{center, i, weight});
  }
  return SensingGraph(n, std::move(edges));
}

SensingGraph complete(int n, double weight) {
  require(n >= 1, "complete: n must be >= 1, got ", n);
  require(n <= kMaxCompleteNodes, "complete: n must be <= ", kMaxCompleteNodes, ", got ", n);
  check_weight("complete", weight);
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n - 1) / 2);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) edges.push_back(Edge{i, j, weight});
  }
  return SensingGraph(n, std::move(edges));
}

SensingGraph random_connected(int n, double extra_edge_probability, std::uint64_t seed, double weight) {
  require(n >= 1, "random_connected: n must be >= 1, got ", n);
  require(extra_edge_probability >= 0.0 && extra_edge_probability <= 1.0,
          "random_connected: extra_edge_probability must be in [0, 1], got ", extra_edge_probability);
  check_weight("random_connected", weight);

  std::mt19937_64 rng(seed);
  std::vector<std::pair<int, int>> pairs;

  // Spanning tree: decode a uniform random Pruefer sequence of length n - 2
  // (linear-time decoding). This makes Assumption 1 hold by construction.
  if (n == 2) {
    pairs.emplace_back(0, 1);
  } else if (n >= 3) {
    std::vector<int> code(static_cast<std::size_t>(n - 2));
    std::vector<int> degree(static_cast<std::size_t>(n), 1);
    for (int& v : code) {
      v = static_cast<int>(draw_index(rng, static_cast<std::uint64_t>(n)));
      ++degree[v];
    }
    int ptr = 0;
    while (degree[ptr] != 1) ++ptr;
    int leaf = ptr;
    for (const int v : code) {
      pairs.emplace_back(std::min(leaf, v), std::max(leaf, v));
      if (--degree[v] == 1 && v < ptr) {
        leaf = v;
      } else {
        ++ptr;
        while (degree[ptr] != 1) ++ptr;
        leaf = ptr;
      }
    }
    pairs.emplace_back(std::min(leaf, n - 1), std::max(leaf, n - 1));
  }

  // Extra edges: every pair not in the tree, in lexicographic order.
  if (extra_edge_probability > 0.0) {
    std::vector<std::vector<int>> tree(static_cast<std::size_t>(n));
    for (const auto& [i, j] : pairs) tree[i].push_back(j);
    std::vector<char> in_tree(static_cast<std::size_t>(n), 0);
    const std::size_t tree_edges = pairs.size();
    for (int i = 0; i < n; ++i) {
      for (const int j : tree[i]) in_tree[j] = 1;
      for (int j = i + 1; j < n; ++j) {
        if (in_tree[j]) continue;
        if (draw_unit(rng) < extra_edge_probability) pairs.emplace_back(i, j);
      }
      for (const int j : tree[i]) in_tree[j] = 0;
    }
    require(pairs.size() - tree_edges <= static_cast<std::size_t>(std::numeric_limits<int>::max() / 4),
            "random_connected: too many edges for n = ", n);
  }
  return SensingGraph(n, to_edges(pairs, weight));
}

SensingGraph k_nearest(const Eigen::Ref<const Eigen::MatrixXd>& positions, int k, double weight,
                       SensingGraph::Options options) {
  check_positions("k_nearest", positions, 2);
  const int n = static_cast<int>(positions.cols());
  require(k >= 1 && k <= n - 1, "k_nearest: k must be in [1, ", n - 1, "] for ", n, " points, got ", k);
  check_weight("k_nearest", weight);

  // Cell grid on the first min(d, 3) coordinates with about max(2, k/2) points per
  // cell. Each point searches shells of cells (Chebyshev rings R = 0, 1, ...) around
  // its own until the k-th nearest candidate is closer than R cell sides: every point
  // not yet seen is at least that far (its cell is R cells away in some coordinate,
  // and the projection does not lengthen distances), so the result is exact,
  // including the tie order. O(n k) for points of bounded density.
  const int gd = static_cast<int>(std::min<Eigen::Index>(positions.rows(), 3));
  // Exact only while squared distances are finite: the largest one is at most the
  // sum over every coordinate of its span squared.
  double span_sq = 0.0;
  for (Eigen::Index d = 0; d < positions.rows(); ++d) {
    const double span = positions.row(d).maxCoeff() - positions.row(d).minCoeff();
    span_sq += span * span;
    require(std::isfinite(span_sq), "k_nearest: positions span ", span, " in coordinate ", d,
            ", so squared distances overflow (spans up to about 1e150 are supported)");
  }
  std::array<double, 3> lo{0, 0, 0}, extent{0, 0, 0};
  for (int d = 0; d < gd; ++d) {
    lo[d] = positions.row(d).minCoeff();
    extent[d] = positions.row(d).maxCoeff() - lo[d];
  }
  const double per_cell = std::max(2.0, k / 2.0);
  double side = 0.0;
  std::array<bool, 3> active{false, false, false};
  for (int d = 0; d < gd; ++d) active[d] = extent[d] > 0.0;
  for (int pass = 0; pass < 3; ++pass) {  // dimensions thinner than a cell do not count
    double log_volume = 0.0;              // in logs: a product of three spans near 1e150 overflows
    int dims = 0;
    for (int d = 0; d < gd; ++d)
      if (active[d]) {
        log_volume += std::log(extent[d]);
        ++dims;
      }
    side = dims == 0 ? 1.0 : std::exp((log_volume + std::log(per_cell / n)) / dims);
    for (int d = 0; d < gd; ++d) active[d] = active[d] && extent[d] >= side;
  }
  if (!(side > 0.0) || !std::isfinite(side)) side = 1.0;
  // Cell counts and coordinates are computed in double and clamped before the
  // conversion, which is undefined for values beyond int64.
  constexpr double kMaxCellsPerDim = 1 << 20;
  const auto cell_index = [](double x, double max_index) {
    return static_cast<std::int64_t>(std::clamp(x, 0.0, max_index));
  };
  std::array<std::int64_t, 3> cells{1, 1, 1};
  auto count_cells = [&] {
    std::int64_t total = 1;  // at most 2^60
    for (int d = 0; d < gd; ++d) {
      cells[d] = cell_index(extent[d] / side, kMaxCellsPerDim - 1) + 1;
      total *= cells[d];
    }
    return total;
  };
  while (count_cells() > 4 * static_cast<std::int64_t>(n) + 64) side *= 2.0;
  auto cell_coord = [&](int p, int d) {
    return cell_index((positions(d, p) - lo[d]) / side, static_cast<double>(cells[d] - 1));
  };
  auto flat = [&](std::int64_t c0, std::int64_t c1, std::int64_t c2) {
    return static_cast<std::size_t>(c0 + cells[0] * (c1 + cells[1] * c2));
  };
  const std::size_t num_cells = static_cast<std::size_t>(cells[0] * cells[1] * cells[2]);
  std::vector<int> start(num_cells + 1, 0), items(static_cast<std::size_t>(n));
  std::vector<std::array<std::int64_t, 3>> coord(static_cast<std::size_t>(n), {0, 0, 0});
  for (int p = 0; p < n; ++p) {
    for (int d = 0; d < gd; ++d) coord[p][d] = cell_coord(p, d);
    ++start[flat(coord[p][0], coord[p][1], coord[p][2]) + 1];
  }
  for (std::size_t c = 0; c < num_cells; ++c) start[c + 1] += start[c];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int p = 0; p < n; ++p) items[fill[flat(coord[p][0], coord[p][1], coord[p][2])]++] = p;
  }
  const std::int64_t max_ring = std::max({cells[0], cells[1], cells[2]});

  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(k));
  std::vector<std::pair<double, int>> candidates;
  for (int i = 0; i < n; ++i) {
    candidates.clear();
    const auto& ci = coord[i];
    for (std::int64_t R = 0;; ++R) {
      std::array<std::int64_t, 3> a{0, 0, 0}, b{0, 0, 0};
      for (int d = 0; d < gd; ++d) {
        a[d] = std::max<std::int64_t>(0, ci[d] - R);
        b[d] = std::min<std::int64_t>(cells[d] - 1, ci[d] + R);
      }
      for (std::int64_t z = a[2]; z <= b[2]; ++z)
        for (std::int64_t y = a[1]; y <= b[1]; ++y)
          for (std::int64_t x = a[0]; x <= b[0]; ++x) {
            const std::int64_t cheb =
                std::max({std::abs(x - ci[0]), std::abs(y - ci[1]), std::abs(z - ci[2])});
            if (cheb != R) continue;  // an inner shell, already visited
            const std::size_t c = flat(x, y, z);
            for (int t = start[c]; t < start[c + 1]; ++t) {
              const int j = items[t];
              if (j != i)
                candidates.emplace_back((positions.col(i) - positions.col(j)).squaredNorm(), j);
            }
          }
      if (static_cast<int>(candidates.size()) >= k) {
        // Lexicographic (distance, index) order breaks ties by the smaller index.
        std::nth_element(candidates.begin(), candidates.begin() + (k - 1), candidates.end());
        const double reach = static_cast<double>(R) * side;
        if (candidates[k - 1].first < reach * reach) break;
      }
      if (R >= max_ring) break;  // every point has been seen
    }
    for (int r = 0; r < k; ++r) {
      const int j = candidates[r].second;
      pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return SensingGraph(n, to_edges(pairs, weight), options);
}

SensingGraph random_geometric(const Eigen::Ref<const Eigen::MatrixXd>& positions, double radius,
                              double weight, SensingGraph::Options options) {
  check_positions("random_geometric", positions, 1);
  require(std::isfinite(radius) && radius > 0.0,
          "random_geometric: radius must be positive and finite, got ", radius);
  check_weight("random_geometric", weight);
  const int n = static_cast<int>(positions.cols());
  const int grid_dims = static_cast<int>(std::min<Eigen::Index>(positions.rows(), 3));

  // Cell list on the first grid_dims coordinates. A cell side >= radius means
  // every pair closer than radius lies in the same or an adjacent cell. The
  // side is enlarged when the points span many radii, so cell indices stay
  // small (the cost then grows, but the result is still exact).
  using Key = std::array<std::int64_t, 3>;
  const Eigen::VectorXd lo = positions.topRows(grid_dims).rowwise().minCoeff();
  const double extent = (positions.topRows(grid_dims).rowwise().maxCoeff() - lo).maxCoeff();
  require(std::isfinite(extent), "random_geometric: positions span too large a range");
  const double cell = std::max(radius, extent * 1e-9);

  std::vector<Key> keys(static_cast<std::size_t>(n), Key{0, 0, 0});
  for (int p = 0; p < n; ++p) {
    for (int d = 0; d < grid_dims; ++d) {
      keys[p][d] = static_cast<std::int64_t>(std::floor((positions(d, p) - lo(d)) / cell));
    }
  }
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int p = 0; p < n; ++p) order[p] = p;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return keys[a] != keys[b] ? keys[a] < keys[b] : a < b; });
  // Unique cells and where their points start in `order`.
  std::vector<Key> cells;
  std::vector<int> starts;
  for (int r = 0; r < n; ++r) {
    if (cells.empty() || keys[order[r]] != cells.back()) {
      cells.push_back(keys[order[r]]);
      starts.push_back(r);
    }
  }
  starts.push_back(n);

  // Neighbour offsets in {-1, 0, 1}^grid_dims, keeping only those that are
  // lexicographically positive so each pair of distinct cells is visited once.
  std::vector<Key> offsets;
  const int num_offsets = grid_dims == 1 ? 3 : grid_dims == 2 ? 9 : 27;
  for (int code = 0; code < num_offsets; ++code) {
    Key off{0, 0, 0};
    int rest = code;
    for (int d = 0; d < grid_dims; ++d) {
      off[d] = rest % 3 - 1;
      rest /= 3;
    }
    if (off > Key{0, 0, 0}) offsets.push_back(off);
  }

  const double radius_sq = radius * radius;
  std::vector<std::pair<int, int>> pairs;
  auto test = [&](int a, int b) {
    // Edge when ||p_a - p_b|| < radius.
    if ((positions.col(a) - positions.col(b)).squaredNorm() < radius_sq) {
      pairs.emplace_back(std::min(a, b), std::max(a, b));
    }
  };
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const int begin = starts[c];
    const int end = starts[c + 1];
    for (int r = begin; r < end; ++r) {
      for (int s = r + 1; s < end; ++s) test(order[r], order[s]);
    }
    for (const Key& off : offsets) {
      const Key target{cells[c][0] + off[0], cells[c][1] + off[1], cells[c][2] + off[2]};
      const auto it =
          std::lower_bound(cells.begin() + static_cast<std::ptrdiff_t>(c) + 1, cells.end(), target);
      if (it == cells.end() || *it != target) continue;
      const std::size_t t = static_cast<std::size_t>(it - cells.begin());
      for (int r = begin; r < end; ++r) {
        for (int s = starts[t]; s < starts[t + 1]; ++s) test(order[r], order[s]);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return SensingGraph(n, to_edges(pairs, weight), options);
}

std::string describe(const SensingGraph& graph) {
  const int n = graph.num_nodes();
  const int m = graph.num_edges();
  int min_degree = n;
  int max_degree = 0;
  int max_degree_node = 0;
  int leaves = 0;
  for (int i = 0; i < n; ++i) {
    const int d = graph.degree(i);
    min_degree = std::min(min_degree, d);
    if (d > max_degree) {
      max_degree = d;
      max_degree_node = i;
    }
    if (d == 1) ++leaves;
  }
  const bool connected = graph.is_connected();
  const bool tree = connected && m == n - 1;

  std::ostringstream os;
  if (connected && n >= 3 && min_degree == 2 && max_degree == 2) {
    os << "ring(" << n << ")";
  } else if (tree && n >= 2 && leaves == 2 && max_degree <= 2) {
    os << "path(" << n << ")";
  } else if (tree && n >= 4 && max_degree == n - 1) {
    os << "star(" << n << ", center " << max_degree_node << ")";
  } else if (n >= 4 && static_cast<long long>(m) == static_cast<long long>(n) * (n - 1) / 2) {
    os << "complete(" << n << ")";
  } else if (tree && n >= 2) {
    os << "tree(" << n << ")";
  } else {
    os << "graph(" << n << ")";
  }
  os << ", " << m << (m == 1 ? " edge" : " edges");
  if (!connected) os << ", " << graph.num_components() << " components";

  if (m > 0) {
    double lo = graph.edges().front().weight;
    double hi = lo;
    for (const Edge& e : graph.edges()) {
      lo = std::min(lo, e.weight);
      hi = std::max(hi, e.weight);
    }
    if (lo != hi) {
      os << ", a_ij in [" << lo << ", " << hi << "]";
    } else if (lo != 1.0) {
      os << ", a_ij = " << lo;
    }
  }
  return os.str();
}

}  // namespace rendezvous
