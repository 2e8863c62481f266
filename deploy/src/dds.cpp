#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/sample_guard.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "rendezvous_deploy/security.hpp"

namespace rendezvous::deploy {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;

std::string dds_topic_name(const std::string& ros_name) {
  require(!ros_name.empty() && ros_name[0] == '/',
          "dds_topic_name: expected a ROS name starting with '/', got '", ros_name, "'");
  return "rt" + ros_name;
}

builtin_interfaces::msg::Time to_stamp(std::chrono::system_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  builtin_interfaces::msg::Time s;
  s.sec(static_cast<int32_t>(ns / 1000000000));
  s.nanosec(static_cast<uint32_t>(ns % 1000000000));
  return s;
}
builtin_interfaces::msg::Time now_stamp() { return to_stamp(std::chrono::system_clock::now()); }
double stamp_seconds(const builtin_interfaces::msg::Time& t) { return t.sec() + 1e-9 * t.nanosec(); }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int peer_range(const TransportConfig& transport, int domain_id) {
  if (transport.participants_per_host > 0) return transport.participants_per_host;
  // Fast DDS gives a participant the metatraffic unicast port of its participant ID,
  // PB + DG * domain + d1 + PG * id (RTPS 9.6.1.1). When that port is taken by another
  // process it moves up one ID at a time, at most builtin.mutation_tries times, so on
  // one host every participant of a domain has an ID in [0, mutation_tries] (plus the
  // IDs a process with several participants starts from). A port-less initial peer is
  // sent to IDs 0 .. maxInitialPeersRange - 1 only, 4 by default: two participants
  // with IDs >= 4 never met (docs/deployment.md). Cover every ID, within the valid ports.
  const auto& wire = dds::PARTICIPANT_QOS_DEFAULT.wire_protocol();
  const long first = static_cast<long>(wire.port.portBase) +
                     static_cast<long>(wire.port.domainIDGain) * domain_id + wire.port.offsetd1;
  const long by_port = (65535 - first) / wire.port.participantIDGain + 1;
  const long ids = static_cast<long>(wire.builtin.mutation_tries) + 1 + rtps::s_maximumInitialPeersRange;
  return static_cast<int>(std::max(1L, std::min(ids, by_port)));
}

Participant::Participant(const std::string& name, const TransportConfig& transport, int domain_id)
    : domain_id_(domain_id) {
  // Fast DDS logs errors only; RENDEZVOUS_DDS_LOG=warning shows its warnings too
  // (why a secure participant was refused, docs/deployment.md).
  if (const char* level = std::getenv("RENDEZVOUS_DDS_LOG");
      level != nullptr && std::string(level) == "warning") {
    dds::Log::SetVerbosity(dds::Log::Kind::Warning);
  }
  dds::DomainParticipantQos pqos = dds::PARTICIPANT_QOS_DEFAULT;
  pqos.name(name);
  pqos.transport().use_builtin_transports = false;
  switch (transport.kind) {
    case TransportKind::kSharedMemory: {
      auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
      pqos.transport().user_transports.push_back(shm);
      break;
    }
    case TransportKind::kUdpLoopback: {
      auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList.push_back("127.0.0.1");
      udp->maxInitialPeersRange = static_cast<std::uint32_t>(peer_range(transport, domain_id));
      pqos.transport().user_transports.push_back(udp);
      eprosima::fastrtps::rtps::Locator_t peer;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
      pqos.wire_protocol().builtin.initialPeersList.push_back(peer);
      break;
    }
    case TransportKind::kUdp: {
      auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
      for (const auto& i : transport.interfaces) udp->interfaceWhiteList.push_back(i);
      udp->maxInitialPeersRange = static_cast<std::uint32_t>(peer_range(transport, domain_id));
      pqos.transport().user_transports.push_back(udp);
      for (const auto& a : transport.initial_peers) {
        eprosima::fastrtps::rtps::Locator_t peer;
        eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, a);
        pqos.wire_protocol().builtin.initialPeersList.push_back(peer);
      }
      break;
    }
  }
  // Fast DDS keeps at most 4 unicast locators per remote participant by default, so a
  // participant on more interfaces (the fleet's host, one veth per robot) would be
  // unreachable on the others. Room for 32, here and in the remote proxies.
  pqos.allocation().locators.max_unicast_locators = 32;
  pqos.allocation().locators.max_multicast_locators = 4;
  if (!transport.keystore.empty()) enable_security(pqos, transport.keystore, enclave_of(name));
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(domain_id, pqos);
  require(participant_ != nullptr, "Participant: cannot create a DDS participant on domain ", domain_id,
          transport.keystore.empty()
              ? std::string()
              : " with DDS Security as enclave " + enclave_of(name) + " of keystore " +
                    transport.keystore + " (Fast DDS logs why above)");
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  require(publisher_ != nullptr && subscriber_ != nullptr,
          "Participant: cannot create publisher/subscriber");
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

dds::Topic* Participant::topic(const std::string& ros_name, dds::TypeSupport type) {
  const auto name = dds_topic_name(ros_name);
  if (auto* existing = participant_->find_topic(name, eprosima::fastrtps::Duration_t(0, 0))) {
    return existing;
  }
  if (participant_->find_type(type.get_type_name()).empty()) type.register_type(participant_);
  auto* t = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  require(t != nullptr, "Participant: cannot create topic ", name);
  return t;
}

namespace {
template <typename Qos>
void apply(Qos& q, QosProfile p) {
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  // No data sharing. With Fast DDS's default (AUTO) a writer of a plain type
  // (geometry_msgs/Twist: the agents' cmd_vel) maps a segment
  // /dev/shm/fast_datasharing_<GUID prefix>_<entity> whatever the transport, and a
  // SIGKILLed writer's segment is never removed: the soak (tests/deploy/soak.py) found
  // one left per killed agent. The samples go through the transport instead. A peer
  // on AUTO (ROS 2's default) still matches.
  q.data_sharing().off();
  if (p == QosProfile::kDefault) {
    q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    q.history().depth = 10;
  } else {
    q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    q.history().depth = 5;
  }
}
}  // namespace

dds::DataWriter* Participant::writer(const std::string& ros_name, dds::TypeSupport type,
                                     QosProfile qos) {
  auto* t = topic(ros_name, type);
  dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
  apply(wq, qos);
  // Synchronous publication: lowest latency, and the sample is on the wire on return.
  wq.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  // A reliable reader delivers in order, so one lost sample holds back the ones after
  // it until the writer's next heartbeat triggers the repair. Fast DDS's default period
  // is 3 s, longer than the robots' command timeout; 100 ms bounds the stall on a lossy
  // link (docs/deployment.md). Heartbeat timing is not part of QoS matching.
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  auto* w = publisher_->create_datawriter(t, wq);
  require(w != nullptr, "Participant: cannot create a writer on ", ros_name,
          participant_->get_qos().properties().properties().empty()
              ? ""
              : " (not granted by the enclave's permissions?)");
  return w;
}

dds::DataReader* Participant::reader(const std::string& ros_name, dds::TypeSupport type, QosProfile qos,
                                     dds::DataReaderListener* listener) {
  auto* t = topic(ros_name, type);
  dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
  apply(rq, qos);
  auto* r = subscriber_->create_datareader(t, rq, listener, dds::StatusMask::data_available());
  require(r != nullptr, "Participant: cannot create a reader on ", ros_name,
          participant_->get_qos().properties().properties().empty()
              ? ""
              : " (not granted by the enclave's permissions?)");
  return r;
}

}  // namespace rendezvous::deploy
