#include "rendezvous_deploy/run_mcap.hpp"

#include <cmath>
#include <cstdint>
#include <map>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "rendezvous/io/mcap_writer.hpp"
#include "rendezvous/sensing/bearing.hpp"
#include "rendezvous_deploy/ros2_geometry.hpp"
#include "rendezvous_deploy/ros2_schemas.hpp"
#include "rendezvous_msgs.h"
#include "ros2_std.h"

namespace rendezvous::deploy {

namespace {

/// The CDR bytes of a message as a DDS writer sends them: the encapsulation header
/// (CDR, this host's byte order) and the message, serialised with Fast CDR exactly as
/// the generated type support's serialize() does (ros2_stdPubSubTypes.cxx), into a
/// zeroed buffer of the size it computes. Fast CDR alone, not Fast DDS: the CLI then
/// does not load libfastrtps (docs/cli.md, `run --mcap`).
template <typename T>
void emit_cdr(const RunMessages::Emit& emit, std::size_t topic, std::uint64_t t_ns, const T& message) {
  std::vector<char> bytes(T::getCdrSerializedSize(message) + 4u /*encapsulation*/, 0);
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr ser(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  message.serialize(ser);
  emit(topic, t_ns,
       {reinterpret_cast<const std::uint8_t*>(bytes.data()), ser.getSerializedDataLength()});
}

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

RunMessages::RunMessages(const SimulationSetup& setup) : setup_(setup) {
  // Per robot: pose, odometry, bearings (indices 3 i, 3 i + 1, 3 i + 2); then the status.
  for (const RobotSetup& r : setup.robots) {
    topics_.push_back({"/vrpn_mocap/" + r.name + "/pose", "geometry_msgs/msg/PoseStamped"});
    topics_.push_back({"/" + r.name + "/odom", "nav_msgs/msg/Odometry"});
    topics_.push_back({"/" + r.name + "/bearings", "rendezvous_msgs/msg/BearingMeasurements"});
  }
  topics_.push_back({"/rendezvous/status", "rendezvous_msgs/msg/RendezvousStatus"});
}

void RunMessages::encode(const TeamSample& s, const Emit& emit) {
  const std::size_t n = setup_.robots.size();
  const double delta = setup_.sensing.delta;
  const auto t_ns = static_cast<std::uint64_t>(std::llround(s.t * 1e9));
  std_msgs::msg::Header header;
  header.stamp(stamp_of(t_ns));
  header.frame_id("world");
  ++sequence_;
  for (std::size_t i = 0; i < n; ++i) {
    const RobotSample& r = s.robots[i];
    geometry_msgs::msg::PoseStamped pose;
    pose.header(header);
    pose.pose(pose_of(r));
    emit_cdr(emit, 3 * i, t_ns, pose);

    nav_msgs::msg::Odometry odom;
    odom.header(header);
    odom.child_frame_id(setup_.robots[i].name);
    odom.pose().pose(pose.pose());
    if (r.v && r.omega) {  // a unicycle: body-frame forward speed and turn rate
      odom.twist().twist().linear().x(*r.v);
      odom.twist().twist().angular().z(*r.omega);
    } else {  // otherwise the velocity of q, world frame
      odom.twist().twist().linear().x(r.qd.size() > 0 ? r.qd[0] : 0.0);
      odom.twist().twist().linear().y(r.qd.size() > 1 ? r.qd[1] : 0.0);
      odom.twist().twist().linear().z(r.qd.size() > 2 ? r.qd[2] : 0.0);
    }
    emit_cdr(emit, 3 * i + 1, t_ns, odom);

    rendezvous_msgs::msg::BearingMeasurements b;
    b.header(header);
    b.robot(setup_.robots[i].name);
    b.sequence_number(sequence_);
    b.heading(r.heading.value_or(0.0));
    b.turn_rate(r.omega.value_or(0.0));
    b.pose_valid(true);
    for (const Neighbour& nb : setup_.graph->neighbours(static_cast<int>(i))) {
      const RobotSample& o = s.robots[static_cast<std::size_t>(nb.j)];
      rendezvous_msgs::msg::NeighbourBearing m;
      m.neighbour(setup_.robots[static_cast<std::size_t>(nb.j)].name);
      m.valid(true);
      const BearingReading g = sense_bearing(r.q, o.q, r.qd, o.qd, delta);  // (22) and its rate
      m.active(g.active);
      if (g.g.size() == 2) {  // the message carries planar bearings; zero in 3-D
        m.g({g.g[0], g.g[1]});
        m.g_dot({g.gd[0], g.gd[1]});
      }
      b.neighbours().push_back(m);
    }
    emit_cdr(emit, 3 * i + 2, t_ns, b);
  }
  rendezvous_msgs::msg::RendezvousStatus st;
  st.header(header);
  st.rendezvous(s.rendezvous);
  st.total_distance(s.total_distance);
  st.active_edges(static_cast<std::uint32_t>(s.active_edges));
  st.stale_robots(0);
  st.delta(delta);
  emit_cdr(emit, 3 * n, t_ns, st);
}

void write_run_mcap(const std::string& path, const SimulationSetup& setup, const RunResult& result) {
  McapWriter mcap(path, "ros2", "rendezvous run");
  RunMessages messages(setup);
  std::map<std::string, std::uint16_t> schemas;
  std::vector<std::uint16_t> channels;
  for (const auto& t : messages.topics()) {
    auto it = schemas.find(t.type);
    if (it == schemas.end())
      it = schemas.emplace(t.type, mcap.add_schema(t.type, "ros2msg", ros2msg_schema(t.type))).first;
    channels.push_back(mcap.add_channel(it->second, t.topic, "cdr"));
  }
  std::vector<std::uint32_t> sequence(channels.size(), 0);
  for (const TeamSample& s : result.samples) {
    messages.encode(s, [&](std::size_t topic, std::uint64_t t_ns, std::span<const std::uint8_t> cdr) {
      mcap.write(channels[topic], ++sequence[topic], t_ns, t_ns, cdr);
    });
  }
  mcap.close();
}

}  // namespace rendezvous::deploy
