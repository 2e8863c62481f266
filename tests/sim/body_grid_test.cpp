#include "rendezvous/sim/body_grid.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

struct Team {
  int dim = 2;
  std::vector<double> centres, radii;
};

Team random_team(int n, int dim, double box, double r_lo, double r_hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-box, box), rad(r_lo, r_hi);
  Team t;
  t.dim = dim;
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) t.centres.push_back(pos(rng));
    t.radii.push_back(rad(rng));
  }
  return t;
}

double gap(const Team& t, int i, int j) {
  double d2 = 0.0;
  for (int d = 0; d < t.dim; ++d) {
    const double e = t.centres[j * t.dim + d] - t.centres[i * t.dim + d];
    d2 += e * e;
  }
  return std::sqrt(d2) - t.radii[i] - t.radii[j];
}

/// The O(n^2) oracle: every pair.
void brute_force(const Team& t, std::vector<BodyContact>& contacts, ClosestBodies& best) {
  const int n = static_cast<int>(t.radii.size());
  contacts.clear();
  best = {};
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double g = gap(t, i, j);
      if (g < 0.0) contacts.push_back({i, j, g});
      if (g < best.gap) best = {i, j, g};
    }
}

void expect_same(const Team& t) {
  BodyGrid grid;
  grid.build(t.centres, t.dim, t.radii);
  std::vector<BodyContact> got, want;
  ClosestBodies best;
  brute_force(t, want, best);
  const ClosestBodies c = grid.closest();
  grid.contacts(got);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].i, want[k].i);
    EXPECT_EQ(got[k].j, want[k].j);
    EXPECT_EQ(got[k].gap, want[k].gap);
  }
  EXPECT_EQ(c.i, best.i);
  EXPECT_EQ(c.j, best.j);
  EXPECT_EQ(c.gap, best.gap);
  // contacts() alone (its own binning) gives the same list.
  BodyGrid fresh;
  fresh.build(t.centres, t.dim, t.radii);
  std::vector<BodyContact> again;
  fresh.contacts(again);
  EXPECT_EQ(again.size(), want.size());
  // Both at once: the same answers.
  BodyGrid both;
  both.build(t.centres, t.dim, t.radii);
  std::vector<BodyContact> together;
  const ClosestBodies cb = both.closest_and_contacts(together);
  EXPECT_EQ(cb.i, best.i);
  EXPECT_EQ(cb.j, best.j);
  EXPECT_EQ(cb.gap, best.gap);
  ASSERT_EQ(together.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(together[k].i, want[k].i);
    EXPECT_EQ(together[k].j, want[k].j);
  }
}

/// closest_below_and_contacts(below): every contact, and the closest pair exactly when
/// its gap < below, at the thresholds where a skipped pair would show: just above and at
/// the minimum, at another pair's gap, at 0 and at infinity.
void expect_same_below(const Team& t) {
  std::vector<BodyContact> want;
  ClosestBodies best;
  brute_force(t, want, best);
  const int n = static_cast<int>(t.radii.size());
  std::vector<double> belows{std::numeric_limits<double>::infinity(), 0.0, best.gap,
                             std::nextafter(best.gap, std::numeric_limits<double>::infinity())};
  if (n >= 2) belows.push_back(gap(t, 0, n - 1));
  BodyGrid grid;
  grid.build(t.centres, t.dim, t.radii);
  for (const double below : belows) {
    std::vector<BodyContact> got{{7, 9, 1.0}};  // cleared first
    const ClosestBodies c = grid.closest_below_and_contacts(below, got);
    if (best.gap < below) {
      EXPECT_EQ(c.i, best.i) << below;
      EXPECT_EQ(c.j, best.j) << below;
      EXPECT_EQ(c.gap, best.gap) << below;
    } else {
      EXPECT_EQ(c.i, -1) << below;
    }
    ASSERT_EQ(got.size(), want.size()) << below;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].i, want[k].i);
      EXPECT_EQ(got[k].j, want[k].j);
      EXPECT_EQ(got[k].gap, want[k].gap);
    }
  }
}

TEST(BodyGrid, ClosestBelowMatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const int n = 2 + static_cast<int>(seed % 12);  // the direct path (<= 8) and the grid
    const int dim = 1 + static_cast<int>(seed % 3);
    expect_same_below(
        random_team(n, dim, 0.2 + 0.1 * static_cast<double>(seed % 7), 0.05, 0.2, 500 + seed));
  }
  // Two bodies a hair apart from touching, and from a given clearance.
  Team t;
  t.dim = 2;
  t.radii = {0.1, 0.2};
  t.centres = {0.0, 0.0, 0.3, 1e-9};
  expect_same_below(t);
  t.centres = {1.0, 2.0, 1.0, 2.3 - 1e-15};
  expect_same_below(t);
}

/// pairs_below(below): every pair with gap < below, sorted by (i, j), with the gaps of
/// the brute-force comparison, at thresholds 0, between the pairs' gaps and beyond them.
void expect_same_pairs_below(BodyGrid& grid, const Team& t) {
  std::vector<BodyContact> all;
  const int n = static_cast<int>(t.radii.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) all.push_back({i, j, gap(t, i, j)});
  grid.build(t.centres, t.dim, t.radii);
  std::vector<double> belows{0.0, 0.05, 0.5, 3.0};
  if (!all.empty()) belows.push_back(std::max(0.0, all[all.size() / 2].gap));  // a pair's own gap
  for (const double below : belows) {
    std::vector<BodyContact> got{{7, 9, 1.0}};  // cleared first
    grid.pairs_below(below, got);
    std::vector<BodyContact> want;
    for (const BodyContact& k : all)
      if (k.gap < below) want.push_back(k);
    ASSERT_EQ(got.size(), want.size()) << "n " << n << ", dim " << t.dim << ", below " << below;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].i, want[k].i);
      EXPECT_EQ(got[k].j, want[k].j);
      EXPECT_EQ(got[k].gap, want[k].gap);
    }
  }
}

TEST(BodyGrid, PairsBelowMatchesBruteForce) {
  // One grid for every team (its slot table reused at the same size, regrown and shrunk),
  // 1-D to 3-D, the direct path and the binned one, dense and sparse.
  BodyGrid grid;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const int dim = 1 + static_cast<int>(seed % 3);
    const int n = seed % 4 == 0 ? 2 + static_cast<int>(seed % 7) : 20 + 37 * static_cast<int>(seed % 9);
    expect_same_pairs_below(grid, random_team(n, dim,
                                              (0.2 + 0.4 * static_cast<double>(seed % 5)) * std::cbrt(n),
                                              0.05, 0.2, 900 + seed));
  }
}

TEST(BodyGrid, MatchesBruteForceOnRandomPlanarTeams) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    // dense (many contacts) and sparse (closest pair far apart) teams, 9 to 300 bodies
    const int n = 9 + static_cast<int>(seed * 15);
    expect_same(random_team(n, 2, 0.5 + 0.5 * static_cast<double>(seed), 0.05, 0.2, seed));
  }
}

TEST(BodyGrid, MatchesBruteForceInThreeDimensionsAndOne) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    expect_same(random_team(50 + 20 * static_cast<int>(seed), 3, 1.0 + static_cast<double>(seed), 0.05,
                            0.3, 100 + seed));
    expect_same(random_team(40, 1, 3.0, 0.01, 0.05, 200 + seed));
  }
}

TEST(BodyGrid, MatchesBruteForceForLargeTeams) {
  expect_same(random_team(3000, 2, 30.0, 0.05, 0.15, 7));
  expect_same(random_team(2000, 3, 8.0, 0.05, 0.15, 8));
}

TEST(BodyGrid, SmallTeamsAndSparseTeams) {
  expect_same(random_team(2, 2, 1.0, 0.1, 0.1, 3));
  expect_same(random_team(8, 2, 1.0, 0.1, 0.2, 4));  // the direct path
  // A sparse team: the closest pair is many cells apart at the first binning.
  Team t;
  t.dim = 2;
  t.radii.assign(12, 0.1);
  for (int i = 0; i < 12; ++i) {
    t.centres.push_back(100.0 * i * i);
    t.centres.push_back(0.0);
  }
  expect_same(t);
  BodyGrid g;
  g.build(t.centres, 2, t.radii);
  EXPECT_NEAR(g.closest().gap, 100.0 - 0.2, 1e-12);
  // One body: no pair.
  BodyGrid one;
  const std::vector<double> c{1.0, 2.0}, r{0.1};
  one.build(c, 2, r);
  EXPECT_EQ(one.closest().i, -1);
  std::vector<BodyContact> none;
  one.contacts(none);
  EXPECT_TRUE(none.empty());
}

TEST(BodyGrid, EveryBodyAtOnePoint) {
  Team t;
  t.dim = 2;
  t.radii.assign(20, 0.1);
  t.centres.assign(40, 0.5);
  expect_same(t);  // 190 contacts, gap -0.2
}

}  // namespace
}  // namespace rendezvous
