#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace rendezvous {

/// Two bodies that overlap: gap = |c_i - c_j| - r_i - r_j < 0 (a gap of exactly 0,
/// touching, is not a contact).
struct BodyContact {
  int i = 0, j = 0;  ///< i < j
  double gap = 0.0;  ///< [m], < 0: minus the penetration depth
};

/// The pair of bodies with the smallest gap (the minimum clearance).
struct ClosestBodies {
  int i = -1, j = -1;  ///< -1 when there are fewer than two bodies
  double gap = std::numeric_limits<double>::infinity();
};

/// The bound that gap_at_least() compares d2 with, (skip + ri + rj)^2 (1 + 1e-10): a
/// caller that tests many pairs against one skip works it out once per pair
/// (CollisionMonitor::small_pass), with the same bits.
inline double gap_at_least_bound(double skip, double ri, double rj) {
  const double a = skip + ri + rj;
  return a * a * (1.0 + 1e-10);
}

/// Whether two bodies of radii ri and rj whose centres are sqrt(d2) apart certainly
/// have a gap >= skip (skip >= 0): d2 against (skip + ri + rj)^2 with a relative margin
/// of 1e-10, far above the ~1e-16 relative rounding of a gap computed as
/// sqrt(d2) - ri - rj (and of d2 itself), so no pair with gap < skip passes. BodyGrid
/// skips such pairs (closest_below_and_contacts); FastEngine::team_bodies_apart asks
/// it of the engine's own state for CollisionMonitor::observe_quiet (docs/bodies.md).
inline bool gap_at_least(double d2, double skip, double ri, double rj) {
  return d2 > gap_at_least_bound(skip, ri, rj);
}

/// Contact detection between every pair of discs (d = 2) or spheres (d = 3; d = 1
/// also works) with a uniform grid, a cell list: a body is compared only with the
/// bodies of its own and the 3^d adjacent cells, so the work is linear in the number of
/// bodies for a bounded density. Cells are hashed into an open-addressing table
/// of at least 2n slots (no allocation once the table has grown to n).
///
/// contacts(): with cells of side s >= 2 max r, bodies in non-adjacent cells are at
/// least s apart and cannot overlap, so every contact is found.
/// closest(): cells start at s = max(2 max r, extent / n^(1/d)) (about one body per
/// cell for a uniform team). A pair in non-adjacent cells has a gap >= s - 2 max r, so
/// the best gap found among adjacent cells is exact once it is <= s - 2 max r;
/// otherwise s doubles and the search repeats (a sparse team, a few rounds).
/// Both agree exactly with the O(n^2) comparison of every pair (tests/sim/body_grid_test).
/// Teams of at most kDirect bodies compare every pair directly (cheaper than binning).
class BodyGrid {
 public:
  static constexpr int kDirect = 8;

  /// centres: n bodies of dim (1 to 3) coordinates each, body after body; radii: n
  /// entries > 0. The spans must stay valid until the next build().
  void build(std::span<const double> centres, int dim, std::span<const double> radii);

  /// Every overlapping pair, sorted by (i, j), into out (cleared first).
  void contacts(std::vector<BodyContact>& out);
  /// The smallest gap over all pairs (the first such pair in (i, j) order on a tie).
  ClosestBodies closest();
  /// Both at once: closest() and then contacts(out) (one pass over the pairs for a
  /// small team).
  ClosestBodies closest_and_contacts(std::vector<BodyContact>& out);
  /// As closest_and_contacts(), but the closest pair is only returned when its gap is
  /// < below (else i = j = -1): what CollisionMonitor needs to keep the minimum
  /// clearance. A small team then takes a square root only for the pairs whose squared
  /// distance does not already show gap >= max(below, 0) (with a margin far above the
  /// rounding error, so the pairs and gaps found are exactly those of
  /// closest_and_contacts()); below = infinity is closest_and_contacts().
  ClosestBodies closest_below_and_contacts(double below, std::vector<BodyContact>& out);
  /// Every pair whose gap is < below (>= 0, finite), sorted by (i, j), into out (cleared
  /// first), each with its gap (BodyContact's fields; gap >= 0 here is no contact). Cells
  /// of side 2 max r + below: a pair in non-adjacent cells has a gap >= below.
  void pairs_below(double below, std::vector<BodyContact>& out);

  /// The squared distance of bodies i < j as every search here computes it: the sum of
  /// (c_j - c_i)^2 over the coordinates, in order.
  static double pair_distance2(const double* centres, int dim, int i, int j) {
    double d2 = 0.0;
    for (int d = 0; d < dim; ++d) {
      const double e = centres[j * dim + d] - centres[i * dim + d];
      d2 += e * e;
    }
    return d2;
  }
  /// The gap of bodies i < j as every search here computes it: sqrt(pair_distance2())
  /// minus both radii. For a caller that re-evaluates chosen pairs (the candidate pairs of
  /// CollisionMonitor) and must get the same bits.
  static double pair_gap(const double* centres, int dim, const double* radii, int i, int j) {
    return std::sqrt(pair_distance2(centres, dim, i, j)) - radii[i] - radii[j];
  }

 private:
  using Key = std::array<std::int64_t, 3>;
  void bin(double cell);
  /// The slot of cell k: its own, or the free one where it would go.
  std::size_t slot_of(const Key& k) const;
  static std::uint32_t tag_of(std::size_t hash);
  Key key_of(int body) const;
  /// Calls visit(i, j, gap) for each pair of bodies in the same or adjacent cells, i < j,
  /// once each: a small team every pair in (i, j) order, skipping the pairs that surely
  /// have gap >= skip (skip >= 0; infinity: none is skipped); a binned team cell by cell
  /// (each occupied cell with itself and the forward half of its 3^d - 1 neighbours), in
  /// no particular order.
  template <typename Visit>
  void for_each_near_pair(Visit&& visit, double skip = std::numeric_limits<double>::infinity()) const;

  std::span<const double> c_;
  std::span<const double> r_;
  int n_ = 0, dim_ = 2;
  double r_max_ = 0.0, extent_ = 0.0;
  std::array<double, 3> lo_{};
  double cell_ = 0.0;          ///< side of the current binning; 0: not binned since build()
  std::vector<Key> slot_key_;  ///< per slot, its cell
  /// Per slot, 0 when free, else a tag of its cell's hash (bits the slot's index does
  /// not use, never 0): a probe reads a key only when the tags agree.
  std::vector<std::uint32_t> slot_tag_;
  std::size_t mask_ = 0;  ///< the table's size - 1
  std::vector<int> slot_start_, slot_count_, body_slot_, order_;
  std::vector<int> occupied_;  ///< the occupied slots, in the order first met
};

}  // namespace rendezvous
