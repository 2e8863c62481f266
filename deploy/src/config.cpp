#include "rendezvous_deploy/config.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace rendezvous::deploy {
namespace {

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(source_ + ": " + key + ": " + what);
  }

  void check_keys(const YAML::Node& node, const std::string& key,
                  const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(key, "expected a mapping");
    for (const auto& kv : node) {
      // A YAML key may be a list or a map ("? [a]: 1", "{[a]: 1}"); a config key is text.
      if (!kv.first.IsScalar()) {
        fail(key.empty() ? "top level" : key, std::string("expected keys that are text, got a ") +
                                                  (kv.first.IsSequence() ? "list" : "map") +
                                                  " as a key");
      }
      const auto name = kv.first.as<std::string>();
      if (!allowed.count(name)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(key.empty() ? name : key + "." + name, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& key, double fallback, double lo, double hi,
                bool lo_open = false) const {
    if (!node) return fallback;
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + scalar(node) + "'");
    }
    if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo)) {
      std::ostringstream os;
      os << "expected a value in " << (lo_open ? "(" : "[") << lo << ", " << hi << "], got " << v;
      fail(key, os.str());
    }
    return v;
  }

  std::string text(const YAML::Node& node, const std::string& key, const std::string& fallback) const {
    if (!node) return fallback;
    if (!node.IsScalar()) fail(key, "expected a string");
    return node.as<std::string>();
  }

  bool boolean(const YAML::Node& node, const std::string& key, bool fallback) const {
    if (!node) return fallback;
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false, got '" + scalar(node) + "'");
    }
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key, std::size_t n) const {
    if (!node.IsSequence() || node.size() != n) {
      fail(key, "expected a list of " + std::to_string(n) + " numbers");
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back(number(node[i], key + "[" + std::to_string(i) + "]", 0.0, -1e6, 1e6));
    }
    return out;
  }

  static std::string scalar(const YAML::Node& node) {
    return node.IsScalar() ? node.Scalar() : std::string("<non-scalar>");
  }

 private:
  std::string source_;
};

VelocityLimits parse_limits(const Parser& p, const YAML::Node& n, const std::string& key,
                            VelocityLimits fallback) {
  if (!n) return fallback;
  p.check_keys(n, key, {"max_linear", "max_angular"});
  fallback.max_linear = p.number(n["max_linear"], key + ".max_linear", fallback.max_linear, 0, 10, true);
  fallback.max_angular =
      p.number(n["max_angular"], key + ".max_angular", fallback.max_angular, 0, 100, true);
  return fallback;
}

std::string topic_pattern(const Parser& p, const YAML::Node& n, const std::string& key,
                          const std::string& fallback, bool per_robot) {
  auto t = p.text(n, key, fallback);
  if (t.empty() || t[0] != '/') p.fail(key, "expected a ROS name starting with '/', got '" + t + "'");
  if (per_robot && t.find("{robot}") == std::string::npos) {
    p.fail(key, "expected a template containing {robot}, got '" + t + "'");
  }
  return t;
}

void parse_boundary(const Parser& p, const YAML::Node& b, BoundaryLimits& out) {
  p.check_keys(b, "boundary",
               {"unit_tolerance", "max_rate", "max_future", "max_age", "max_speed", "jump_slack"});
  const BoundaryLimits d;
  out.unit_tolerance =
      p.number(b["unit_tolerance"], "boundary.unit_tolerance", d.unit_tolerance, 0.0, 1.0, true);
  out.max_rate = p.number(b["max_rate"], "boundary.max_rate", d.max_rate, 0.0, 1e6, true);
  out.max_future = p.number(b["max_future"], "boundary.max_future", d.max_future, 0.0, 1e6);
  out.max_age = p.number(b["max_age"], "boundary.max_age", d.max_age, 0.0, 1e9, true);
  out.max_speed = p.number(b["max_speed"], "boundary.max_speed", d.max_speed, 0.0, 1e3, true);
  out.jump_slack = p.number(b["jump_slack"], "boundary.jump_slack", d.jump_slack, 0.0, 1e3);
}

}  // namespace

int FleetConfig::index_of(const std::string& robot) const {
  for (int i = 0; i < num_robots(); ++i) {
    if (robots[i] == robot) return i;
  }
  return -1;
}

SensingGraph FleetConfig::graph() const {
  std::vector<Edge> e;
  for (const auto& [i, j] : edges) e.push_back({i, j, weight});
  return SensingGraph(num_robots(), e);
}

std::string FleetConfig::topic_for(const std::string& pattern, const std::string& robot) {
  std::string out = pattern;
  const std::string key = "{robot}";
  for (auto pos = out.find(key); pos != std::string::npos; pos = out.find(key, pos + robot.size())) {
    out.replace(pos, key.size(), robot);
  }
  return out;
}

FleetConfig parse_fleet_config(const std::string& yaml_text, const std::string& source) {
  const Parser p(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": malformed YAML: " + e.what());
  }
  if (!root || !root.IsMap()) throw ConfigError(source + ": expected a YAML mapping at the top level");
  p.check_keys(root, "",
               {"name", "robots", "graph", "topics", "sensing", "agent", "simulator", "transport",
                "impairment", "realtime", "safety", "boundary", "log_dir", "events", "security"});
  FleetConfig c;
  c.source = source;
  c.name = p.text(root["name"], "name", c.name);

  // robots: names, unique, ROS-name safe.
  const auto robots = root["robots"];
  if (!robots || !robots.IsSequence() || robots.size() == 0)
    p.fail("robots", "expected a non-empty list of robot names");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto key = "robots[" + std::to_string(i) + "]";
    const auto name = p.text(robots[i], key, "");
    if (name.empty()) p.fail(key, "expected a non-empty name");
    for (char ch : name) {
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) {
        p.fail(key, "robot names may hold letters, digits and '_' only, got '" + name + "'");
      }
    }
    if (c.index_of(name) >= 0) p.fail(key, "duplicate robot name '" + name + "'");
    c.robots.push_back(name);
  }

  // graph: edges by robot name.
  const auto graph = root["graph"];
  if (!graph) p.fail("graph", "missing");
  p.check_keys(graph, "graph", {"weight", "edges"});
  c.weight = p.number(graph["weight"], "graph.weight", c.weight, 0.0, 100.0, true);
  const auto edges = graph["edges"];
  if (!edges || !edges.IsSequence()) p.fail("graph.edges", "expected a list of [robot, robot] pairs");
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto key = "graph.edges[" + std::to_string(k) + "]";
    if (!edges[k].IsSequence() || edges[k].size() != 2) p.fail(key, "expected a pair [robot, robot]");
    int ends[2];
    for (int e = 0; e < 2; ++e) {
      const auto name = p.text(edges[k][e], key, "");
      ends[e] = c.index_of(name);
      if (ends[e] < 0) p.fail(key, "unknown robot '" + name + "' (not listed in robots)");
    }
    c.edges.emplace_back(ends[0], ends[1]);
  }
  try {
    (void)c.graph();
  } catch (const InvalidArgument& e) {
    p.fail("graph", e.what());
  }

  if (const auto t = root["topics"]) {
    p.check_keys(t, "topics",
                 {"cmd_vel", "cmd_vel_type", "mocap_pose", "odom", "bearings", "agent_status",
                  "rendezvous_status", "relocate", "scan"});
    auto& o = c.topics;
    o.cmd_vel = topic_pattern(p, t["cmd_vel"], "topics.cmd_vel", o.cmd_vel, true);
    o.mocap_pose = topic_pattern(p, t["mocap_pose"], "topics.mocap_pose", o.mocap_pose, true);
    o.odom = topic_pattern(p, t["odom"], "topics.odom", o.odom, true);
    o.bearings = topic_pattern(p, t["bearings"], "topics.bearings", o.bearings, true);
    o.agent_status = topic_pattern(p, t["agent_status"], "topics.agent_status", o.agent_status, true);
    o.rendezvous_status =
        topic_pattern(p, t["rendezvous_status"], "topics.rendezvous_status", o.rendezvous_status, false);
    o.relocate = topic_pattern(p, t["relocate"], "topics.relocate", o.relocate, false);
    o.scan = topic_pattern(p, t["scan"], "topics.scan", o.scan, true);
    const auto type = p.text(t["cmd_vel_type"], "topics.cmd_vel_type", "twist");
    if (type == "twist") o.cmd_vel_type = CmdVelType::kTwist;
    else if (type == "twist_stamped") o.cmd_vel_type = CmdVelType::kTwistStamped;
    else p.fail("topics.cmd_vel_type", "expected 'twist' or 'twist_stamped', got '" + type + "'");
  }

  if (const auto s = root["sensing"]) {
    p.check_keys(s, "sensing", {"delta", "stale_timeout", "velocity_filter", "status_rate_hz"});
    auto& o = c.sensing;
    o.delta = p.number(s["delta"], "sensing.delta", o.delta, 0.0, 100.0, true);
    o.stale_timeout =
        p.number(s["stale_timeout"], "sensing.stale_timeout", o.stale_timeout, 0, 60, true);
    o.velocity_filter =
        p.number(s["velocity_filter"], "sensing.velocity_filter", o.velocity_filter, 0, 1, true);
    o.status_rate_hz =
        p.number(s["status_rate_hz"], "sensing.status_rate_hz", o.status_rate_hz, 0, 1000, true);
  }

  if (const auto a = root["agent"]) {
    p.check_keys(a, "agent",
                 {"k_c", "gamma", "isolated", "head_offset", "virtual_mass", "virtual_inertia", "limits",
                  "input_timeout", "watchdog_rate_hz", "max_step", "heading_source", "velocity_source",
                  "theta_hat0", "persist_theta_hat", "state_dir"});
    auto& o = c.agent;
    o.gains.k_c = p.number(a["k_c"], "agent.k_c", o.gains.k_c, 0, 1e4, true);
    o.gains.gamma = p.number(a["gamma"], "agent.gamma", o.gains.gamma, 0, 1e4, true);
    const auto iso = p.text(a["isolated"], "agent.isolated", "damp_to_rest");
    if (iso == "damp_to_rest") o.isolated = IsolatedPolicy::kDampToRest;
    else if (iso == "zero_force") o.isolated = IsolatedPolicy::kZeroForce;
    else p.fail("agent.isolated", "expected 'damp_to_rest' or 'zero_force', got '" + iso + "'");
    o.head_offset = p.number(a["head_offset"], "agent.head_offset", o.head_offset, 0, 10, true);
    o.virtual_mass = p.number(a["virtual_mass"], "agent.virtual_mass", o.virtual_mass, 0, 1e4, true);
    o.virtual_inertia =
        p.number(a["virtual_inertia"], "agent.virtual_inertia", o.virtual_inertia, 0, 1e4, true);
    o.limits = parse_limits(p, a["limits"], "agent.limits", o.limits);
    o.input_timeout = p.number(a["input_timeout"], "agent.input_timeout", o.input_timeout, 0, 60, true);
    o.watchdog_rate_hz =
        p.number(a["watchdog_rate_hz"], "agent.watchdog_rate_hz", o.watchdog_rate_hz, 0, 1000, true);
    o.max_step = p.number(a["max_step"], "agent.max_step", o.max_step, 0, 1, true);
    const auto hs = p.text(a["heading_source"], "agent.heading_source", "bearings");
    if (hs == "bearings") o.heading_source = HeadingSource::kBearings;
    else if (hs == "odometry") o.heading_source = HeadingSource::kOdometry;
    else p.fail("agent.heading_source", "expected 'bearings' or 'odometry', got '" + hs + "'");
    const auto vs = p.text(a["velocity_source"], "agent.velocity_source", "virtual");
    if (vs == "virtual") o.velocity_source = VelocitySource::kVirtual;
    else if (vs == "measured") o.velocity_source = VelocitySource::kMeasured;
    else p.fail("agent.velocity_source", "expected 'virtual' or 'measured', got '" + vs + "'");
    if (a["theta_hat0"]) {
      const auto v = p.numbers(a["theta_hat0"], "agent.theta_hat0", 2);
      o.theta_hat0 = {v[0], v[1]};
    }
    o.persist_theta_hat =
        p.boolean(a["persist_theta_hat"], "agent.persist_theta_hat", o.persist_theta_hat);
    o.state_dir = p.text(a["state_dir"], "agent.state_dir", o.state_dir);
  }

  if (const auto s = root["simulator"]) {
    p.check_keys(s, "simulator",
                 {"enabled", "rate_hz", "mocap_rate_hz", "odom_rate_hz", "time_constant",
                  "command_timeout", "head_offset", "limits", "initial", "footprint_radius", "lidar",
                  "plant", "plant_model"});
    auto& o = c.simulator;
    o.enabled = p.boolean(s["enabled"], "simulator.enabled", o.enabled);
    o.rate_hz = p.number(s["rate_hz"], "simulator.rate_hz", o.rate_hz, 0, 10000, true);
    o.mocap_rate_hz =
        p.number(s["mocap_rate_hz"], "simulator.mocap_rate_hz", o.mocap_rate_hz, 0, 1000, true);
    o.odom_rate_hz =
        p.number(s["odom_rate_hz"], "simulator.odom_rate_hz", o.odom_rate_hz, 0, 1000, true);
    o.time_constant = p.number(s["time_constant"], "simulator.time_constant", o.time_constant, 0, 10);
    o.command_timeout =
        p.number(s["command_timeout"], "simulator.command_timeout", o.command_timeout, 0, 60, true);
    o.head_offset = p.number(s["head_offset"], "simulator.head_offset", o.head_offset, 0, 10, true);
    o.limits = parse_limits(p, s["limits"], "simulator.limits", o.limits);
    o.footprint_radius =
        p.number(s["footprint_radius"], "simulator.footprint_radius", o.footprint_radius, 0, 10, true);
    o.plant = p.text(s["plant"], "simulator.plant", o.plant);
    if (o.plant != "kinematic" && o.plant != "mujoco")
      p.fail("simulator.plant", "expected kinematic or mujoco, got '" + o.plant + "'");
#ifndef RENDEZVOUS_WITH_MUJOCO
    if (o.plant == "mujoco")
      p.fail("simulator.plant", "mujoco: this build has no MuJoCo plant (install libmujoco-dev)");
#endif
    o.plant_model = p.text(s["plant_model"], "simulator.plant_model", o.plant_model);
    if (o.plant_model != "default" && !std::filesystem::is_regular_file(o.plant_model))
      p.fail("simulator.plant_model", "no MJCF file '" + o.plant_model + "'");
    if (const auto l = s["lidar"]) {
      p.check_keys(l, "simulator.lidar", {"enabled", "rate_hz", "num_beams", "range_min", "range_max"});
      auto& lo = o.lidar;
      lo.enabled = p.boolean(l["enabled"], "simulator.lidar.enabled", lo.enabled);
      lo.rate_hz = p.number(l["rate_hz"], "simulator.lidar.rate_hz", lo.rate_hz, 0, 1000, true);
      const double beams =
          p.number(l["num_beams"], "simulator.lidar.num_beams", lo.num_beams, 1, 100000);
      if (beams != std::floor(beams))
        p.fail("simulator.lidar.num_beams", "expected an integer in [1, 100000]");
      lo.num_beams = static_cast<int>(beams);
      lo.range_min = p.number(l["range_min"], "simulator.lidar.range_min", lo.range_min, 0, 1000);
      lo.range_max =
          p.number(l["range_max"], "simulator.lidar.range_max", lo.range_max, lo.range_min, 1000, true);
      if (lo.range_max <= lo.range_min) {
        std::ostringstream os;
        os << "expected a value above range_min (" << lo.range_min << "), got " << lo.range_max;
        p.fail("simulator.lidar.range_max", os.str());
      }
    }
    if (const auto init = s["initial"]) {
      if (!init.IsMap()) p.fail("simulator.initial", "expected a mapping robot: [x, y, yaw]");
      for (const auto& kv : init) {
        const auto name = kv.first.as<std::string>();
        const auto key = "simulator.initial." + name;
        if (c.index_of(name) < 0) p.fail(key, "unknown robot '" + name + "' (not listed in robots)");
        const auto v = p.numbers(kv.second, key, 3);
        o.initial[name] = {v[0], v[1], v[2]};
      }
    }
    if (o.enabled) {
      for (const auto& r : c.robots) {
        if (!o.initial.count(r)) p.fail("simulator.initial", "no initial pose for robot '" + r + "'");
      }
    }
  } else {
    c.simulator.enabled = false;
  }

  if (const auto t = root["transport"]) {
    p.check_keys(t, "transport", {"kind", "interfaces", "initial_peers", "participants_per_host"});
    const auto kind = p.text(t["kind"], "transport.kind", "shm");
    if (kind == "shm") c.transport.kind = TransportKind::kSharedMemory;
    else if (kind == "udp_loopback") c.transport.kind = TransportKind::kUdpLoopback;
    else if (kind == "udp") c.transport.kind = TransportKind::kUdp;
    else p.fail("transport.kind", "expected 'shm', 'udp_loopback' or 'udp', got '" + kind + "'");
    for (const char* list : {"interfaces", "initial_peers"}) {
      const auto n = t[list];
      if (!n) continue;
      if (!n.IsSequence()) p.fail(std::string("transport.") + list, "expected a list of IPv4 addresses");
      auto& out = std::string(list) == "interfaces" ? c.transport.interfaces : c.transport.initial_peers;
      for (const auto& e : n) out.push_back(e.as<std::string>());
    }
    const double per_host =
        p.number(t["participants_per_host"], "transport.participants_per_host", 0.0, 0.0, 1000.0);
    if (per_host != std::floor(per_host))
      p.fail("transport.participants_per_host", "expected an integer in [0, 1000]");
    c.transport.participants_per_host = static_cast<int>(per_host);
  }
  if (c.transport.kind == TransportKind::kUdp && c.transport.participants_per_host == 0) {
    // A host of a real fleet runs at most the service, every agent, a simulator or
    // mocap bridge and a relocation or ROS tool: robots + 4 IDs (docs/deployment.md).
    c.transport.participants_per_host = static_cast<int>(c.robots.size()) + 4;
  }

  if (const auto im = root["impairment"]) {
    p.check_keys(im, "impairment", {"loss", "delay"});
    c.impairment.loss = p.number(im["loss"], "impairment.loss", 0.0, 0.0, 0.99);
    c.impairment.delay = p.number(im["delay"], "impairment.delay", 0.0, 0.0, 5.0);
  }

  if (const auto b = root["boundary"]) parse_boundary(p, b, c.boundary);
  if (const auto rt = root["realtime"]) {
    p.check_keys(rt, "realtime", {"priority", "lock_memory"});
    const double prio = p.number(rt["priority"], "realtime.priority", 0.0, 0.0, 99.0);
    if (prio != std::floor(prio)) p.fail("realtime.priority", "expected an integer in [0, 99]");
    c.realtime.priority = static_cast<int>(prio);
    c.realtime.lock_memory = p.boolean(rt["lock_memory"], "realtime.lock_memory", false);
  }

  c.safety.body_radius = c.simulator.footprint_radius;
  if (const auto sf = root["safety"]) {
    p.check_keys(sf, "safety",
                 {"filter", "margin", "alpha", "body_radius", "num_sectors", "scan_timeout",
                  "sensor_offset"});
    auto& o = c.safety;
    const auto kind = p.text(sf["filter"], "safety.filter", "none");
    if (kind == "none") o.filter = SafetyFilterKind::kNone;
    else if (kind == "cbf") o.filter = SafetyFilterKind::kCbf;
    else p.fail("safety.filter", "expected 'none' or 'cbf', got '" + kind + "'");
    o.margin = p.number(sf["margin"], "safety.margin", o.margin, 0, 10);
    o.alpha = p.number(sf["alpha"], "safety.alpha", o.alpha, 0, 1000, true);
    o.body_radius = p.number(sf["body_radius"], "safety.body_radius", o.body_radius, 0, 10, true);
    const double sectors = p.number(sf["num_sectors"], "safety.num_sectors", o.num_sectors, 1, 3600);
    if (sectors != std::floor(sectors)) p.fail("safety.num_sectors", "expected an integer in [1, 3600]");
    o.num_sectors = static_cast<int>(sectors);
    o.scan_timeout = p.number(sf["scan_timeout"], "safety.scan_timeout", o.scan_timeout, 0, 60, true);
    if (sf["sensor_offset"]) {
      const auto v = p.numbers(sf["sensor_offset"], "safety.sensor_offset", 2);
      o.sensor_offset = {v[0], v[1]};
    }
  }

  c.log_dir = p.text(root["log_dir"], "log_dir", c.log_dir);

  if (const auto sec = root["security"]) {
    p.check_keys(sec, "security", {"keystore"});
    c.transport.keystore = p.text(sec["keystore"], "security.keystore", "");
    if (c.transport.keystore.empty())
      p.fail("security.keystore",
             "expected the keystore directory (rendezvous-fleet keystore create DIR)");
  }

  if (const auto ev = root["events"]) {
    if (!ev.IsSequence()) p.fail("events", "expected a list");
    for (std::size_t k = 0; k < ev.size(); ++k) {
      const auto key = "events[" + std::to_string(k) + "]";
      p.check_keys(ev[k], key, {"time", "relocate"});
      RelocateEvent e;
      e.time = p.number(ev[k]["time"], key + ".time", -1.0, 0.0, 1e6);
      if (!ev[k]["time"]) p.fail(key + ".time", "missing");
      const auto r = ev[k]["relocate"];
      if (!r) p.fail(key + ".relocate", "missing");
      p.check_keys(r, key + ".relocate", {"robot", "pose"});
      e.robot = p.text(r["robot"], key + ".relocate.robot", "");
      if (c.index_of(e.robot) < 0) p.fail(key + ".relocate.robot", "unknown robot '" + e.robot + "'");
      const auto v = p.numbers(r["pose"], key + ".relocate.pose", 3);
      e.pose = {v[0], v[1], v[2]};
      c.events.push_back(e);
    }
  }
  return c;
}

FleetConfig load_fleet_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_fleet_config(ss.str(), path);
}

int ros_domain_id() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 232) {
    throw ConfigError(std::string("ROS_DOMAIN_ID: expected an integer in [0, 232], got '") + env + "'");
  }
  return static_cast<int>(v);
}

}  // namespace rendezvous::deploy
