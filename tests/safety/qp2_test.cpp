#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/safety/qp2.hpp"

namespace rendezvous {
namespace {

const Eigen::Vector2d kBox(0.22, 0.284);  // a Burger's (v, l omega) with l = 0.1

bool feasible(const Eigen::Vector2d& u, const std::vector<HalfPlane>& planes, double tol) {
  if (std::abs(u[0]) > kBox[0] + tol || std::abs(u[1]) > kBox[1] + tol) return false;
  for (const HalfPlane& h : planes)
    if (h.a.dot(u) > h.b + tol) return false;
  return true;
}

TEST(SolveQp2, AFeasibleTargetIsItsOwnMinimiser) {
  const std::vector<HalfPlane> planes = {{{1.0, 0.0}, 0.3}, {{0.0, -1.0}, 0.1}};
  const Qp2Solution s = solve_qp2({0.1, 0.05}, planes, kBox);
  EXPECT_TRUE(s.feasible);
  EXPECT_EQ(s.u, Eigen::Vector2d(0.1, 0.05));
  EXPECT_EQ(s.num_active, 0);
}

TEST(SolveQp2, OneActiveConstraintGivesTheKktProjection) {
  // KKT: u - target = -lambda a, lambda >= 0, a^T u = b.
  const Eigen::Vector2d a(0.6, 0.8), target(0.2, 0.1);
  const double b = 0.05;
  const std::vector<HalfPlane> planes = {{a, b}};
  const Qp2Solution s = solve_qp2(target, planes, kBox);
  ASSERT_TRUE(s.feasible);
  EXPECT_EQ(s.num_active, 1);
  EXPECT_NEAR(a.dot(s.u), b, 1e-15);
  const Eigen::Vector2d step = target - s.u;
  const double lambda = step.dot(a) / a.squaredNorm();
  EXPECT_GT(lambda, 0.0);
  EXPECT_LT((step - lambda * a).norm(), 1e-15);  // parallel to a
  EXPECT_NEAR(lambda, (a.dot(target) - b) / a.squaredNorm(), 1e-15);
}

TEST(SolveQp2, ConflictingConstraintsAreInfeasible) {
  const std::vector<HalfPlane> planes = {{{1.0, 0.0}, -0.05}, {{-1.0, 0.0}, -0.05}};
  const Qp2Solution s = solve_qp2({0.1, 0.1}, planes, kBox);
  EXPECT_FALSE(s.feasible);
  // A constraint the box cannot meet is infeasible too.
  const std::vector<HalfPlane> outside = {{{1.0, 0.0}, -0.3}};
  EXPECT_FALSE(solve_qp2({0.0, 0.0}, outside, kBox).feasible);
}

TEST(SolveQp2, RandomInstancesMatchAGridOracle) {
  // Every grid point that is feasible costs at least as much as the exact minimiser,
  // and by strong convexity |u_grid - u*|^2 <= cost(u_grid) - cost(u*).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), offset(-0.08, 0.25);
  std::uniform_int_distribution<int> count(1, 8);
  const int n = 241;
  int solved = 0, infeasible = 0, with_two_active = 0;
  for (int instance = 0; instance < 300; ++instance) {
    std::vector<HalfPlane> planes;
    const int m = count(rng);
    for (int k = 0; k < m; ++k) {
      Eigen::Vector2d a(unit(rng), unit(rng));
      if (a.norm() < 0.1) a = Eigen::Vector2d(1.0, 0.0);
      planes.push_back({a.normalized(), offset(rng)});
    }
    const Eigen::Vector2d target(0.3 * unit(rng), 0.35 * unit(rng));
    const Qp2Solution s = solve_qp2(target, planes, kBox);
    double grid_cost = std::numeric_limits<double>::infinity();
    Eigen::Vector2d grid_best;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector2d u(kBox[0] * (2.0 * i / (n - 1) - 1.0),
                                kBox[1] * (2.0 * j / (n - 1) - 1.0));
        if (!feasible(u, planes, 0.0)) continue;
        const double c = (u - target).squaredNorm();
        if (c < grid_cost) grid_cost = c, grid_best = u;
      }
    }
    if (!s.feasible) {
      ++infeasible;
      EXPECT_EQ(grid_cost, std::numeric_limits<double>::infinity()) << "instance " << instance;
      continue;
    }
    ++solved;
    with_two_active += s.num_active >= 2;
    EXPECT_TRUE(feasible(s.u, planes, 1e-9)) << "instance " << instance;
    const double cost = (s.u - target).squaredNorm();
    if (std::isfinite(grid_cost)) {
      EXPECT_LE(cost, grid_cost + 1e-12) << "instance " << instance;
      EXPECT_LE((grid_best - s.u).squaredNorm(), grid_cost - cost + 1e-12) << "instance " << instance;
    }
  }
  // The instances exercise every branch.
  EXPECT_GT(solved, 150);
  EXPECT_GT(infeasible, 5);
  EXPECT_GT(with_two_active, 10);
}

}  // namespace
}  // namespace rendezvous
