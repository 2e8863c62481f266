#include "rendezvous_deploy/run_mcap.hpp"

#include <cmath>
#include <cstdint>

#include "rendezvous/io/mcap_writer.hpp"
#include "rendezvous/sensing/bearing.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/ros2_schemas.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"

namespace rendezvous::deploy {

namespace {

/// One channel per topic, one schema per type, messages CDR-encoded by the
/// generated type support (the bytes a DDS writer would send).
class RunRecording {
 public:
  explicit RunRecording(const std::string& path) : mcap_(path, "ros2", "rendezvous run") {}

  std::uint16_t channel(const std::string& type, const std::string& topic) {
    auto it = schemas_.find(type);
    if (it == schemas_.end())
      it = schemas_.emplace(type, mcap_.add_schema(type, "ros2msg", ros2msg_schema(type))).first;
    return mcap_.add_channel(it->second, topic, "cdr");
  }

  template <typename PubSubType, typename T>
  void write(std::uint16_t channel, std::uint64_t t_ns, T& message) {
    PubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
    type.serialize(&message, &payload);
    mcap_.write(channel, ++sequence_[channel], t_ns, t_ns, {payload.data, payload.length});
  }

  void close() { mcap_.close(); }

 private:
  McapWriter mcap_;
  std::map<std::string, std::uint16_t> schemas_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
};

builtin_interfaces::msg::Time stamp_of(std::uint64_t t_ns) {
  builtin_interfaces::msg::Time s;
  s.sec(static_cast<std::int32_t>(t_ns / 1000000000ull));
  s.nanosec(static_cast<std::uint32_t>(t_ns % 1000000000ull));
  return s;
}

geometry_msgs::msg::Pose pose_of(const RobotSample& r) {
  geometry_msgs::msg::Pose p;
  p.position().x(r.q.size() > 0 ? r.q[0] : 0.0);
  p.position().y(r.q.size() > 1 ? r.q[1] : 0.0);
  p.position().z(r.q.size() > 2 ? r.q[2] : 0.0);
  p.orientation(quaternion_of_yaw(r.heading.value_or(0.0)));
  return p;
}

}  // namespace

void write_run_mcap(const std::string& path, const SimulationSetup& setup, const RunResult& result) {
  RunRecording rec(path);
  const std::size_t n = setup.robots.size();
  std::vector<std::uint16_t> pose_ch(n), odom_ch(n), bearing_ch(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& r = setup.robots[i].name;
    pose_ch[i] = rec.channel("geometry_msgs/msg/PoseStamped", "/vrpn_mocap/" + r + "/pose");
    odom_ch[i] = rec.channel("nav_msgs/msg/Odometry", "/" + r + "/odom");
    bearing_ch[i] = rec.channel("rendezvous_msgs/msg/BearingMeasurements", "/" + r + "/bearings");
  }
  const std::uint16_t status_ch = rec.channel("rendezvous_msgs/msg/RendezvousStatus", "/rendezvous/status");
  const double delta = setup.sensing.delta;
  std::uint64_t seq = 0;
  for (const TeamSample& s : result.samples) {
    const auto t_ns = static_cast<std::uint64_t>(std::llround(s.t * 1e9));
    std_msgs::msg::Header header;
    header.stamp(stamp_of(t_ns));
    header.frame_id("world");
    ++seq;
    for (std::size_t i = 0; i < n; ++i) {
      const RobotSample& r = s.robots[i];
      geometry_msgs::msg::PoseStamped pose;
      pose.header(header);
      pose.pose(pose_of(r));
      rec.write<geometry_msgs::msg::PoseStampedPubSubType>(pose_ch[i], t_ns, pose);

      nav_msgs::msg::Odometry odom;
      odom.header(header);
      odom.child_frame_id(setup.robots[i].name);
      odom.pose().pose(pose.pose());
      if (r.v && r.omega) {  // a unicycle: body-frame forward speed and turn rate
        odom.twist().twist().linear().x(*r.v);
        odom.twist().twist().angular().z(*r.omega);
      } else {  // otherwise the velocity of q, world frame
        odom.twist().twist().linear().x(r.qd.size() > 0 ? r.qd[0] : 0.0);
        odom.twist().twist().linear().y(r.qd.size() > 1 ? r.qd[1] : 0.0);
        odom.twist().twist().linear().z(r.qd.size() > 2 ? r.qd[2] : 0.0);
      }
      rec.write<nav_msgs::msg::OdometryPubSubType>(odom_ch[i], t_ns, odom);

      rendezvous_msgs::msg::BearingMeasurements b;
      b.header(header);
      b.robot(setup.robots[i].name);
      b.sequence_number(seq);
      b.heading(r.heading.value_or(0.0));
      b.turn_rate(r.omega.value_or(0.0));
      b.pose_valid(true);
      for (const Neighbour& nb : setup.graph->neighbours(static_cast<int>(i))) {
        const RobotSample& o = s.robots[static_cast<std::size_t>(nb.j)];
        rendezvous_msgs::msg::NeighbourBearing m;
        m.neighbour(setup.robots[static_cast<std::size_t>(nb.j)].name);
        m.valid(true);
        const BearingReading g = sense_bearing(r.q, o.q, r.qd, o.qd, delta);  // (22) and its rate
        m.active(g.active);
        if (g.g.size() == 2) {  // the message carries planar bearings; zero in 3-D
          m.g({g.g[0], g.g[1]});
          m.g_dot({g.gd[0], g.gd[1]});
        }
        b.neighbours().push_back(m);
      }
      rec.write<rendezvous_msgs::msg::BearingMeasurementsPubSubType>(bearing_ch[i], t_ns, b);
    }
    rendezvous_msgs::msg::RendezvousStatus st;
    st.header(header);
    st.rendezvous(s.rendezvous);
    st.total_distance(s.total_distance);
    st.active_edges(static_cast<std::uint32_t>(s.active_edges));
    st.stale_robots(0);
    st.delta(delta);
    rec.write<rendezvous_msgs::msg::RendezvousStatusPubSubType>(status_ch, t_ns, st);
  }
  rec.close();
}

}  // namespace rendezvous::deploy
