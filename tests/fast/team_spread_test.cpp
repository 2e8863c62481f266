// The final spread of large teams (convex hull in 2-D, pruned pair search in 3-D)
// against brute force over all pairs.

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../../src/fast/fast_kernels.hpp"

namespace rendezvous::fast {
namespace {

double brute_force(const std::vector<double>& q, int n, int d) {
  double best = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double d2 = 0.0;
      for (int c = 0; c < d; ++c) d2 += (q[c * n + i] - q[c * n + j]) * (q[c * n + i] - q[c * n + j]);
      best = std::max(best, std::sqrt(d2));
    }
  return best;
}

TEST(TeamSpread, LargeTeamsMatchBruteForceIn2DAnd3D) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int d : {2, 3}) {
    const int n = 6000;  // above the 4096 threshold of the exact all-pairs path
    std::vector<double> q(static_cast<std::size_t>(d) * n);
    for (double& v : q) v = normal(rng);
    const double spread = team_spread(q, n, d);
    EXPECT_TRUE(std::isfinite(spread)) << "d = " << d;
    EXPECT_DOUBLE_EQ(spread, brute_force(q, n, d)) << "d = " << d;
  }
}

}  // namespace
}  // namespace rendezvous::fast
