#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "rendezvous_deploy/config.hpp"

namespace rd = rendezvous::deploy;

namespace {
const char* kBase = R"(
robots: [a, b, c]
graph: {weight: 0.05, edges: [[a, b], [b, c]]}
)";

std::string error_of(const std::string& yaml) {
  try {
    rd::parse_fleet_config(yaml, "test.yaml");
  } catch (const rd::ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(FleetConfig, ShippedConfigsLoad) {
  for (const char* f : {"experiment2.yaml", "bench_latency.yaml", "real_robots.yaml"}) {
    const auto c = rd::load_fleet_config(std::string(RENDEZVOUS_SOURCE_DIR) + "/deploy/config/" + f);
    EXPECT_EQ(c.num_robots(), 6) << f;
    EXPECT_TRUE(c.graph().is_connected()) << f;
  }
}

TEST(FleetConfig, MinimalConfigGetsDefaults) {
  const auto c = rd::parse_fleet_config(kBase, "test.yaml");
  EXPECT_EQ(c.index_of("c"), 2);
  EXPECT_EQ(c.index_of("z"), -1);
  EXPECT_FALSE(c.simulator.enabled);
  EXPECT_EQ(rd::FleetConfig::topic_for(c.topics.cmd_vel, "b"), "/b/cmd_vel");
  EXPECT_EQ(rd::FleetConfig::topic_for(c.topics.mocap_pose, "b"), "/vrpn_mocap/b/pose");
}

TEST(FleetConfig, MalformedYamlIsAClearError) {
  EXPECT_NE(error_of("robots: [a, b\n graph: {").find("test.yaml: malformed YAML"), std::string::npos);
}

TEST(FleetConfig, GraphNamingMissingRobotIsRejected) {
  EXPECT_EQ(error_of("robots: [a, b]\ngraph: {edges: [[a, b], [b, z]]}"),
            "test.yaml: graph.edges[1]: unknown robot 'z' (not listed in robots)");
}

TEST(FleetConfig, DisconnectedGraphIsRejected) {
  EXPECT_NE(error_of("robots: [a, b, c]\ngraph: {edges: [[a, b]]}").find("test.yaml: graph:"),
            std::string::npos);
}

TEST(FleetConfig, UnknownKeyAndBadValuesAreRejected) {
  EXPECT_NE(error_of(std::string(kBase) + "sensing: {delt: 0.6}").find("sensing.delt: unknown key"),
            std::string::npos);
  EXPECT_EQ(error_of(std::string(kBase) + "sensing: {delta: -1}"),
            "test.yaml: sensing.delta: expected a value in (0, 100], got -1");
  EXPECT_EQ(error_of(std::string(kBase) + "topics: {cmd_vel_type: stamped}"),
            "test.yaml: topics.cmd_vel_type: expected 'twist' or 'twist_stamped', got 'stamped'");
  EXPECT_EQ(error_of(std::string(kBase) + "topics: {cmd_vel: /cmd_vel}"),
            "test.yaml: topics.cmd_vel: expected a template containing {robot}, got '/cmd_vel'");
  EXPECT_EQ(error_of("robots: [a, a]\ngraph: {edges: [[a, a]]}"),
            "test.yaml: robots[1]: duplicate robot name 'a'");
}

TEST(FleetConfig, SimulatorNeedsEveryInitialPoseAndKnownRobots) {
  EXPECT_EQ(error_of(std::string(kBase) + "simulator: {initial: {a: [0, 0, 0], b: [1, 0, 0]}}"),
            "test.yaml: simulator.initial: no initial pose for robot 'c'");
  EXPECT_EQ(error_of(std::string(kBase) + "simulator: {initial: {q: [0, 0, 0]}}"),
            "test.yaml: simulator.initial.q: unknown robot 'q' (not listed in robots)");
  EXPECT_EQ(error_of(std::string(kBase) + "events: [{time: 1, relocate: {robot: x, pose: [0, 0, 0]}}]"),
            "test.yaml: events[0].relocate.robot: unknown robot 'x'");
}

TEST(FleetConfig, RosDomainIdFromEnvironment) {
  ::setenv("ROS_DOMAIN_ID", "17", 1);
  EXPECT_EQ(rd::ros_domain_id(), 17);
  ::setenv("ROS_DOMAIN_ID", "seventeen", 1);
  EXPECT_THROW(rd::ros_domain_id(), rd::ConfigError);
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(rd::ros_domain_id(), 0);
}

TEST(FleetConfig, RealtimeSchedulingIsParsedAndChecked) {
  EXPECT_EQ(rd::parse_fleet_config(kBase, "test.yaml").realtime.priority, 0);  // off by default
  const auto c =
      rd::parse_fleet_config(std::string(kBase) + "realtime: {priority: 20, lock_memory: true}",
                             "test.yaml");
  EXPECT_EQ(c.realtime.priority, 20);
  EXPECT_TRUE(c.realtime.lock_memory);
  EXPECT_EQ(error_of(std::string(kBase) + "realtime: {priority: 120}"),
            "test.yaml: realtime.priority: expected a value in [0, 99], got 120");
  EXPECT_EQ(error_of(std::string(kBase) + "realtime: {priority: 2.5}"),
            "test.yaml: realtime.priority: expected an integer in [0, 99]");
  EXPECT_NE(error_of(std::string(kBase) + "realtime: {prio: 1}").find("realtime.prio: unknown key"),
            std::string::npos);
}

TEST(FleetConfig, ParticipantsPerHost) {
  const auto udp =
      rd::parse_fleet_config(std::string(kBase) + "transport: {kind: udp, initial_peers: [10.0.0.2]}\n",
                             "test.yaml");
  EXPECT_EQ(udp.transport.participants_per_host, 3 + 4);  // robots + service, sim, relocate, a ROS tool
  const auto loop =
      rd::parse_fleet_config(std::string(kBase) + "transport: {kind: udp_loopback}\n", "test.yaml");
  EXPECT_EQ(loop.transport.participants_per_host, 0);  // every ID Fast DDS can assign (rd::peer_range)
  const auto set = rd::parse_fleet_config(
      std::string(kBase) + "transport: {kind: udp_loopback, participants_per_host: 12}\n", "test.yaml");
  EXPECT_EQ(set.transport.participants_per_host, 12);
  EXPECT_NE(error_of(std::string(kBase) + "transport: {kind: udp, participants_per_host: 2.5}\n")
                .find("transport.participants_per_host"),
            std::string::npos);
}

TEST(FleetConfig, LidarAndSafetyFilterAreParsedWithBurgerDefaults) {
  const auto d = rd::parse_fleet_config(kBase, "test.yaml");
  EXPECT_EQ(rd::FleetConfig::topic_for(d.topics.scan, "b"), "/b/scan");
  EXPECT_TRUE(d.simulator.lidar.enabled);
  EXPECT_EQ(d.simulator.lidar.num_beams, 360);
  EXPECT_DOUBLE_EQ(d.simulator.lidar.rate_hz, 5.0);
  EXPECT_DOUBLE_EQ(d.simulator.footprint_radius, 0.11);
  EXPECT_EQ(d.safety.filter, rd::SafetyFilterKind::kNone);  // off by default
  const auto c = rd::parse_fleet_config(std::string(kBase) +
                                            "simulator: {footprint_radius: 0.13, lidar: {rate_hz: 10, "
                                            "range_max: 8}, initial: {a: [0, 0, 0], "
                                            "b: [1, 0, 0], c: [2, 0, 0]}}\nsafety: {filter: cbf, "
                                            "margin: 0.1, sensor_offset: [-0.032, 0]}\n",
                                        "test.yaml");
  EXPECT_EQ(c.safety.filter, rd::SafetyFilterKind::kCbf);
  EXPECT_DOUBLE_EQ(c.safety.margin, 0.1);
  EXPECT_DOUBLE_EQ(c.safety.body_radius, 0.13);  // the simulator's footprint unless given
  EXPECT_DOUBLE_EQ(c.safety.sensor_offset.x(), -0.032);
  EXPECT_DOUBLE_EQ(c.simulator.lidar.range_max, 8.0);
  EXPECT_DOUBLE_EQ(c.simulator.lidar.rate_hz, 10.0);
  EXPECT_EQ(error_of(std::string(kBase) + "safety: {filter: cbf, margin: -0.01}"),
            "test.yaml: safety.margin: expected a value in [0, 10], got -0.01");
  EXPECT_EQ(error_of(std::string(kBase) + "safety: {filter: qp}"),
            "test.yaml: safety.filter: expected 'none' or 'cbf', got 'qp'");
  EXPECT_EQ(error_of(std::string(kBase) +
                     "simulator: {footprint_radius: 0, initial: {a: [0, 0, 0], b: [1, 0, 0], "
                     "c: [2, 0, 0]}}"),
            "test.yaml: simulator.footprint_radius: expected a value in (0, 10], got 0");
  EXPECT_EQ(error_of(std::string(kBase) + "simulator: {lidar: {range_min: 4}, initial: {a: [0, 0, 0], "
                                          "b: [1, 0, 0], c: [2, 0, 0]}}"),
            "test.yaml: simulator.lidar.range_max: expected a value above range_min (4), got 3.5");
  EXPECT_EQ(error_of(std::string(kBase) + "topics: {scan: /scan}"),
            "test.yaml: topics.scan: expected a template containing {robot}, got '/scan'");
}

TEST(FleetConfig, BoundaryLimitsAreParsedAndChecked) {
  const rd::BoundaryLimits d;
  const auto c0 = rd::parse_fleet_config(kBase, "test.yaml");
  EXPECT_EQ(c0.boundary.max_future, d.max_future);
  EXPECT_EQ(c0.boundary.unit_tolerance, d.unit_tolerance);
  const auto c = rd::parse_fleet_config(std::string(kBase) +
                                            "boundary: {unit_tolerance: 0.05, max_rate: 20, max_future: "
                                            "0.2, max_age: 1, max_speed: 0.5, jump_slack: 0.1}",
                                        "test.yaml");
  EXPECT_EQ(c.boundary.unit_tolerance, 0.05);
  EXPECT_EQ(c.boundary.max_rate, 20.0);
  EXPECT_EQ(c.boundary.max_future, 0.2);
  EXPECT_EQ(c.boundary.max_age, 1.0);
  EXPECT_EQ(c.boundary.max_speed, 0.5);
  EXPECT_EQ(c.boundary.jump_slack, 0.1);
  EXPECT_EQ(error_of(std::string(kBase) + "boundary: {max_speed: 0}"),
            "test.yaml: boundary.max_speed: expected a value in (0, 1000], got 0");
  EXPECT_NE(
      error_of(std::string(kBase) + "boundary: {max_futur: 1}").find("boundary.max_futur: unknown key"),
      std::string::npos);
}

// Found by fuzz/fleet_config.cpp: a list as a key escaped as yaml-cpp's "bad conversion".
TEST(FleetConfig, AKeyThatIsNotTextIsAClearError) {
  EXPECT_EQ(error_of("{[a]: 1}"),
            "test.yaml: top level: expected keys that are text, got a list as a key");
  EXPECT_EQ(error_of(std::string(kBase) + "sensing: {? {a: 1} : 2}\n"),
            "test.yaml: sensing: expected keys that are text, got a map as a key");
}
