#include "rendezvous/sim/collision_monitor.hpp"

#include <algorithm>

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
}

bool CollisionMonitor::load(const Eigen::Ref<const Eigen::VectorXd>& y) {
  for (std::size_t i = 0; i < radii_.size(); ++i) {
    const RobotModel& m = *setup_.robots[i].model;
    const auto x = y.segment(offset_[i], m.num_states());
    if (!x.allFinite()) return false;
    const Eigen::VectorXd c = m.body_centre(x);
    for (int d = 0; d < dim_; ++d) centres_[i * static_cast<std::size_t>(dim_) + static_cast<std::size_t>(d)] = c[d];
  }
  grid_.build(centres_, dim_, radii_);
  return true;
}

ClosestBodies CollisionMonitor::closest(const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (!load(y)) return {};
  return grid_.closest();
}

void CollisionMonitor::observe(double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (!load(y)) return;
  const ClosestBodies c = grid_.closest();
  grid_.contacts(now_);
  const double dt = seen_ ? t - t_last_ : 0.0;
  if (c.i >= 0 && (!seen_ || c.gap < min_.gap || min_.i < 0)) {
    min_ = c;
    min_time_ = t;
  }
  std::vector<std::pair<int, int>> touching;
  touching.reserve(now_.size());
  for (const BodyContact& k : now_) {
    const std::pair<int, int> key{k.i, k.j};
    touching.push_back(key);
    CollisionPair& p = pairs_[key];
    if (!std::binary_search(touching_.begin(), touching_.end(), key)) {  // an onset
      if (p.onsets == 0) {
        p.a = k.i;
        p.b = k.j;
        p.first_time = t;
      }
      ++p.onsets;
      ++collisions_;
      if (!first_collision_) first_collision_ = t;
    }
    p.contact_time += dt;
    p.max_penetration = std::max(p.max_penetration, -k.gap);
    max_penetration_ = std::max(max_penetration_, -k.gap);
  }
  if (!now_.empty()) contact_time_ += dt;
  touching_.swap(touching);
  seen_ = true;
  t_last_ = t;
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
