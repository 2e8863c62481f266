#include "rendezvous/sim/body_grid.hpp"

#include <algorithm>
#include <cmath>

namespace rendezvous {
namespace {

std::size_t hash_key(const std::array<std::int64_t, 3>& k) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (const std::int64_t c : k) h = (h ^ static_cast<std::uint64_t>(c)) * 0x100000001b3ULL;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

/// Key equality component by component (std::array's == calls memcmp here, not inlined:
/// a third of the probes' time in a 10^4-robot run, bench/README.md session 13).
bool same_key(const std::array<std::int64_t, 3>& a, const std::array<std::int64_t, 3>& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

}  // namespace

std::uint32_t BodyGrid::tag_of(std::size_t hash) {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(hash) >> 32) | 1u;
}

void BodyGrid::build(std::span<const double> centres, int dim, std::span<const double> radii) {
  c_ = centres;
  r_ = radii;
  dim_ = std::clamp(dim, 1, 3);
  n_ = static_cast<int>(radii.size());
  cell_ = 0.0;
  r_max_ = 0.0;
  for (double r : radii) r_max_ = std::max(r_max_, r);
  extent_ = 0.0;
  if (n_ <= kDirect) return;  // lo_ and extent_ serve the binning only
  for (int d = 0; d < dim_; ++d) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int b = 0; b < n_; ++b) {
      lo = std::min(lo, c_[static_cast<std::size_t>(b * dim + d)]);
      hi = std::max(hi, c_[static_cast<std::size_t>(b * dim + d)]);
    }
    lo_[static_cast<std::size_t>(d)] = n_ > 0 ? lo : 0.0;
    if (n_ > 0) extent_ = std::max(extent_, hi - lo);
  }
}

BodyGrid::Key BodyGrid::key_of(int body) const {
  // Clamped before the conversion (undefined beyond int64); clamping is monotone, so
  // bodies in adjacent cells stay in adjacent (or the same) cells.
  constexpr double kMax = 0x1.0p50;
  Key k{0, 0, 0};
  for (int d = 0; d < dim_; ++d) {
    const double x = c_[static_cast<std::size_t>(body * dim_ + d)] - lo_[static_cast<std::size_t>(d)];
    k[static_cast<std::size_t>(d)] =
        static_cast<std::int64_t>(std::clamp(std::floor(x / cell_), -kMax, kMax));
  }
  return k;
}

std::size_t BodyGrid::slot_of(const Key& k) const {
  // The tag (a second part of the hash) settles almost every probe of an occupied slot
  // that holds another cell without reading its key (a 24-byte entry of a table of 3n to
  // 6n of them: a cache miss, most of a sparse team's probes in session 13's profile).
  const std::size_t h = hash_key(k);
  const std::uint32_t tag = tag_of(h);
  std::size_t s = h & mask_;
  while (slot_tag_[s] != 0 && (slot_tag_[s] != tag || !same_key(slot_key_[s], k))) s = (s + 1) & mask_;
  return s;
}

void BodyGrid::bin(double cell) {
  cell_ = cell;
  std::size_t size = 4;
  while (size < 2 * static_cast<std::size_t>(n_)) size *= 2;
  if (slot_tag_.size() != size) {
    slot_key_.resize(size);
    slot_tag_.assign(size, 0);
    slot_count_.assign(size, 0);
    slot_start_.resize(size);
    mask_ = size - 1;
  } else {  // only the slots of the last binning are in use
    for (const int s : occupied_) {
      slot_tag_[static_cast<std::size_t>(s)] = 0;
      slot_count_[static_cast<std::size_t>(s)] = 0;
    }
  }
  body_slot_.resize(static_cast<std::size_t>(n_));
  order_.resize(static_cast<std::size_t>(n_));
  occupied_.clear();
  for (int b = 0; b < n_; ++b) {
    const Key k = key_of(b);
    const std::size_t s = slot_of(k);
    if (slot_tag_[s] == 0) {
      occupied_.push_back(static_cast<int>(s));
      slot_tag_[s] = tag_of(hash_key(k));
      slot_key_[s] = k;
    }
    ++slot_count_[s];
    body_slot_[static_cast<std::size_t>(b)] = static_cast<int>(s);
  }
  // Each occupied slot's bodies, in order of index, at [slot_start_, slot_count_).
  int start = 0;
  for (const int s : occupied_) {
    const auto u = static_cast<std::size_t>(s);
    slot_start_[u] = start;
    start += slot_count_[u];
    slot_count_[u] = slot_start_[u];  // reused as the fill position
  }
  for (int b = 0; b < n_; ++b)
    order_[static_cast<std::size_t>(
        slot_count_[static_cast<std::size_t>(body_slot_[static_cast<std::size_t>(b)])]++)] = b;
  // slot_count_ now holds each occupied slot's end.
}

namespace {

/// Every pair of a small team directly, in (i, j) order; Dim = 0: dim at run time (the
/// compiler unrolls the coordinate loop of Dim = 1, 2, 3). The sums are the same in
/// either case (coordinates in order), so are the gaps.
template <int Dim, typename Visit>
void for_each_pair(const double* c, const double* r, int n, int dim, double skip, Visit&& visit) {
  const int D = Dim > 0 ? Dim : dim;
  for (int b = 0; b < n; ++b)
    for (int j = b + 1; j < n; ++j) {
      double d2 = 0.0;
      for (int d = 0; d < D; ++d) {
        const double e = c[j * D + d] - c[b * D + d];
        d2 += e * e;
      }
      // No pair with gap < skip is skipped (gap_at_least); skip = infinity: a^2 =
      // infinity, nothing is skipped.
      if (gap_at_least(d2, skip, r[b], r[j])) continue;
      visit(b, j, std::sqrt(d2) - r[b] - r[j]);
    }
}

/// The forward half of the 3^d stencil: the offsets whose last non-zero component is +1
/// (1-D: 1 of 2, 2-D: 4 of 8, 3-D: 13 of 26). Of two distinct adjacent cells A and B,
/// exactly one is the other plus such an offset, so every such pair of cells is met once.
std::span<const std::array<std::int64_t, 3>> forward_stencil(int dim) {
  static const std::array<std::array<std::int64_t, 3>, 13> k3 = [] {
    std::array<std::array<std::int64_t, 3>, 13> o{};
    std::size_t m = 0;
    for (int code = 0; code < 27; ++code) {
      const std::array<std::int64_t, 3> k{code % 3 - 1, code / 3 % 3 - 1, code / 9 - 1};
      const std::int64_t last = k[2] != 0 ? k[2] : k[1] != 0 ? k[1] : k[0];
      if (last == 1) o[m++] = k;
    }
    return o;
  }();
  // k3 lists the offsets with z = 0 first (x, then y growing), so the 1-D and 2-D ones
  // (zero in the components beyond dim) are its first 1 and 4 entries.
  return {k3.data(), dim == 1 ? 1u : dim == 2 ? 4u : 13u};
}

}  // namespace

template <typename Visit>
void BodyGrid::for_each_near_pair(Visit&& visit, double skip) const {
  if (n_ <= kDirect) {  // a small team: every pair directly (a superset of the near pairs)
    switch (dim_) {
      case 2: for_each_pair<2>(c_.data(), r_.data(), n_, dim_, skip, visit); break;
      case 3: for_each_pair<3>(c_.data(), r_.data(), n_, dim_, skip, visit); break;
      default: for_each_pair<0>(c_.data(), r_.data(), n_, dim_, skip, visit); break;
    }
    return;
  }
  // Cell by cell: the pairs within an occupied cell, then those with each occupied cell of
  // the forward half of its stencil (one probe per cell and offset, not per body and
  // offset). Every pair in the same or adjacent cells is visited once, in no particular
  // order, with its gap as pair_gap() computes it (lower index first); the callers sort or
  // break ties by (i, j).
  auto pair = [&](int a, int b) {
    const int i = std::min(a, b), j = std::max(a, b);
    visit(i, j, pair_gap(c_.data(), dim_, r_.data(), i, j));
  };
  const std::span<const Key> stencil = forward_stencil(dim_);
  for (const int s : occupied_) {
    const int begin = slot_start_[static_cast<std::size_t>(s)],
              end = slot_count_[static_cast<std::size_t>(s)];
    for (int m = begin; m < end; ++m)
      for (int q = m + 1; q < end; ++q)
        pair(order_[static_cast<std::size_t>(m)], order_[static_cast<std::size_t>(q)]);
    const Key home = slot_key_[static_cast<std::size_t>(s)];
    for (const Key& off : stencil) {
      const Key k{home[0] + off[0], home[1] + off[1], home[2] + off[2]};
      const std::size_t t = slot_of(k);
      if (slot_tag_[t] == 0) continue;
      for (int m = begin; m < end; ++m)
        for (int q = slot_start_[t]; q < slot_count_[t]; ++q)
          pair(order_[static_cast<std::size_t>(m)], order_[static_cast<std::size_t>(q)]);
    }
  }
}

void BodyGrid::contacts(std::vector<BodyContact>& out) {
  out.clear();
  if (n_ < 2) return;
  if (n_ > kDirect && (!(cell_ >= 2.0 * r_max_) || cell_ == 0.0)) bin(2.0 * r_max_);
  for_each_near_pair([&](int i, int j, double gap) {
    if (gap < 0.0) out.push_back({i, j, gap});
  });
  std::sort(out.begin(), out.end(), [](const BodyContact& a, const BodyContact& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
}

ClosestBodies BodyGrid::closest_and_contacts(std::vector<BodyContact>& out) {
  out.clear();
  if (n_ > kDirect) {
    const ClosestBodies best = closest();
    contacts(out);
    return best;
  }
  ClosestBodies best;
  for_each_near_pair([&](int i, int j, double gap) {  // every pair, in (i, j) order
    if (gap < best.gap) best = {i, j, gap};
    if (gap < 0.0) out.push_back({i, j, gap});
  });
  return best;
}

ClosestBodies BodyGrid::closest_below_and_contacts(double below, std::vector<BodyContact>& out) {
  out.clear();
  ClosestBodies best;
  if (n_ > kDirect) {
    best = closest_and_contacts(out);
    return best.gap < below ? best : ClosestBodies{};
  }
  // A skipped pair has gap >= max(below, 0): not a contact, and not below `below`; every
  // pair with gap < below is visited, so the first minimum in (i, j) order is the same.
  for_each_near_pair(
      [&](int i, int j, double gap) {
        if (gap < best.gap) best = {i, j, gap};
        if (gap < 0.0) out.push_back({i, j, gap});
      },
      std::max(below, 0.0));
  return best.gap < below ? best : ClosestBodies{};
}

void BodyGrid::pairs_below(double below, std::vector<BodyContact>& out) {
  out.clear();
  if (n_ < 2) return;
  if (n_ > kDirect) bin(2.0 * r_max_ + below);
  for_each_near_pair(
      [&](int i, int j, double gap) {
        if (gap < below) out.push_back({i, j, gap});
      },
      below);
  std::sort(out.begin(), out.end(), [](const BodyContact& a, const BodyContact& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
}

ClosestBodies BodyGrid::closest() {
  ClosestBodies best;
  if (n_ < 2) return best;
  if (n_ <= kDirect) {  // every pair directly, in (i, j) order: the first minimum is kept
    for_each_near_pair([&](int i, int j, double gap) {
      if (gap < best.gap) best = {i, j, gap};
    });
    return best;
  }
  double cell = 2.0 * r_max_;
  const double per_axis = std::ceil(std::pow(static_cast<double>(n_), 1.0 / dim_));
  cell = std::max(cell, extent_ / per_axis);
  if (!(cell > 0.0)) cell = 1.0;  // every body at one point with... radii are > 0: unreachable
  for (;;) {
    bin(cell);
    best = ClosestBodies{};
    for_each_near_pair([&](int i, int j, double gap) {
      if (gap < best.gap || (gap == best.gap && (i < best.i || (i == best.i && j < best.j)))) {
        best = {i, j, gap};
      }
    });
    // Exact: pairs in non-adjacent cells have gap >= cell - 2 r_max; with cell > extent
    // every pair is in the same or adjacent cells.
    if (best.gap <= cell - 2.0 * r_max_ || cell > extent_) return best;
    cell *= 2.0;
  }
}

}  // namespace rendezvous
