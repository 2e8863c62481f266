#include <fcntl.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <vector>

#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/fleet_run.hpp"
#include "rendezvous_deploy/processes.hpp"
#include "rendezvous_deploy/runtime.hpp"
#include "rendezvous_deploy/security.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"

namespace rendezvous::deploy {

namespace dds = eprosima::fastdds::dds;

namespace {

struct Child {
  std::string name;
  pid_t pid = -1;
  int status = 0;
  bool exited = false;
};

/// Forks and execs one fleet process. Every child goes into the fleet's own process
/// group `group` (0: a new one, led by this child), so the fleet can be signalled as a
/// whole (kill -- -PGID) and a terminal's Ctrl-C reaches only the launcher, which stops
/// the children in order. Each child asks for SIGTERM when its parent dies
/// (PR_SET_PDEATHSIG), so a SIGKILLed launcher leaves no process behind. Linux sends that
/// signal when the *thread* that forked exits, not the process: spawn only from the
/// launcher's main thread, which lives as long as the launcher.
Child spawn(const std::string& name, const std::string& exe, const std::vector<std::string>& args,
            const std::string& out_path, pid_t group) {
  require(::gettid() == ::getpid(), "fleet up: spawn must run on the main thread (parent-death signal)");
  Child c;
  c.name = name;
  const pid_t parent = ::getpid();
  c.pid = ::fork();
  require(c.pid >= 0, "fleet up: fork failed for ", name);
  if (c.pid == 0) {
    ::setpgid(0, group);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(1);  // the launcher died before prctl took effect
    const int fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::perror("execv");
    ::_exit(127);
  }
  ::setpgid(c.pid, group == 0 ? c.pid : group);  // also here, so it holds before either runs on
  return c;
}

/// spawn() into the group of the fleet's first child.
void spawn_into(std::vector<Child>& children, const std::string& name, const std::string& exe,
                const std::vector<std::string>& args, const std::string& out_path) {
  children.push_back(spawn(name, exe, args, out_path, children.empty() ? 0 : children.front().pid));
}

void reap(std::vector<Child>& children, bool block_until_all, double timeout) {
  const double end = steady_seconds() + timeout;
  while (true) {
    bool all = true;
    for (auto& c : children) {
      if (c.exited) continue;
      const pid_t r = ::waitpid(c.pid, &c.status, WNOHANG);
      if (r == c.pid) c.exited = true;
      else all = false;
    }
    if (all || !block_until_all || steady_seconds() > end) return;
    ::usleep(20000);
  }
}

void stop_children(std::vector<Child>& children) {
  // Agents first (they send zero velocity), then the bearing service, then the plant.
  for (auto it = children.rbegin(); it != children.rend(); ++it) {
    if (!it->exited) ::kill(it->pid, SIGTERM);
  }
  reap(children, true, 5.0);
  for (auto& c : children) {
    if (!c.exited) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &c.status, 0);
      c.exited = true;
    }
  }
  if (!children.empty()) ::killpg(children.front().pid, SIGKILL);  // anything a child left in the group
}

std::string describe(const Child& c) {
  if (WIFEXITED(c.status)) return c.name + " exit " + std::to_string(WEXITSTATUS(c.status));
  if (WIFSIGNALED(c.status)) return c.name + " killed by signal " + std::to_string(WTERMSIG(c.status));
  return c.name + " ?";
}

std::vector<std::string> common_args(const std::string& config_path, const ProcessOptions& o) {
  std::vector<std::string> a{"--config", config_path};
  if (o.domain) a.insert(a.end(), {"--domain", std::to_string(*o.domain)});
  return a;
}

}  // namespace

int send_relocate(const FleetConfig& config, const std::string& robot, const Eigen::Vector3d& pose,
                  const ProcessOptions& options, double wait, double* acknowledged_at) {
  if (config.index_of(robot) < 0) throw ConfigError(config.source + ": unknown robot '" + robot + "'");
  Participant participant(participant_names::kRelocate, config.transport, options.domain_id());
  dds::TypeSupport ts(new rendezvous_msgs::msg::RelocateRobotPubSubType());
  auto* w = participant.writer(config.topics.relocate, ts, QosProfile::kDefault);
  // Wait for the simulator's reader to match, then send reliably.
  const double end = steady_seconds() + wait;
  dds::PublicationMatchedStatus st;
  while (steady_seconds() < end) {
    w->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    ::usleep(20000);
  }
  if (st.current_count == 0) {
    std::cerr << "relocate: no simulator listening on " << config.topics.relocate << "\n";
    return 1;
  }
  rendezvous_msgs::msg::RelocateRobot m;
  m.header().stamp(now_stamp());
  m.robot(robot);
  m.x(pose[0]);
  m.y(pose[1]);
  m.yaw(pose[2]);
  w->write(&m);
  const bool acked =
      w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<int32_t>(wait), 0)) ==
      ReturnCode_t::RETCODE_OK;
  if (acked && acknowledged_at != nullptr) *acknowledged_at = steady_seconds();
  return acked ? 0 : 1;
}

namespace {

/// Progress of `fleet up` from /rendezvous/status: a few lines a second on a
/// terminal (one line rewritten in place), one every few seconds otherwise.
class Progress {
 public:
  Progress(bool quiet, double t0_wall)
      : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1), t0_wall_(t0_wall) {}
  void on_status(const rendezvous_msgs::msg::RendezvousStatus& m) {
    std::lock_guard lock(mutex_);
    have_ = true;
    t_ = stamp_seconds(m.header().stamp()) - t0_wall_;
    distance_ = m.total_distance();
    flag_ = m.rendezvous();
  }
  void tick(double t) {
    if (quiet_ || t < next_) return;
    next_ = t + (tty_ ? 0.25 : 5.0);
    char buf[160];
    {
      std::lock_guard lock(mutex_);
      if (have_) {
        std::snprintf(buf, sizeof buf, "fleet up: t=%6.1f s  total distance %7.3f m  rendezvous %d", t_,
                      distance_, flag_ ? 1 : 0);
      } else {
        std::snprintf(buf, sizeof buf, "fleet up: t=%6.1f s  waiting for the bearing service's status",
                      t);
      }
    }
    std::fprintf(stderr, tty_ ? "\r%-70s" : "%s\n", buf);
    std::fflush(stderr);
    dirty_ = tty_;
  }
  /// Ends the line a terminal is rewriting, before any other output.
  void finish_line() {
    if (dirty_) std::fputc('\n', stderr);
    dirty_ = false;
  }

 private:
  const bool quiet_, tty_;
  const double t0_wall_;
  std::mutex mutex_;
  bool have_ = false, flag_ = false, dirty_ = false;
  double t_ = 0.0, distance_ = 0.0, next_ = 0.0;
};

}  // namespace

int run_fleet_up(const std::string& config_path, const FleetConfig& config,
                 const ProcessOptions& options, const std::string& self_exe) {
  install_stop_handlers();
  std::filesystem::create_directories(config.log_dir);
  // An earlier run's result must not pass for this one's while it runs.
  for (const char* f : {"summary.json", "timeseries.csv", "robots.csv"}) {
    std::filesystem::remove(std::filesystem::path(config.log_dir) / f);
  }
  std::vector<Child> children;
  const auto args = common_args(config_path, options);
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), args.begin(), args.end());
    return a;
  };
  const double t0_wall = wall_seconds();
  const double t0 = steady_seconds();
  if (!options.record.empty() || options.live_port >= 0) {  // first: stopped last (stop_children)
    std::vector<std::string> a{"record"};
    if (!options.record.empty())
      a.insert(a.end(), {"--output", std::filesystem::absolute(options.record).string()});
    if (options.live_port >= 0)
      a.insert(a.end(), {"--foxglove", std::to_string(options.live_port), "--foxglove-address",
                         options.live_address});
    spawn_into(children, "recorder", self_exe, with(a), config.log_dir + "/recorder.out");
  }
  if (config.simulator.enabled) {
    spawn_into(children, "simulator", self_exe, with({"sim"}), config.log_dir + "/simulator.out");
  }
  spawn_into(children, "bearing_service", self_exe, with({"bearing-service"}),
             config.log_dir + "/bearing_service.out");
  for (const auto& r : config.robots) {
    spawn_into(children, "agent_" + r, self_exe, with({"agent", "--robot", r}),
               config.log_dir + "/agent_" + r + ".out");
  }
  if (!options.quiet) {
    std::cerr << "fleet up: " << children.size() << " processes (process group " << children.front().pid
              << "), logs in " << config.log_dir << "\n";
  }
  // The launcher's own participant (after every fork: see spawn) reads the status.
  Progress progress(options.quiet, t0_wall);
  CallbackListener<rendezvous_msgs::msg::RendezvousStatus> status_listener(
      [&](const rendezvous_msgs::msg::RendezvousStatus& m) { progress.on_status(m); });
  Participant participant(participant_names::kFleetUp, config.transport,
                          options.domain_id());  // destroyed first
  dds::TypeSupport status_ts(new rendezvous_msgs::msg::RendezvousStatusPubSubType());
  participant.reader(config.topics.rendezvous_status, status_ts, QosProfile::kDefault, &status_listener);

  auto events = config.events;
  std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  std::vector<SentRelocation> sent;
  std::size_t next_event = 0;
  int rc = 0;
  while (!stop_requested()) {
    const double t = steady_seconds() - t0;
    if (options.duration > 0.0 && t >= options.duration) break;
    progress.tick(t);
    if (next_event < events.size() && t >= events[next_event].time) {
      const auto& e = events[next_event++];
      // The event happened when the simulator had it (acknowledged), not when sending
      // began: a new participant's discovery can take a second or more on a loaded
      // machine, and summary.json's lost/regained are judged from the event's time.
      double acked = steady_seconds();
      const int r = send_relocate(config, e.robot, e.pose, options, 5.0, &acked);
      const double delivered = acked - t0;
      if (r == 0) sent.push_back({delivered, e.robot, t});
      progress.finish_line();
      std::cerr << "fleet up: t=" << (r == 0 ? delivered : t) << " relocate " << e.robot
                << (r == 0 ? " delivered" : " FAILED") << "\n";
      if (r != 0) rc = 1;
    }
    reap(children, false, 0.0);
    const auto dead =
        std::find_if(children.begin(), children.end(), [](const Child& c) { return c.exited; });
    if (dead != children.end()) {
      progress.finish_line();
      std::cerr << "fleet up: " << describe(*dead) << " unexpectedly; stopping the fleet\n";
      rc = 1;
      break;
    }
    ::usleep(20000);
  }
  progress.finish_line();
  stop_children(children);
  for (const auto& c : children) {
    const bool clean = WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0;
    if (!clean) rc = 1;
    if (!options.quiet || !clean) std::cerr << "fleet up: " << describe(c) << "\n";
  }
  // The run as `rendezvous run` writes one (docs/file-formats.md), from the logs.
  try {
    const RunResult run = read_fleet_run(config, t0_wall, sent);
    write_fleet_run(config, run);
    std::cerr << "fleet up: " << describe_fleet_outcome(run.summary) << "; run output in "
              << config.log_dir << "\n";
  } catch (const std::exception& e) {
    std::cerr << "fleet up: no run output: " << e.what() << "\n";
    rc = 1;
  }
  return rc;
}

int run_latency_bench(const std::string& config_path, const FleetConfig& config,
                      const ProcessOptions& options, const std::string& self_exe, double rate_hz) {
  install_stop_handlers();
  require(config.topics.cmd_vel_type == CmdVelType::kTwistStamped, config.source,
          ": bench-latency needs topics.cmd_vel_type: twist_stamped (the stamp carries the pose time)");
  require(!config.simulator.enabled, config.source,
          ": bench-latency publishes the poses itself; disable the simulator");
  std::filesystem::create_directories(config.log_dir);
  apply_realtime(config.realtime, "bench-latency");
  const int n = config.num_robots();
  std::vector<Child> children;
  const auto args = common_args(config_path, options);
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), args.begin(), args.end());
    return a;
  };
  spawn_into(children, "bearing_service", self_exe, with({"bearing-service"}),
             config.log_dir + "/bearing_service.out");
  for (const auto& r : config.robots) {
    spawn_into(children, "agent_" + r, self_exe, with({"agent", "--robot", r}),
               config.log_dir + "/agent_" + r + ".out");
  }
  Participant participant(participant_names::kBench, config.transport, options.domain_id());
  dds::TypeSupport pose_ts(new geometry_msgs::msg::PoseStampedPubSubType());
  dds::TypeSupport cmd_ts(new geometry_msgs::msg::TwistStampedPubSubType());
  std::vector<dds::DataWriter*> writers;
  for (const auto& r : config.robots) {
    writers.push_back(participant.writer(FleetConfig::topic_for(config.topics.mocap_pose, r), pose_ts,
                                         QosProfile::kSensorData));
  }
  std::mutex mutex;
  std::vector<double> latencies;
  std::vector<std::vector<double>> per_robot(n);
  bool measuring = false;
  std::vector<std::unique_ptr<CallbackListener<geometry_msgs::msg::TwistStamped>>> listeners;
  for (int i = 0; i < n; ++i) {
    listeners.push_back(std::make_unique<CallbackListener<geometry_msgs::msg::TwistStamped>>(
        [&, i](const geometry_msgs::msg::TwistStamped& m) {
          const double lat = wall_seconds() - stamp_seconds(m.header().stamp());
          std::lock_guard lock(mutex);
          // Watchdog zeros carry their own send time (lat ~ 0): only pose-driven commands count.
          if (measuring && m.twist().linear().x() != 0.0) {
            latencies.push_back(lat);
            per_robot[i].push_back(lat);
          }
        }));
    participant.reader(FleetConfig::topic_for(config.topics.cmd_vel, config.robots[i]), cmd_ts,
                       QosProfile::kDefault, listeners.back().get());
  }
  const double warmup = 3.0;
  const double duration = options.duration > 0.0 ? options.duration : 10.0;
  const double period = 1.0 / rate_hz;
  geometry_msgs::msg::PoseStamped msg;
  const double t0 = steady_seconds();
  double next = t0;
  std::uint64_t sent = 0;
  while (!stop_requested()) {
    const double t = steady_seconds() - t0;
    if (t > warmup + duration) break;
    if (t > warmup) {
      std::lock_guard lock(mutex);
      measuring = true;
    }
    for (int i = 0; i < n; ++i) {
      // Robots on a 2 m circle, slowly rotating: every edge active, so every
      // command is non-zero and pose-driven.
      const double a = 2.0 * M_PI * i / n + 0.05 * t;
      geometry_msgs::msg::Point p;
      p.x(2.0 * std::cos(a));
      p.y(2.0 * std::sin(a));
      msg.header().stamp(now_stamp());
      msg.pose().position(p);
      msg.pose().orientation(quaternion_of_yaw(a + 1.0));
      writers[i]->write(&msg);
      if (measuring) ++sent;
    }
    next += period;
    const double wait = next - steady_seconds();
    if (wait > 0) ::usleep(static_cast<useconds_t>(wait * 1e6));
  }
  ::usleep(200000);
  std::vector<double> lat;
  {
    std::lock_guard lock(mutex);
    measuring = false;
    lat = latencies;
  }
  stop_children(children);
  if (lat.empty()) {
    std::cerr << "bench-latency: no commands received\n";
    return 1;
  }
  std::sort(lat.begin(), lat.end());
  auto pct_of = [](const std::vector<double>& v, double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
  };
  auto pct = [&](double q) { return pct_of(lat, q); };
  std::printf("bench-latency: robots=%d rate=%.0f Hz duration=%.1f s transport=%s\n", n, rate_hz,
              duration,
              config.transport.kind == TransportKind::kSharedMemory  ? "shm"
              : config.transport.kind == TransportKind::kUdpLoopback ? "udp_loopback"
                                                                     : "udp");
  std::printf("poses sent=%llu commands measured=%zu\n", static_cast<unsigned long long>(sent),
              lat.size());
  for (int i = 0; i < n; ++i) {
    std::lock_guard lock(mutex);
    auto& v = per_robot[i];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    std::printf("  %s (pose published %d of %d): n=%zu p50=%.3f p99=%.3f ms\n", config.robots[i].c_str(),
                i + 1, n, v.size(), 1e3 * pct_of(v, 0.5), 1e3 * pct_of(v, 0.99));
  }
  std::printf("mocap pose -> cmd_vel latency [ms]: p50=%.3f p99=%.3f max=%.3f\n", 1e3 * pct(0.5),
              1e3 * pct(0.99), 1e3 * lat.back());
  return 0;
}

}  // namespace rendezvous::deploy
