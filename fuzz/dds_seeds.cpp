// Writes the seed corpus of fuzz_dds_messages: one encoded sample of each message
// type the fleet processes accept, as the processes publish them (stamped 1000 s, the
// harness's receiver clock). Usage: fuzz_dds_seeds DIR

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dds_codec.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/laser_scan_msg.hpp"
#include "rendezvous/safety/lidar.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"
#include "tb3_0_bearings.hpp"

namespace fz = rendezvous::fuzz;
namespace rd = rendezvous::deploy;
using namespace geometry_msgs::msg;

namespace {
void save(const std::filesystem::path& dir, const std::string& name,
          const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}
builtin_interfaces::msg::Time stamp() {
  builtin_interfaces::msg::Time t;
  t.sec(1000);
  t.nanosec(0);
  return t;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);

  PoseStamped pose;
  pose.header().stamp(stamp());
  pose.header().frame_id("world");
  pose.pose().position().x(0.5);
  pose.pose().position().y(-0.25);
  pose.pose().orientation(rd::quaternion_of_yaw(0.3));
  save(dir, "pose_stamped", fz::encode<PoseStampedPubSubType>(pose));

  nav_msgs::msg::Odometry odom;
  odom.header().stamp(stamp());
  odom.header().frame_id("odom");
  odom.child_frame_id("tb3_0/base_footprint");
  odom.pose().pose() = pose.pose();
  odom.twist().twist().linear().x(0.1);
  odom.twist().twist().angular().z(0.2);
  save(dir, "odometry", fz::encode<nav_msgs::msg::OdometryPubSubType>(odom));

  auto b = tb3_0_bearings({0.6, 0.8});
  b.header().stamp(stamp());
  b.header().frame_id("world");
  b.sequence_number(7);
  b.heading(0.3);
  b.turn_rate(0.1);
  b.neighbours()[1].active(false);
  for (auto& nb : b.neighbours()) nb.g_dot({0.01, -0.0075});
  save(dir, "bearing_measurements", fz::encode<rendezvous_msgs::msg::BearingMeasurementsPubSubType>(b));

  Twist twist;
  twist.linear().x(0.2);
  twist.angular().z(-1.0);
  save(dir, "twist", fz::encode<TwistPubSubType>(twist));
  TwistStamped ts;
  ts.header().stamp(stamp());
  ts.header().frame_id("tb3_0/base_link");
  ts.twist(twist);
  save(dir, "twist_stamped", fz::encode<TwistStampedPubSubType>(ts));

  rendezvous_msgs::msg::RelocateRobot r;
  r.header().stamp(stamp());
  r.robot("tb3_2");
  r.x(1.0);
  r.y(2.0);
  r.yaw(0.5);
  save(dir, "relocate_robot", fz::encode<rendezvous_msgs::msg::RelocateRobotPubSubType>(r));

  // Scans as the fleet simulator publishes them (deploy/src/simulator.cpp): a Burger's
  // LDS-01 seeing one robot 0.4 m ahead, and seeing nothing within its range.
  const rendezvous::LidarModel lidar(rendezvous::LidarModel::lds01());
  const std::vector<rendezvous::Disc> ahead{{Eigen::Vector2d(0.4, 0.0), 0.113}};
  save(dir, "laser_scan",
       fz::encode<sensor_msgs::msg::LaserScanPubSubType>(
           rd::to_message(lidar.scan({0.0, 0.0, 0.0}, ahead), stamp(), "tb3_0/base_scan")));
  save(dir, "laser_scan_empty",
       fz::encode<sensor_msgs::msg::LaserScanPubSubType>(
           rd::to_message(lidar.empty_scan(), stamp(), "tb3_0/base_scan")));

  rendezvous_msgs::msg::AgentStatus st;
  st.header().stamp(stamp());
  st.robot("tb3_0");
  st.state(1);
  st.detail("ok");
  st.theta_hat({1.0, 0.25});
  st.rejected_messages(3);
  st.input_age(0.01);
  save(dir, "agent_status", fz::encode<rendezvous_msgs::msg::AgentStatusPubSubType>(st));

  rendezvous_msgs::msg::RendezvousStatus rs;
  rs.header().stamp(stamp());
  rs.rendezvous(false);
  rs.total_distance(3.5);
  rs.active_edges(4);
  rs.stale_robots(0);
  rs.delta(0.6);
  save(dir, "rendezvous_status", fz::encode<rendezvous_msgs::msg::RendezvousStatusPubSubType>(rs));
  return 0;
}
