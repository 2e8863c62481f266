// `rendezvous-fleet record`: every topic of the fleet into one MCAP file, as
// `ros2 bag record` stores it (docs/deployment.md, "Recordings").
#include <chrono>
#include <functional>
#include <optional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "rendezvous/error.hpp"
#include "rendezvous/io/mcap_writer.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/foxglove_server.hpp"
#include "rendezvous_deploy/processes.hpp"
#include "rendezvous_deploy/ros2_schemas.hpp"
#include "rendezvous_deploy/runtime.hpp"
#include "rendezvous_deploy/security.hpp"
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

/// Where the samples go: the MCAP file and/or the live view. Listener threads
/// call write(); the MCAP writer is behind a mutex, the server takes any thread.
class Sink {
 public:
  struct Topic {
    std::string topic, type;
    QosProfile qos;
  };

  Sink(const std::vector<Topic>& topics, const RecorderOptions& o) {
    if (!o.mcap.empty()) {
      mcap_.emplace(o.mcap, "ros2", "rendezvous-fleet record");
      std::map<std::string, std::uint16_t> schemas;
      for (const Topic& t : topics) {
        auto it = schemas.find(t.type);
        if (it == schemas.end())
          it = schemas.emplace(t.type, mcap_->add_schema(t.type, "ros2msg", ros2msg_schema(t.type)))
                   .first;
        // As ros2 bag: the publishers' QoS, here the profile the project's writers use.
        const std::string profile =
            t.qos == QosProfile::kDefault
                ? "reliability: reliable, durability: volatile, history: keep_last, depth: 10"
                : "reliability: best_effort, durability: volatile, history: keep_last, depth: 5";
        mcap_channels_.push_back(
            mcap_->add_channel(it->second, t.topic, "cdr", {{"offered_qos_profiles", profile}}));
      }
      sequence_.assign(topics.size(), 0);
    }
    if (o.live_port >= 0) {
      std::vector<FoxgloveServer::Channel> channels;
      for (const Topic& t : topics) channels.push_back({t.topic, t.type, ros2msg_schema(t.type)});
      live_.emplace(o.live_address, o.live_port, std::move(channels), "rendezvous-fleet");
    }
  }

  int live_port() const { return live_ ? live_->port() : -1; }

  void write(std::size_t topic, std::uint64_t publish_ns,
             const eprosima::fastrtps::rtps::SerializedPayload_t& p) {
    const std::uint64_t now = wall_ns();
    if (live_) live_->publish(topic, now, {p.data, p.length});
    if (!mcap_) return;
    std::lock_guard lock(mutex_);
    mcap_->write(mcap_channels_[topic], ++sequence_[topic], now, publish_ns, {p.data, p.length});
  }

  /// Stops the live view and completes the MCAP file; returns the messages recorded.
  std::uint64_t close() {
    live_.reset();
    std::lock_guard lock(mutex_);
    if (!mcap_) return 0;
    mcap_->close();
    return mcap_->message_count();
  }

 private:
  std::mutex mutex_;
  std::optional<McapWriter> mcap_;
  std::vector<std::uint16_t> mcap_channels_;
  std::vector<std::uint32_t> sequence_;
  std::optional<FoxgloveServer> live_;
};

/// Takes each sample of a topic and records it re-encoded as CDR (with its
/// encapsulation header) by the type's own serializer: the bytes on the wire.
template <typename T, typename PubSubType>
class RecordingListener : public dds::DataReaderListener {
 public:
  RecordingListener(Sink& sink, std::size_t topic) : sink_(sink), topic_(topic) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type_.getSerializedSizeProvider(&sample_)());
      if (!type_.serialize(&sample_, &payload)) continue;
      const auto& ts = info.source_timestamp;
      const std::uint64_t publish_ns =
          static_cast<std::uint64_t>(ts.seconds()) * 1000000000ull + ts.nanosec();
      sink_.write(topic_, publish_ns, payload);
    }
  }

 private:
  Sink& sink_;
  std::size_t topic_;
  PubSubType type_;
  T sample_;
};

}  // namespace

int run_recorder(const FleetConfig& config, const ProcessOptions& options,
                 const RecorderOptions& recorder) {
  install_stop_handlers();
  require(!recorder.mcap.empty() || recorder.live_port >= 0,
          "record: give --output FILE.mcap, --foxglove PORT, or both");
  // Every topic of docs/deployment.md's table: its ROS name, type and QoS, and a
  // reader that hands each sample to the sink (one listener per topic).
  std::vector<Sink::Topic> topics;
  std::vector<
      std::function<void(Sink&, Participant&, std::vector<std::unique_ptr<dds::DataReaderListener>>&)>>
      readers;
  auto add = [&]<typename T, typename PubSubType>(const std::string& topic, const std::string& type,
                                                  QosProfile qos) {
    const std::size_t index = topics.size();
    topics.push_back({topic, type, qos});
    readers.push_back([index, topic, qos](Sink& sink, Participant& p, auto& listeners) {
      listeners.push_back(std::make_unique<RecordingListener<T, PubSubType>>(sink, index));
      p.reader(topic, dds::TypeSupport(new PubSubType()), qos, listeners.back().get());
    });
  };
  using namespace geometry_msgs::msg;
  using namespace rendezvous_msgs::msg;
  const auto& t = config.topics;
  for (const auto& r : config.robots) {
    add.template operator()<PoseStamped, PoseStampedPubSubType>(FleetConfig::topic_for(t.mocap_pose, r),
                                                                "geometry_msgs/msg/PoseStamped",
                                                                QosProfile::kSensorData);
    add.template operator()<BearingMeasurements, BearingMeasurementsPubSubType>(
        FleetConfig::topic_for(t.bearings, r), "rendezvous_msgs/msg/BearingMeasurements",
        QosProfile::kSensorData);
    if (t.cmd_vel_type == CmdVelType::kTwist) {
      add.template operator()<Twist, TwistPubSubType>(FleetConfig::topic_for(t.cmd_vel, r),
                                                      "geometry_msgs/msg/Twist", QosProfile::kDefault);
    } else {
      add.template operator()<TwistStamped, TwistStampedPubSubType>(FleetConfig::topic_for(t.cmd_vel, r),
                                                                    "geometry_msgs/msg/TwistStamped",
                                                                    QosProfile::kDefault);
    }
    add.template operator()<nav_msgs::msg::Odometry, nav_msgs::msg::OdometryPubSubType>(
        FleetConfig::topic_for(t.odom, r), "nav_msgs/msg/Odometry", QosProfile::kDefault);
    add.template operator()<AgentStatus, AgentStatusPubSubType>(FleetConfig::topic_for(t.agent_status,
                                                                                       r),
                                                                "rendezvous_msgs/msg/AgentStatus",
                                                                QosProfile::kDefault);
    add.template operator()<sensor_msgs::msg::LaserScan, sensor_msgs::msg::LaserScanPubSubType>(
        FleetConfig::topic_for(t.scan, r), "sensor_msgs/msg/LaserScan", QosProfile::kSensorData);
  }
  add.template operator()<RendezvousStatus, RendezvousStatusPubSubType>(
      t.rendezvous_status, "rendezvous_msgs/msg/RendezvousStatus", QosProfile::kDefault);
  add.template operator()<RelocateRobot, RelocateRobotPubSubType>(t.relocate,
                                                                  "rendezvous_msgs/msg/RelocateRobot",
                                                                  QosProfile::kDefault);
  Sink sink(topics, recorder);
  if (sink.live_port() >= 0) {
    std::cerr << "record: live view (foxglove.websocket.v1) on ws://" << recorder.live_address << ":"
              << sink.live_port() << std::endl;
  }
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners;
  auto participant =
      std::make_unique<Participant>(participant_names::kRecorder, config.transport, options.domain_id());
  for (auto& make : readers) make(sink, *participant, listeners);
  const double t0 = steady_seconds();
  while (!stop_requested() && (options.duration <= 0.0 || steady_seconds() - t0 < options.duration)) {
    sleep_unless_stopped(0.05);
  }
  participant.reset();  // no listener runs past this point
  const std::uint64_t n = sink.close();
  if (!recorder.mcap.empty())
    std::cerr << "record: " << n << " messages on " << topics.size() << " topics in " << recorder.mcap
              << "\n";
  return 0;
}

}  // namespace rendezvous::deploy
