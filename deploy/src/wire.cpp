#include "rendezvous_deploy/wire.hpp"

#include "rendezvous_deploy/dds.hpp"

namespace rendezvous::deploy {

namespace {
PoseSample pose_of(const builtin_interfaces::msg::Time& stamp, const geometry_msgs::msg::Pose& pose) {
  PoseSample s;
  s.stamp = stamp_seconds(stamp);
  s.position = {pose.position().x(), pose.position().y(), pose.position().z()};
  const auto& q = pose.orientation();
  s.orientation = {q.x(), q.y(), q.z(), q.w()};
  return s;
}
}  // namespace

PoseSample pose_sample(const geometry_msgs::msg::PoseStamped& m) {
  return pose_of(m.header().stamp(), m.pose());
}

PoseSample pose_sample(const nav_msgs::msg::Odometry& m) {
  return pose_of(m.header().stamp(), m.pose().pose());
}

ReceivedMeasurements received_measurements(const rendezvous_msgs::msg::BearingMeasurements& m) {
  ReceivedMeasurements r;
  r.robot = m.robot();
  r.stamp = stamp_seconds(m.header().stamp());
  r.pose_valid = m.pose_valid();
  r.heading = m.heading();
  r.turn_rate = m.turn_rate();
  for (const auto& nb : m.neighbours()) {
    ReceivedBearing b;
    b.neighbour = nb.neighbour();
    b.valid = nb.valid();
    b.active = nb.active();
    b.g = {nb.g()[0], nb.g()[1]};
    b.g_dot = {nb.g_dot()[0], nb.g_dot()[1]};
    r.neighbours.push_back(b);
  }
  return r;
}

Eigen::Vector2d command_of(const geometry_msgs::msg::Twist& m) {
  return {m.linear().x(), m.angular().z()};
}

}  // namespace rendezvous::deploy
