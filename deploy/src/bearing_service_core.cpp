#include "rendezvous_deploy/bearing_service_core.hpp"

#include <cmath>
#include <numbers>

#include "rendezvous/sensing/bearing.hpp"

namespace rendezvous::deploy {

BearingServiceCore::BearingServiceCore(const FleetConfig& config)
    : graph_(config.graph()),
      delta_(config.sensing.delta),
      stale_timeout_(config.sensing.stale_timeout),
      filter_(config.sensing.velocity_filter),
      head_offset_(config.agent.head_offset),
      limits_(config.boundary),
      tracks_(config.num_robots()) {}

PoseVerdict BearingServiceCore::on_pose(int i, const PoseSample& pose, double now, double wall_now) {
  Track& t = tracks_.at(i);
  const bool was_fresh = t.seen && now - t.received <= stale_timeout_;
  const PoseAdmission a = admit_pose(limits_, t.stream, pose, was_fresh, wall_now);
  if (a.verdict != PoseVerdict::kAccepted) return a.verdict;
  const double stamp = pose.stamp;
  const double yaw = pose.yaw();
  // (11): the head point, l ahead of the centroid along the heading.
  const Eigen::Vector2d p(pose.position[0] + head_offset_ * std::cos(yaw),
                          pose.position[1] + head_offset_ * std::sin(yaw));
  if (!a.restarted) {
    const double dt = stamp - t.stamp;
    const Eigen::Vector2d pd = (p - t.p) / dt;
    double dyaw = std::remainder(yaw - t.yaw, 2.0 * std::numbers::pi);
    const double omega = dyaw / dt;
    t.pd = filter_ * pd + (1.0 - filter_) * t.pd;
    t.omega = filter_ * omega + (1.0 - filter_) * t.omega;
  } else {
    // First pose, or first after a gap: no trustworthy difference yet.
    t.pd.setZero();
    t.omega = 0.0;
  }
  t.seen = true;
  t.stamp = stamp;
  t.received = now;
  t.p = p;
  t.yaw = yaw;
  return PoseVerdict::kAccepted;
}

bool BearingServiceCore::fresh(int i, double now) const {
  const Track& t = tracks_.at(i);
  return t.seen && now - t.received <= stale_timeout_;
}

MeasurementSet BearingServiceCore::measurement(int i, double now) const {
  const Track& ti = tracks_.at(i);
  MeasurementSet m;
  m.stamp = ti.stamp;
  m.pose_valid = fresh(i, now);
  m.heading = ti.yaw;
  m.turn_rate = ti.omega;
  for (const auto& nb : graph_.neighbours(i)) {
    NeighbourReading r;
    r.j = nb.j;
    r.valid = m.pose_valid && fresh(nb.j, now);
    if (r.valid) {
      const Track& tj = tracks_[nb.j];
      // (22) and its rate (NOTES items 3 and 6).
      const BearingReading b = sense_bearing(ti.p, tj.p, ti.pd, tj.pd, delta_);
      r.active = b.active;
      r.g = b.g;
      r.g_dot = b.gd;
    }
    m.neighbours.push_back(r);
  }
  return m;
}

FleetStatus BearingServiceCore::status(double now) const {
  FleetStatus s;
  for (int i = 0; i < num_robots(); ++i) {
    if (!fresh(i, now)) ++s.stale_robots;
  }
  for (const auto& e : graph_.edges()) {
    const double d = (tracks_[e.i].p - tracks_[e.j].p).norm();
    s.total_distance += d;
    if (d > delta_) ++s.active_edges;
  }
  // (23): Delta = 1 when every edge is within delta; unknown poses count as not.
  s.rendezvous = s.stale_robots == 0 && s.active_edges == 0;
  return s;
}

}  // namespace rendezvous::deploy
