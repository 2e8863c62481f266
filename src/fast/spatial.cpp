#include "rendezvous/fast/spatial.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "rendezvous/error.hpp"
#include "rendezvous/model/unicycle.hpp"

namespace rendezvous::fast {
namespace {

std::uint32_t spread_bits(std::uint32_t v) {  // 16 bits -> even bits of 32
  v &= 0xFFFF;
  v = (v | (v << 8)) & 0x00FF00FF;
  v = (v | (v << 4)) & 0x0F0F0F0F;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}

double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<int> morton_order(const std::vector<double>& x, const std::vector<double>& y) {
  require(x.size() == y.size(), "morton_order: x and y differ in size");
  const std::size_t n = x.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (n == 0) return order;
  const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
  const auto [ylo, yhi] = std::minmax_element(y.begin(), y.end());
  const double sx = *xhi > *xlo ? 65535.0 / (*xhi - *xlo) : 0.0;
  const double sy = *yhi > *ylo ? 65535.0 / (*yhi - *ylo) : 0.0;
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = static_cast<std::uint32_t>((x[i] - *xlo) * sx);
    const auto cy = static_cast<std::uint32_t>((y[i] - *ylo) * sy);
    key[i] = (static_cast<std::uint64_t>(spread_bits(cx) | (spread_bits(cy) << 1)) << 32) | i;
  }
  std::sort(key.begin(), key.end());
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<int>(key[k] & 0xFFFFFFFFu);
  return order;
}

Swarm random_geometric_swarm(int n, double mean_degree, std::uint64_t seed, double density) {
  require(n >= 1, "random_geometric_swarm: n must be >= 1, got ", n);
  require(mean_degree > 0 && density > 0, "random_geometric_swarm: mean_degree and density > 0");
  Swarm s;
  s.side = std::sqrt(n / density);
  s.radius = std::sqrt(mean_degree / (M_PI * density));
  std::mt19937_64 rng(seed);
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x[i] = unit(rng) * s.side;
    y[i] = unit(rng) * s.side;
  }
  const std::vector<int> order = morton_order(x, y);
  s.x.resize(n);
  s.y.resize(n);
  for (int k = 0; k < n; ++k) {
    s.x[k] = x[order[k]];
    s.y[k] = y[order[k]];
  }
  // Cell list with cells of side >= radius, counting sort by cell.
  const int cells = std::max(1, static_cast<int>(s.side / s.radius));
  const double cw = s.side / cells;
  auto cell_of = [&](double v) { return std::min(cells - 1, static_cast<int>(v / cw)); };
  std::vector<int> start(static_cast<std::size_t>(cells) * cells + 1, 0), items(n);
  for (int i = 0; i < n; ++i) ++start[cell_of(s.y[i]) * cells + cell_of(s.x[i]) + 1];
  for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < n; ++i) items[fill[cell_of(s.y[i]) * cells + cell_of(s.x[i])]++] = i;
  }
  const double r2 = s.radius * s.radius;
  s.edges.reserve(static_cast<std::size_t>(n * mean_degree / 2 * 1.05));
  for (int i = 0; i < n; ++i) {
    const int cx = cell_of(s.x[i]), cy = cell_of(s.y[i]);
    for (int yy = std::max(0, cy - 1); yy <= std::min(cells - 1, cy + 1); ++yy)
      for (int xx = std::max(0, cx - 1); xx <= std::min(cells - 1, cx + 1); ++xx) {
        const int c = yy * cells + xx;
        for (int k = start[c]; k < start[c + 1]; ++k) {
          const int j = items[k];
          if (j <= i) continue;
          const double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
          if (dx * dx + dy * dy < r2) s.edges.push_back({i, j, 1.0});
        }
      }
  }
  return s;
}

FastProblem swarm_problem(const Swarm& swarm, ModelKind kind, double delta, double duration,
                          std::uint64_t seed) {
  require(kind != ModelKind::kPointMass3, "swarm_problem: planar models only");
  const int n = static_cast<int>(swarm.x.size());
  FastProblem p;
  p.model = kind;
  p.robots_per_team = n;
  p.edges = swarm.edges;
  const UnicycleParameters b = UnicycleParameters::turtlebot3_burger();
  p.mass.assign(n, b.mass);
  p.k_c.assign(n, 5.0);
  p.gamma.assign(n, 0.5);
  std::mt19937_64 rng(seed);
  if (kind == ModelKind::kUnicycle) {
    p.inertia.assign(n, b.inertia);
    p.head_offset.assign(n, b.head_offset);
    p.num_params = 2;
    p.initial_state.assign(5, std::vector<double>(n, 0.0));
    for (int i = 0; i < n; ++i) {
      const double phi = (2.0 * unit(rng) - 1.0) * M_PI;
      // centroid such that the head point (11) is at the swarm position
      p.initial_state[0][i] = swarm.x[i] - b.head_offset * std::cos(phi);
      p.initial_state[1][i] = swarm.y[i] - b.head_offset * std::sin(phi);
      p.initial_state[2][i] = phi;
    }
  } else {
    p.drag.assign(n, 0.0);
    p.num_params = 1;
    p.initial_state.assign(4, std::vector<double>(n, 0.0));
    p.initial_state[0] = swarm.x;
    p.initial_state[1] = swarm.y;
  }
  p.initial_theta_hat.assign(p.num_params, std::vector<double>(n, 0.0));
  p.delta = delta;
  p.duration = duration;
  return p;
}

}  // namespace rendezvous::fast
