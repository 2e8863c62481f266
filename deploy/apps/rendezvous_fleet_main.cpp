// rendezvous-fleet: the DDS deployment of the bearing-only adaptive rendezvous
// law (issue 7). Thin: parse, load the configuration, run, map to an exit code.
//   0 success, 1 runtime failure, 2 bad configuration or arguments.
#include <unistd.h>

#include <climits>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "rendezvous_deploy/config.hpp"
#include "rendezvous_deploy/fleet_run.hpp"
#include "rendezvous_deploy/keystore.hpp"
#include "rendezvous_deploy/processes.hpp"

namespace rd = rendezvous::deploy;

namespace {
std::string self_exe() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "rendezvous-fleet";
  buf[n] = '\0';
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rendezvous-fleet: one controller process per robot over ROS 2-compatible DDS"};
  app.require_subcommand(1);
  std::string config_path;
  double duration = 0.0;
  int domain = -1;
  auto common = [&](CLI::App* sub, bool positional) {
    if (positional) sub->add_option("config", config_path, "fleet configuration (YAML)")->required();
    else sub->add_option("--config,config", config_path, "fleet configuration (YAML)")->required();
    sub->add_option("--duration", duration, "stop after this many seconds (0: until SIGINT/SIGTERM)");
    sub->add_option("--domain", domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  };
  auto* up = app.add_subcommand(
      "up", "start the simulator (if enabled), the bearing service and one agent per robot");
  common(up, true);
  bool quiet = false;
  up->add_flag("--quiet,-q", quiet, "no progress lines (the final line and errors still print)");
  std::string record_path;
  int live_port = -1;
  std::string live_address = "127.0.0.1";
  auto live_options = [&](CLI::App* sub) {
    sub->add_option("--foxglove", live_port,
                    "serve a live view (Foxglove WebSocket protocol) on this port (0: any free port)")
        ->check(CLI::Range(0, 65535));
    sub->add_option("--foxglove-address", live_address,
                    "address of the live view (default 127.0.0.1; any other address exposes the fleet's "
                    "data to that network: docs/deployment.md)");
  };
  up->add_option("--record", record_path,
                 "record every topic into this MCAP file (ROS 2 bag format; docs/deployment.md)");
  live_options(up);
  auto* record =
      app.add_subcommand("record",
                         "record every topic of the fleet into an MCAP file and/or serve it live");
  common(record, false);
  record->add_option("--output", record_path, "the MCAP file to write");
  live_options(record);
  auto* bs = app.add_subcommand("bearing-service",
                                "motion-capture role: poses in, bearings + rendezvous status out");
  common(bs, false);
  std::string robot;
  auto* agent = app.add_subcommand("agent", "one robot's controller: bearings in, cmd_vel out");
  common(agent, false);
  agent->add_option("--robot", robot, "robot name from the configuration")->required();
  auto* sim =
      app.add_subcommand("sim", "fleet simulator: N TurtleBot3 Burgers, motion capture, odometry");
  common(sim, false);
  std::vector<double> pose;
  auto* relocate =
      app.add_subcommand("relocate", "move one simulated robot (Experiment 2's disturbance)");
  common(relocate, false);
  relocate->add_option("--robot", robot, "robot name")->required();
  relocate->add_option("--pose", pose, "centroid pose x y yaw")->expected(3)->required();
  auto* validate = app.add_subcommand("validate", "check a configuration and print a summary");
  validate->add_option("config", config_path, "fleet configuration (YAML)")->required();
  auto* summarize = app.add_subcommand(
      "summarize",
      "write the run folder (summary.json, timeseries.csv, robots.csv) from the logs of processes "
      "started one by one, as `up` does at its end");
  summarize->add_option("config", config_path, "fleet configuration (YAML): its log_dir holds the logs")
      ->required();
  double start_wall = -1.0;
  summarize->add_option(
      "--start", start_wall,
      "wall-clock time [s since the epoch] that t counts from (default: the bearing service's "
      "first row)");
  double rate = 100.0;
  auto* bench =
      app.add_subcommand("bench-latency", "benchmark: mocap pose in -> cmd_vel out (not a test)");
  common(bench, true);
  bench->add_option("--rate", rate, "pose rate per robot [Hz]");

  auto* keystore = app.add_subcommand("keystore", "DDS Security: an SROS2-style keystore for the fleet");
  keystore->require_subcommand(1);
  auto* ks_create = keystore->add_subcommand(
      "create",
      "create DIR: identity and permissions CAs, and one enclave per process with exactly its topics");
  std::string keystore_dir;
  rd::KeystoreOptions ks_options;
  ks_create->add_option("dir", keystore_dir, "the keystore directory to create")->required();
  ks_create->add_option("--config", config_path, "fleet configuration (YAML): its robots and topics")
      ->required();
  ks_create
      ->add_option("--days", ks_options.validity_days,
                   "validity of the certificates and permissions [days]")
      ->capture_default_str();
  ks_create->add_flag("--force", ks_options.force,
                      "replace DIR when it is not empty (what it held is deleted)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  rd::ProcessOptions opts;
  opts.duration = duration;
  opts.quiet = quiet;
  opts.record = record_path;
  opts.live_port = live_port;
  opts.live_address = live_address;
  if (domain >= 0) opts.domain = domain;
  try {
    const rd::FleetConfig config = rd::load_fleet_config(config_path);
    if (*ks_create) {
      rd::create_keystore(keystore_dir, config, ks_options);
      std::cout << "keystore " << keystore_dir << ": " << rd::fleet_grants(config).size()
                << " enclaves; turn it on with `security: {keystore: " << keystore_dir << "}` in "
                << config_path << "\n";
      return 0;
    }
    if (*validate) {
      std::cout << config_path << ": ok: fleet '" << config.name << "', " << config.num_robots()
                << " robots, " << config.edges.size() << " edges, a_ij " << config.weight << ", delta "
                << config.sensing.delta << ", cmd_vel "
                << (config.topics.cmd_vel_type == rd::CmdVelType::kTwist ? "Twist" : "TwistStamped")
                << ", simulator " << (config.simulator.enabled ? "on" : "off") << ", security "
                << (config.transport.keystore.empty()
                        ? "off"
                        : "on (keystore " + config.transport.keystore + ")")
                << ", safety filter ";
      if (config.safety.filter == rd::SafetyFilterKind::kCbf)
        std::cout << "cbf (margin " << config.safety.margin << " m)";
      else std::cout << "none";
      std::cout << "\n";
      return 0;
    }
    if (*summarize) {
      // No relocation events: `up` is the one that sends them.
      const double t0 =
          start_wall >= 0.0 ? start_wall : rd::read_fleet_run(config, 0.0, {}).samples.front().t;
      const auto run = rd::read_fleet_run(config, t0, {});
      rd::write_fleet_run(config, run);
      std::cout << "rendezvous-fleet summarize: " << rd::describe_fleet_outcome(run.summary)
                << "; run output in " << config.log_dir << "\n";
      return 0;
    }
    (void)opts.domain_id();  // validates ROS_DOMAIN_ID before any DDS entity exists
    if (*up) return rd::run_fleet_up(config_path, config, opts, self_exe());
    if (*bs) return rd::run_bearing_service(config, opts);
    if (*record) return rd::run_recorder(config, opts, {record_path, live_port, live_address});
    if (*agent) return rd::run_agent(config, robot, opts);
    if (*sim) return rd::run_simulator(config, opts);
    if (*relocate) return rd::send_relocate(config, robot, {pose[0], pose[1], pose[2]}, opts);
    if (*bench) return rd::run_latency_bench(config_path, config, opts, self_exe(), rate);
  } catch (const rd::ConfigError& e) {
    std::cerr << "rendezvous-fleet: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rendezvous-fleet: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
