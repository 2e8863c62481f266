// Fault handling through real DDS: the bearing service and an agent run on
// threads of this process (each with its own participant, shared memory) and
// are fed duplicated, reordered, wrong-size and undecodable samples.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/processes.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"
#include "tb3_0_bearings.hpp"

namespace rd = rendezvous::deploy;
namespace fdds = eprosima::fastdds::dds;

namespace {
// The three DDS domains of these tests: RENDEZVOUS_TEST_DOMAIN_BASE and the next two
// (tests/deploy/CMakeLists.txt).
constexpr int kDomain = RENDEZVOUS_TEST_DOMAIN_BASE;

/// Holds the machine-wide lock of one DDS domain for a test's lifetime, the same flock the
/// fleet tests take (tests/deploy/fleet_test.py, domain_lock): a second test suite on the
/// machine with the same domains waits instead of feeding its samples into this one.
class DomainLock {
 public:
  explicit DomainLock(int domain) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("rendezvous-dds-domain-" + std::to_string(domain) + ".lock");
    fd_ = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ >= 0) ::flock(fd_, LOCK_EX);
  }
  ~DomainLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  DomainLock(const DomainLock&) = delete;
  DomainLock& operator=(const DomainLock&) = delete;

 private:
  int fd_ = -1;
};

rd::FleetConfig config(const std::string& log_dir) {
  auto c = rd::load_fleet_config(std::string(RENDEZVOUS_SOURCE_DIR) + "/deploy/config/experiment2.yaml");
  c.log_dir = log_dir;
  c.agent.state_dir = log_dir + "/state";
  return c;
}
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void wait_matched(fdds::DataWriter* w, int n) {
  fdds::PublicationMatchedStatus st;
  for (int k = 0; k < 200; ++k) {
    w->get_publication_matched_status(st);
    if (st.current_count >= n) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  FAIL() << "writer never matched";
}

/// Writes a payload that claims to be a BearingMeasurements but holds 4 bytes.
class ShortBearingType : public fdds::TopicDataType {
 public:
  ShortBearingType() {
    setName("rendezvous_msgs::msg::dds_::BearingMeasurements_");
    m_typeSize = 64;
    m_isGetKeyDefined = false;
  }
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t* p) override {
    const unsigned char bytes[8] = {0x00, 0x01, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04};
    std::memcpy(p->data, bytes, 8);
    p->length = 8;
    p->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return 8u; };
  }
  void* createData() override { return new int(0); }
  void deleteData(void* d) override { delete static_cast<int*>(d); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};
/// The bearing service on a thread of this process (4 s on `domain`, logs in a fresh
/// temporary folder) and a participant that publishes tb3_0's motion-capture poses and
/// collects the stamps of the bearing messages the service sends tb3_0.
class BearingServiceRig {
 public:
  BearingServiceRig(const std::string& name, int domain)
      : dir_(fresh_dir(name)),
        config_(config(dir_)),
        participant_("test_injector", config_.transport, domain),
        listener_([this](const rendezvous_msgs::msg::BearingMeasurements& b) {
          std::lock_guard lock(mutex_);
          stamps_.push_back(rd::stamp_seconds(b.header().stamp()));
        }) {
    options_.domain = domain;
    options_.duration = 4.0;
    service_ = std::thread([this] { rd::run_bearing_service(config_, options_); });
    fdds::TypeSupport pose_ts(new geometry_msgs::msg::PoseStampedPubSubType());
    fdds::TypeSupport bearing_ts(new rendezvous_msgs::msg::BearingMeasurementsPubSubType());
    writer_ = participant_.writer("/vrpn_mocap/tb3_0/pose", pose_ts, rd::QosProfile::kSensorData);
    participant_.reader("/tb3_0/bearings", bearing_ts, rd::QosProfile::kSensorData, &listener_);
    wait_matched(writer_, 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  ~BearingServiceRig() {
    if (service_.joinable()) service_.join();
  }
  void write(geometry_msgs::msg::PoseStamped& pose) { writer_->write(&pose); }
  /// Waits for the service's end; the stamps of the bearing messages it sent tb3_0.
  std::vector<double> finish() {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    service_.join();
    std::lock_guard lock(mutex_);
    return stamps_;
  }
  std::string events() const { return slurp(dir_ + "/bearing_service.events.log"); }

 private:
  static std::string fresh_dir(const std::string& name) {
    const auto dir = (std::filesystem::temp_directory_path() / name).string();
    std::filesystem::remove_all(dir);
    return dir;
  }
  std::string dir_;
  rd::FleetConfig config_;
  rd::ProcessOptions options_;
  std::thread service_;
  rd::Participant participant_;
  fdds::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  std::vector<double> stamps_;
  rd::CallbackListener<rendezvous_msgs::msg::BearingMeasurements> listener_;
};

builtin_interfaces::msg::Time stamp_at(double t) {
  return rd::to_stamp(std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::duration<double>(t))));
}
}  // namespace

TEST(DdsFaults, BearingServiceDropsDuplicatedAndReorderedPosesByStamp) {
  const DomainLock lock(kDomain);
  BearingServiceRig rig("rdv_dds_faults_bs", kDomain);
  geometry_msgs::msg::PoseStamped pose;
  pose.pose().orientation().w(1.0);
  const double base = rd::wall_seconds();
  // In order: 0, 1, 1 (duplicate), 3, 2 (reordered), 0 (stale replay), 4.
  for (int k : {0, 1, 1, 3, 2, 0, 4}) {
    pose.header().stamp(stamp_at(base + 0.01 * k));
    rig.write(pose);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto stamps = rig.finish();
  ASSERT_EQ(stamps.size(), 4u);  // 0, 1, 3, 4 only
  for (std::size_t k = 1; k < stamps.size(); ++k) EXPECT_GT(stamps[k], stamps[k - 1]);
  const auto events = rig.events();
  EXPECT_NE(events.find("rejected_pose robot=tb3_0 reason=duplicate count=1"), std::string::npos)
      << events;
  // Counts are per reason: the second reordered pose (the stale replay) is reordered count=2.
  EXPECT_NE(events.find("reason=reordered count=2"), std::string::npos) << events;
  EXPECT_NE(events.find("tb3_0:{duplicate=1 reordered=2}"), std::string::npos) << events;
  EXPECT_NE(events.find("end reason=duration"), std::string::npos);
  // The end line with the counts is in the events log (the CSV is plain data).
  EXPECT_NE(events.find("rejected_poses=3"), std::string::npos) << events;
}

TEST(DdsFaults, AgentCountsWrongSizeForeignAndUndecodableMessagesAndStopsOnTimeout) {
  const DomainLock lock(kDomain + 1);
  const auto dir = (std::filesystem::temp_directory_path() / "rdv_dds_faults_agent").string();
  std::filesystem::remove_all(dir);
  const auto c = config(dir);
  rd::ProcessOptions o;
  o.domain = kDomain + 1;
  // Discovery, 0.3 s, the 0.5 s of samples and the 0.6 s past the input timeout must fit
  // before the agent's run ends: discovery took about 3 s under ThreadSanitizer beside
  // another test (session 18), which a 4 s run did not leave room for.
  o.duration = 8.0;
  rd::Participant p("test_injector", c.transport, kDomain + 1);
  fdds::TypeSupport bearing_ts(new rendezvous_msgs::msg::BearingMeasurementsPubSubType());
  fdds::TypeSupport cmd_ts(new geometry_msgs::msg::TwistPubSubType());
  auto* w = p.writer("/tb3_0/bearings", bearing_ts, rd::QosProfile::kSensorData);
  rd::Participant p2("test_injector_short", c.transport, kDomain + 1);
  fdds::TypeSupport short_ts(new ShortBearingType());
  auto* ws = p2.writer("/tb3_0/bearings", short_ts, rd::QosProfile::kSensorData);
  // The agent's thread starts after this thread's participants exist: Fast DDS 2.9.1
  // reads the user name with getpwuid, which is not thread-safe, while it creates a
  // participant, so two created at once in one process race (ThreadSanitizer saw it
  // here; a fleet process creates one). As BearingServiceRig does.
  std::thread agent([&] { rd::run_agent(c, "tb3_0", o); });
  std::mutex m;
  std::vector<double> v;
  rd::CallbackListener<geometry_msgs::msg::Twist> l([&](const auto& t) {
    std::lock_guard lock(m);
    v.push_back(t.linear().x());
  });
  p.reader("/tb3_0/cmd_vel", cmd_ts, rd::QosProfile::kDefault, &l);
  wait_matched(w, 1);
  wait_matched(ws, 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  auto b = tb3_0_bearings({1.0, 0.0});
  // 50 good samples at 100 Hz drive the robot forward.
  for (int k = 0; k < 50; ++k) {
    b.header().stamp(rd::now_stamp());
    w->write(&b);
    if (k == 10) {
      auto wrong = b;
      wrong.neighbours().pop_back();  // wrong size
      wrong.header().stamp(rd::now_stamp());
      w->write(&wrong);
      auto foreign = b;
      foreign.robot("tb3_9");  // unknown robot
      foreign.header().stamp(rd::now_stamp());
      w->write(&foreign);
      auto old = b;
      old.header().stamp(rd::to_stamp(std::chrono::system_clock::now() - std::chrono::seconds(60)));
      w->write(&old);  // a minute old
      int dummy = 0;
      ws->write(&dummy);  // undecodable
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // > input_timeout 0.3 s
  double last_moving = 0;
  {
    std::lock_guard lock(m);
    ASSERT_GT(v.size(), 40u);
    for (double x : v) last_moving = std::max(last_moving, x);
    EXPECT_EQ(v.back(), 0.0);  // zero velocity after the input timeout
  }
  EXPECT_GT(last_moving, 0.0);
  agent.join();
  const auto log = slurp(dir + "/agent_tb3_0.log");
  EXPECT_NE(log.find("rejected_input reason=wrong_size"), std::string::npos) << log;
  EXPECT_NE(log.find("rejected_input reason=unknown_robot"), std::string::npos) << log;
  EXPECT_NE(log.find("rejected_input reason=old_stamp count=1"), std::string::npos) << log;
  EXPECT_NE(log.find("rejected_input reason=undecodable_payload count=1"), std::string::npos) << log;
  EXPECT_NE(log.find("fault input_timeout"), std::string::npos) << log;
  EXPECT_NE(log.find("end reason=duration"), std::string::npos) << log;
  EXPECT_TRUE(std::filesystem::exists(dir + "/state/tb3_0.theta_hat"));
}

TEST(DdsFaults, BearingServiceRefusesPosesNoRobotCanProduceAndKeepsServing) {
  const DomainLock lock(kDomain + 2);
  BearingServiceRig rig("rdv_dds_faults_boundary", kDomain + 2);
  // A robot driving at 0.1 m/s, 50 Hz; after every good pose a faulty or malicious
  // publisher's sample on the same topic, cycling through five kinds.
  int good = 0;
  for (int k = 0; k < 50; ++k) {
    const double now = rd::wall_seconds();
    geometry_msgs::msg::PoseStamped pose;
    pose.header().stamp(stamp_at(now));
    pose.pose().position().x(0.002 * k);
    pose.pose().orientation(rd::quaternion_of_yaw(0.0));
    rig.write(pose);
    ++good;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    auto bad = pose;
    bad.header().stamp(stamp_at(rd::wall_seconds()));
    switch (k % 5) {
      case 0: bad.pose().position().y(NAN); break;
      case 1: bad.pose().orientation().w(0.5); break;           // |q| = 0.5
      case 2: bad.header().stamp(stamp_at(now + 30.0)); break;  // 30 s ahead
      case 3: bad.header().stamp(stamp_at(now - 60.0)); break;  // a minute old
      case 4: bad.pose().position().x(25.0); break;             // 25 m in 10 ms
    }
    rig.write(bad);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // The robot kept its bearings: one message for every good pose, none for a bad one.
  EXPECT_EQ(static_cast<int>(rig.finish().size()), good);
  const auto events = rig.events();
  for (const char* reason :
       {"non_finite", "non_unit_quaternion", "future_stamp", "old_stamp", "impossible_jump"}) {
    EXPECT_NE(events.find(std::string("rejected_pose robot=tb3_0 reason=") + reason + " count=10"),
              std::string::npos)
        << reason << "\n"
        << events;
  }
  EXPECT_NE(events.find("rejected_poses=50 tb3_0:{non_finite=10 non_unit_quaternion=10 future_stamp=10 "
                        "old_stamp=10 impossible_jump=10}"),
            std::string::npos)
      << events;
}

// RTPS 9.6.1.1: participant ID k of domain d listens for discovery on 7400 + 250 d + 10 + 2 k.
// Fast DDS moves up at most 100 IDs (builtin.mutation_tries) past where a process starts
// (up to 4 IDs per process here), so 105 IDs cover every participant on one host,
// unless the port number runs out first.
TEST(DdsFaults, PeerRangeCoversEveryAssignableId) {
  rd::TransportConfig loop;
  loop.kind = rd::TransportKind::kUdpLoopback;
  EXPECT_EQ(rd::peer_range(loop, 0), 105);
  EXPECT_EQ(rd::peer_range(loop, 120), 105);  // 7400 + 30000 + 10 + 2 * 104 < 65536
  EXPECT_EQ(rd::peer_range(loop, 232),
            (65535 - (7400 + 250 * 232 + 10)) / 2 + 1);  // 63: the last valid port
  loop.participants_per_host = 9;
  EXPECT_EQ(rd::peer_range(loop, 0), 9);
}
