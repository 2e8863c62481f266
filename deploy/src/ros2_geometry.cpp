#include "rendezvous_deploy/ros2_geometry.hpp"

#include <cmath>

#include "rendezvous_deploy/sample_guard.hpp"

namespace rendezvous::deploy {

double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return yaw_of(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
}

geometry_msgs::msg::Quaternion quaternion_of_yaw(double yaw) {
  geometry_msgs::msg::Quaternion q;
  q.x(0.0);
  q.y(0.0);
  q.z(std::sin(0.5 * yaw));
  q.w(std::cos(0.5 * yaw));
  return q;
}

}  // namespace rendezvous::deploy
