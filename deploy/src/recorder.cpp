// `rendezvous-fleet record`: every topic of the fleet into one MCAP file, as
// `ros2 bag record` stores it (docs/deployment.md, "Recordings").
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "rendezvous/io/mcap_writer.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/processes.hpp"
#include "rendezvous_deploy/ros2_schemas.hpp"
#include "rendezvous_deploy/runtime.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"

namespace rendezvous::deploy {

namespace dds = eprosima::fastdds::dds;

namespace {

std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

/// The MCAP file and what the listeners share: one mutex around the writer.
class Recording {
 public:
  explicit Recording(const std::string& path) : mcap_(path, "ros2", "rendezvous-fleet record") {}

  std::uint16_t channel(const std::string& type, const std::string& topic, QosProfile qos) {
    std::lock_guard lock(mutex_);
    auto it = schemas_.find(type);
    if (it == schemas_.end()) it = schemas_.emplace(type, mcap_.add_schema(type, "ros2msg", ros2msg_schema(type))).first;
    // As ros2 bag: the publishers' QoS, here the profile the project's writers use.
    const std::string profile = qos == QosProfile::kDefault
                                    ? "reliability: reliable, durability: volatile, history: keep_last, depth: 10"
                                    : "reliability: best_effort, durability: volatile, history: keep_last, depth: 5";
    return mcap_.add_channel(it->second, topic, "cdr", {{"offered_qos_profiles", profile}});
  }

  void write(std::uint16_t channel, std::uint64_t publish_ns, const eprosima::fastrtps::rtps::SerializedPayload_t& p) {
    std::lock_guard lock(mutex_);
    mcap_.write(channel, ++sequence_[channel], wall_ns(), publish_ns, {p.data, p.length});
  }

  std::uint64_t close() {
    std::lock_guard lock(mutex_);
    mcap_.close();
    return mcap_.message_count();
  }

 private:
  std::mutex mutex_;
  McapWriter mcap_;
  std::map<std::string, std::uint16_t> schemas_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
};

/// Takes each sample of a topic and records it re-encoded as CDR (with its
/// encapsulation header) by the type's own serializer: the bytes on the wire.
template <typename T, typename PubSubType>
class RecordingListener : public dds::DataReaderListener {
 public:
  RecordingListener(Recording& rec, std::uint16_t channel) : rec_(rec), channel_(channel) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type_.getSerializedSizeProvider(&sample_)());
      if (!type_.serialize(&sample_, &payload)) continue;
      const auto& ts = info.source_timestamp;
      const std::uint64_t publish_ns =
          static_cast<std::uint64_t>(ts.seconds()) * 1000000000ull + ts.nanosec();
      rec_.write(channel_, publish_ns, payload);
    }
  }

 private:
  Recording& rec_;
  std::uint16_t channel_;
  PubSubType type_;
  T sample_;
};

}  // namespace

int run_recorder(const FleetConfig& config, const ProcessOptions& options, const std::string& output) {
  install_stop_handlers();
  Recording rec(output);
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners;
  auto participant = std::make_unique<Participant>("rendezvous_recorder", config.transport, options.domain_id());
  auto add = [&]<typename T, typename PubSubType>(const std::string& topic, const std::string& type, QosProfile qos) {
    const std::uint16_t ch = rec.channel(type, topic, qos);
    listeners.push_back(std::make_unique<RecordingListener<T, PubSubType>>(rec, ch));
    participant->reader(topic, dds::TypeSupport(new PubSubType()), qos, listeners.back().get());
  };
  using namespace geometry_msgs::msg;
  using namespace rendezvous_msgs::msg;
  const auto& t = config.topics;
  for (const auto& r : config.robots) {
    add.template operator()<PoseStamped, PoseStampedPubSubType>(FleetConfig::topic_for(t.mocap_pose, r),
                                                                 "geometry_msgs/msg/PoseStamped", QosProfile::kSensorData);
    add.template operator()<BearingMeasurements, BearingMeasurementsPubSubType>(
        FleetConfig::topic_for(t.bearings, r), "rendezvous_msgs/msg/BearingMeasurements", QosProfile::kSensorData);
    if (t.cmd_vel_type == CmdVelType::kTwist) {
      add.template operator()<Twist, TwistPubSubType>(FleetConfig::topic_for(t.cmd_vel, r), "geometry_msgs/msg/Twist",
                                                      QosProfile::kDefault);
    } else {
      add.template operator()<TwistStamped, TwistStampedPubSubType>(FleetConfig::topic_for(t.cmd_vel, r),
                                                                    "geometry_msgs/msg/TwistStamped", QosProfile::kDefault);
    }
    add.template operator()<nav_msgs::msg::Odometry, nav_msgs::msg::OdometryPubSubType>(
        FleetConfig::topic_for(t.odom, r), "nav_msgs/msg/Odometry", QosProfile::kDefault);
    add.template operator()<AgentStatus, AgentStatusPubSubType>(FleetConfig::topic_for(t.agent_status, r),
                                                                "rendezvous_msgs/msg/AgentStatus", QosProfile::kDefault);
  }
  add.template operator()<RendezvousStatus, RendezvousStatusPubSubType>(t.rendezvous_status,
                                                                        "rendezvous_msgs/msg/RendezvousStatus",
                                                                        QosProfile::kDefault);
  add.template operator()<RelocateRobot, RelocateRobotPubSubType>(t.relocate, "rendezvous_msgs/msg/RelocateRobot",
                                                                  QosProfile::kDefault);
  const double t0 = steady_seconds();
  while (!stop_requested() && (options.duration <= 0.0 || steady_seconds() - t0 < options.duration)) {
    sleep_unless_stopped(0.05);
  }
  participant.reset();  // no listener runs past this point
  const std::uint64_t n = rec.close();
  std::cerr << "record: " << n << " messages on " << listeners.size() << " topics in " << output << "\n";
  return 0;
}

}  // namespace rendezvous::deploy
