#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "rendezvous_deploy/config.hpp"
#include "rendezvous_deploy/ros2_geometry.hpp"  // yaw_of, quaternion_of_yaw
#include "ros2_std.h"

namespace rendezvous::deploy {

/// ROS 2's QoS profiles, set explicitly (the Fast DDS defaults differ).
enum class QosProfile {
  kDefault,     ///< rmw_qos_profile_default: reliable, volatile, keep-last 10 (commands)
  kSensorData,  ///< rmw_qos_profile_sensor_data: best-effort, volatile, keep-last 5 (mocap)
};

/// ROS topic "/x" -> DDS topic "rt/x".
std::string dds_topic_name(const std::string& ros_name);

/// Wall-clock stamps, as ROS time: builtin_interfaces/Time <-> seconds.
builtin_interfaces::msg::Time to_stamp(std::chrono::system_clock::time_point t);
builtin_interfaces::msg::Time now_stamp();
double stamp_seconds(const builtin_interfaces::msg::Time& t);
double wall_seconds();
/// Monotonic seconds (for ages and timeouts).
double steady_seconds();

/// A type support that counts payloads it cannot decode (truncated or
/// wrong-size samples) instead of letting them vanish silently.
template <typename PubSubType>
class CountingType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) rejected_->fetch_add(1);
    return ok;
  }
  std::shared_ptr<std::atomic<std::uint64_t>> rejected_ =
      std::make_shared<std::atomic<std::uint64_t>>(0);
};

/// How many participant IDs Fast DDS tries at each port-less initial peer (the UDP
/// transport's maxInitialPeersRange): transport.participants_per_host when set, else
/// every ID Fast DDS can assign on one host for this domain (its port-mutation range,
/// bounded by the last valid port).
int peer_range(const TransportConfig& transport, int domain_id);

/// One DDS participant of the fleet: domain from ROS_DOMAIN_ID (or an override),
/// transport from the configuration. Owns every entity it creates.
class Participant {
 public:
  Participant(const std::string& name, const TransportConfig& transport, int domain_id);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain_id() const { return domain_id_; }

  /// Registers `type` (once per type name) and returns the topic for a ROS name.
  eprosima::fastdds::dds::Topic* topic(const std::string& ros_name,
                                       eprosima::fastdds::dds::TypeSupport type);

  eprosima::fastdds::dds::DataWriter* writer(const std::string& ros_name,
                                             eprosima::fastdds::dds::TypeSupport type, QosProfile qos);
  eprosima::fastdds::dds::DataReader* reader(const std::string& ros_name,
                                             eprosima::fastdds::dds::TypeSupport type, QosProfile qos,
                                             eprosima::fastdds::dds::DataReaderListener* listener);

 private:
  int domain_id_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

/// A DataReaderListener that takes every sample and hands it to a callback.
template <typename T>
class CallbackListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit CallbackListener(std::function<void(const T&)> on_sample)
      : on_sample_(std::move(on_sample)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample_);
    }
  }

 private:
  std::function<void(const T&)> on_sample_;
  T sample_;
};

}  // namespace rendezvous::deploy
