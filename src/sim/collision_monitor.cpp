#include "rendezvous/sim/collision_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rendezvous/error.hpp"

namespace rendezvous {

CollisionMonitor::CollisionMonitor(const SimulationSetup& setup) : setup_(setup) {
  int offset = 0;
  for (const RobotSetup& r : setup.robots) {
    offset_.push_back(offset);
    offset += r.model->num_states() + r.model->num_params();
    radii_.push_back(r.footprint());
  }
  dim_ = setup.robots.empty() ? 2 : setup.robots.front().model->num_dofs();
  centres_.resize(radii_.size() * static_cast<std::size_t>(dim_));
  last_.resize(centres_.size());  // swapped with centres_ after every pass
  if (radii_.size() <= static_cast<std::size_t>(BodyGrid::kDirect)) {
    touching_pair_.assign(radii_.size() * (radii_.size() - (radii_.empty() ? 0 : 1)) / 2, nullptr);
    pair_bound_.assign(touching_pair_.size(), 0.0);
  }
  for (const RobotSetup& r : setup.robots) {
    const int n = r.model->num_states();
    Eigen::VectorXd p1(n), p2(n);
    for (int k = 0; k < n; ++k) {
      p1[k] = 0.37 + 1.13 * k;
      p2[k] = -2.1 + 0.71 * k * k;
    }
    const Eigen::VectorXd c1 = r.model->body_centre(p1), c2 = r.model->body_centre(p2);
    int slice = -1;
    for (int k = 0; k + dim_ <= n && slice < 0; ++k)
      if (c1 == p1.segment(k, dim_) && c2 == p2.segment(k, dim_)) slice = k;
    slice_.push_back(slice);
  }
}

bool CollisionMonitor::load(const Eigen::Ref<const Eigen::VectorXd>& y) {
  for (std::size_t i = 0; i < radii_.size(); ++i) {
    const RobotModel& m = *setup_.robots[i].model;
    const auto x = y.segment(offset_[i], m.num_states());
    if (!x.allFinite()) return false;
    double* out = centres_.data() + i * static_cast<std::size_t>(dim_);
    if (slice_[i] >= 0) {
      for (int d = 0; d < dim_; ++d) out[d] = x[slice_[i] + d];
    } else {
      const Eigen::VectorXd c = m.body_centre(x);
      for (int d = 0; d < dim_; ++d) out[d] = c[d];
    }
  }
  return true;
}

ClosestBodies CollisionMonitor::closest(const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (!load(y)) return {};
  grid_.build(centres_, dim_, radii_);
  return grid_.closest();
}

int CollisionMonitor::centre_slice() const {
  if (slice_.empty()) return -1;
  for (const int k : slice_)
    if (k != slice_.front()) return -1;
  return slice_.front();
}

void CollisionMonitor::observe_centres(double t, std::span<const double> centres) {
  require(centres.size() == centres_.size(), "CollisionMonitor: ", centres.size(),
          " centre coordinates given for ", radii_.size(), " bodies of dimension ", dim_);
  // The same centres as last time (finite then): the short path, without the copy.
  if (seen_ && std::equal(centres.begin(), centres.end(), last_.begin())) return observe_unchanged(t);
  for (const double v : centres)
    if (!std::isfinite(v)) return;
  std::copy(centres.begin(), centres.end(), centres_.begin());
  observe_loaded(t);
}

void CollisionMonitor::observe(double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (!load(y)) return;
  if (seen_ && centres_ == last_) return observe_unchanged(t);
  observe_loaded(t);
}

double CollisionMonitor::quiet_above() const {
  if (!seen_ || min_.i < 0 || !record_.empty()) return -std::numeric_limits<double>::infinity();
  return std::max(min_.gap, 0.0);
}

void CollisionMonitor::observe_quiet(double t) {
  require(quiet_above() >= 0.0,
          "CollisionMonitor::observe_quiet: the last time seen had a "
          "contact or no closest pair, so the step needs observe()");
  // observe_loaded()'s full pass would find no contact (now_ empty, touching_ stays
  // empty) and no pair below the minimum: it would only move t_last_ (and last_).
  t_last_ = t;
}

void CollisionMonitor::observe_same_centres(double t) {
  require(seen_, "CollisionMonitor::observe_same_centres: no centres seen yet");
  // After observe_quiet() last_ is older than the last time seen, but the full pass
  // would find the same as for those quiet centres: no contact, no new minimum, and with
  // record_ empty observe_unchanged() then only moves the time on as well.
  observe_unchanged(t);
}

void CollisionMonitor::observe_same_centres(std::span<const double> times) {
  if (times.empty()) return;
  require(seen_, "CollisionMonitor::observe_same_centres: no centres seen yet");
  // observe_unchanged() for each time: each accumulator adds dt_k = t_k - t_(k-1) for
  // k = 1, 2, ... in turn (the steps computed once; four pairs' sums side by side, each
  // in a register).
  steps_.resize(times.size());
  double last = t_last_;
  for (std::size_t k = 0; k < times.size(); ++k) {
    steps_[k] = times[k] - last;
    last = times[k];
  }
  const double* dt = steps_.data();
  const std::size_t m = steps_.size(), pairs = record_.size();
  std::size_t q = 0;
  for (; q + 4 <= pairs; q += 4) {
    CollisionPair *a = record_[q], *b = record_[q + 1], *c = record_[q + 2], *d = record_[q + 3];
    double sa = a->contact_time, sb = b->contact_time, sc = c->contact_time, sd = d->contact_time;
    for (std::size_t k = 0; k < m; ++k) {
      sa += dt[k];
      sb += dt[k];
      sc += dt[k];
      sd += dt[k];
    }
    a->contact_time = sa;
    b->contact_time = sb;
    c->contact_time = sc;
    d->contact_time = sd;
  }
  auto add_steps = [&](double& sum) {
    double s = sum;
    for (std::size_t k = 0; k < m; ++k) s += dt[k];
    sum = s;
  };
  for (; q < pairs; ++q) add_steps(record_[q]->contact_time);
  if (pairs > 0) add_steps(contact_time_);
  t_last_ = times.back();
}

void CollisionMonitor::observe_unchanged(double t) {
  // The same centres as at the last time seen (a team at rest, e.g. after rendezvous,
  // where the speeds are far below one ulp of the positions per step): the same
  // contacts with the same gaps, so no onset and no new minimum or penetration, only
  // each touching pair's contact time grows, exactly as observe_loaded()'s full pass.
  const double dt = t - t_last_;
  for (CollisionPair* p : record_) p->contact_time += dt;
  if (!record_.empty()) contact_time_ += dt;
  t_last_ = t;
}

CollisionPair* CollisionMonitor::onset(int i, int j, double t) {
  CollisionPair* p = &pairs_[{i, j}];
  if (p->onsets == 0) {
    p->a = i;
    p->b = j;
    p->first_time = t;
  }
  ++p->onsets;
  ++collisions_;
  if (!first_collision_) first_collision_ = t;
  return p;
}

template <int Dim>
void CollisionMonitor::small_pass(double t) {
  // What observe_loaded() does with full_pass() = closest_below_and_contacts(min_.gap),
  // in one loop: a pair whose squared distance (summed as BodyGrid::pair_distance2()
  // sums it) shows gap >= max(min_.gap, 0) (gap_at_least) is neither a contact nor
  // below the minimum; every other pair's gap is sqrt(d2) - r_i - r_j; the closest pair
  // is the first minimum in (i, j) order. A contact that also touched at the last time
  // seen keeps its record, any other is an onset; each adds the step to its contact time
  // and raises the maxima, as the merge of observe_loaded() does (a maximum does not
  // depend on the order).
  const int D = Dim > 0 ? Dim : dim_;
  const int n = static_cast<int>(radii_.size());
  const double* c = centres_.data();
  const double* r = radii_.data();
  CollisionPair** touching = touching_pair_.data();
  const double dt = seen_ ? t - t_last_ : 0.0;
  const double below = min_.gap, skip = std::max(below, 0.0);
  // Each pair's bound of gap_at_least for this skip, worked out again when it changes
  // (it stays 0 once a pair has overlapped).
  double* bound = pair_bound_.data();
  if (!(skip == bound_skip_)) {
    for (int i = 0, q = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j, ++q) bound[q] = gap_at_least_bound(skip, r[i], r[j]);
    bound_skip_ = skip;
  }
  ClosestBodies best;
  double deepest = max_penetration_;
  record_next_.clear();
  int p = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++p) {
      double d2 = 0.0;
      for (int d = 0; d < D; ++d) {
        const double e = c[j * D + d] - c[i * D + d];
        d2 += e * e;
      }
      CollisionPair* q = touching[p];
      touching[p] = nullptr;
      if (d2 > bound[p]) continue;  // gap_at_least(d2, skip, r[i], r[j])
      const double gap = std::sqrt(d2) - r[i] - r[j];
      if (gap < best.gap) best = {i, j, gap};
      if (!(gap < 0.0)) continue;
      if (q == nullptr) q = onset(i, j, t);
      touching[p] = q;
      record_next_.push_back(q);
      q->contact_time += dt;
      q->max_penetration = std::max(q->max_penetration, -gap);
      deepest = std::max(deepest, -gap);
    }
  max_penetration_ = deepest;
  if (best.gap < below) {  // (the first time seen, below = infinity: any closest pair)
    min_ = best;
    min_time_ = t;
  }
  if (!record_next_.empty()) contact_time_ += dt;
  record_.swap(record_next_);
  last_.swap(centres_);
  seen_ = true;
  t_last_ = t;
}

void CollisionMonitor::observe_small(double t) {
  switch (dim_) {
    case 2: return small_pass<2>(t);
    case 3: return small_pass<3>(t);
    default: return small_pass<0>(t);
  }
}

void CollisionMonitor::observe_loaded(double t) {
  if (every_pair()) return observe_small(t);
  const ClosestBodies c = within_budget() ? candidates_pass() : full_pass();
  // The centres seen become last_; centres_ is overwritten by the next load or copy
  // before it is read again (and the grid is built anew at every full pass).
  last_.swap(centres_);
  const double dt = seen_ ? t - t_last_ : 0.0;
  if (c.i >= 0 && (!seen_ || c.gap < min_.gap || min_.i < 0)) {
    min_ = c;
    min_time_ = t;
  }
  // now_ and touching_ are both sorted by (i, j): one merge pass finds the onsets, and a
  // pair still touching keeps its entry without a lookup.
  touching_next_.clear();
  record_next_.clear();
  std::size_t before = 0;
  for (const BodyContact& k : now_) {
    const std::pair<int, int> key{k.i, k.j};
    while (before < touching_.size() && touching_[before] < key) ++before;
    CollisionPair* p = nullptr;
    if (before < touching_.size() && touching_[before] == key) {
      p = record_[before];
    } else {
      p = onset(k.i, k.j, t);
    }
    touching_next_.push_back(key);
    record_next_.push_back(p);
    p->contact_time += dt;
    p->max_penetration = std::max(p->max_penetration, -k.gap);
    max_penetration_ = std::max(max_penetration_, -k.gap);
  }
  if (!now_.empty()) contact_time_ += dt;
  touching_.swap(touching_next_);
  record_.swap(record_next_);
  seen_ = true;
  t_last_ = t;
}

namespace {

/// The candidate pairs cover this many steps of the largest displacement seen in the
/// step before a full pass (a team that moves steadily makes one full pass in so many
/// steps; a faster one simply makes them sooner).
constexpr double kBudgetSteps = 32.0;

}  // namespace

ClosestBodies CollisionMonitor::full_pass() {
  const int n = static_cast<int>(radii_.size());
  const auto d = static_cast<std::size_t>(dim_);
  grid_.build(centres_, dim_, radii_);
  budget_ = -1.0;
  if (n <= BodyGrid::kDirect || !seen_ || min_.i < 0 || !std::isfinite(min_.gap)) {
    // Only a pair closer than the minimum so far can change it (the earlier of equal
    // minima is kept), so the grid need not take the square root of the others.
    return grid_.closest_below_and_contacts(min_.gap, now_);
  }
  // The budget: kBudgetSteps times the largest displacement since the last time seen.
  // The margin covers the rounding of the gaps (about 1e-16 of the coordinates'
  // magnitude) and of the displacements, far below it.
  double step2 = 0.0, scale = 0.0, r_max = 0.0;
  for (int i = 0; i < n; ++i) {
    double d2 = 0.0;
    for (std::size_t k = 0; k < d; ++k) {
      const double e = centres_[i * d + k] - last_[i * d + k];
      d2 += e * e;
      scale = std::max(scale, std::abs(centres_[i * d + k]));
    }
    step2 = std::max(step2, d2);
    r_max = std::max(r_max, radii_[static_cast<std::size_t>(i)]);
  }
  const double budget = kBudgetSteps * std::sqrt(step2);
  const double margin = 1e-9 * (1.0 + scale + r_max + budget);
  const double below = std::max(min_.gap, 0.0) + 2.0 * budget + margin;
  if (!std::isfinite(below)) return grid_.closest_below_and_contacts(min_.gap, now_);
  grid_.pairs_below(below, candidates_);
  ref_ = centres_;
  budget_ = budget;
  // Every pair with gap < min_.gap (<= below) or < 0 is a candidate: the same closest
  // pair and contacts as closest_below_and_contacts() finds.
  ClosestBodies best;
  now_.clear();
  for (const BodyContact& k : candidates_) {
    if (k.gap < best.gap) best = {k.i, k.j, k.gap};
    if (k.gap < 0.0) now_.push_back(k);
  }
  return best.gap < min_.gap ? best : ClosestBodies{};
}

bool CollisionMonitor::within_budget() const {
  if (budget_ < 0.0) return false;
  const double b2 = budget_ * budget_;
  const auto d = static_cast<std::size_t>(dim_);
  for (std::size_t i = 0; i < radii_.size(); ++i) {
    double d2 = 0.0;
    for (std::size_t k = 0; k < d; ++k) {
      const double e = centres_[i * d + k] - ref_[i * d + k];
      d2 += e * e;
    }
    if (!(d2 <= b2)) return false;
  }
  return true;
}

ClosestBodies CollisionMonitor::candidates_pass() {
  // A pair not among the candidates had gap >= max(m, 0) + 2 budget_ + margin at the
  // last full pass (m: the minimum then, >= the minimum now); each body has moved at
  // most budget_ since, so its gap now is >= max(m, 0): no contact, no new minimum.
  // A candidate whose squared distance already shows gap >= max(minimum now, 0)
  // (gap_at_least, as the full pass of a small team skips) is neither a contact nor below
  // the minimum: no square root for it. The others' gaps are BodyGrid::pair_gap()'s bits.
  const double skip = std::max(min_.gap, 0.0);
  ClosestBodies best;
  now_.clear();
  for (const BodyContact& k : candidates_) {
    const double d2 = BodyGrid::pair_distance2(centres_.data(), dim_, k.i, k.j);
    const double ri = radii_[static_cast<std::size_t>(k.i)], rj = radii_[static_cast<std::size_t>(k.j)];
    if (gap_at_least(d2, skip, ri, rj)) continue;
    const double gap = std::sqrt(d2) - ri - rj;
    if (gap < best.gap) best = {k.i, k.j, gap};
    if (gap < 0.0) now_.push_back({k.i, k.j, gap});
  }
  return best.gap < min_.gap ? best : ClosestBodies{};
}

void CollisionMonitor::write(RunSummary& s) const {
  s.collisions = collisions_;
  s.first_collision_time = first_collision_;
  s.collision_pairs.clear();
  for (const auto& [key, p] : pairs_) s.collision_pairs.push_back(p);
  s.contact_time = contact_time_;
  s.max_penetration = max_penetration_;
  if (min_.i >= 0) {
    s.min_clearance = min_.gap;
    s.min_clearance_time = min_time_;
    s.min_clearance_pair = std::make_pair(min_.i, min_.j);
  } else {
    s.min_clearance.reset();
    s.min_clearance_time.reset();
    s.min_clearance_pair.reset();
  }
}

}  // namespace rendezvous
