#pragma once

#include <cstdint>
#include <vector>

#include "rendezvous/fast/fast_problem.hpp"

namespace rendezvous::fast {

/// Order of points along a Morton (Z-order) curve on a 2^16 x 2^16 grid over their
/// bounding box: result[k] is the index of the k-th point. Ties keep index order.
std::vector<int> morton_order(const std::vector<double>& x, const std::vector<double>& y);

/// A swarm for the benchmarks: n points uniform in a square of side sqrt(n / density),
/// already in Morton order, and the random geometric graph joining points closer
/// than radius = sqrt(mean_degree / (pi * density)) (expected degree mean_degree,
/// less at the border). Built with a cell list in O(n + |E|) memory and time, without
/// SensingGraph (the graph need not be connected: a swarm of 10^6 rarely is).
struct Swarm {
  std::vector<double> x, y;
  std::vector<FastProblem::TeamEdge> edges;
  double side = 0.0, radius = 0.0;
};
Swarm random_geometric_swarm(int n, double mean_degree, std::uint64_t seed, double density = 1.0);

/// A FastProblem of n unicycles (TurtleBot3 Burger parameters, Experiment 1's gains) or
/// planar point masses on the swarm, at rest with random headings.
FastProblem swarm_problem(const Swarm& swarm, ModelKind kind, double delta, double duration,
                          std::uint64_t seed);

}  // namespace rendezvous::fast
