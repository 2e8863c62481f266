#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>

#include "rendezvous_deploy/agent_core.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/laser_scan_msg.hpp"
#include "rendezvous_deploy/processes.hpp"
#include "rendezvous_deploy/run_log.hpp"
#include "rendezvous_deploy/runtime.hpp"
#include "rendezvous_deploy/security.hpp"
#include "rendezvous_deploy/wire.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"

namespace rendezvous::deploy {

namespace dds = eprosima::fastdds::dds;

namespace {
/// AgentStatus.state values (documented in AgentStatus.msg).
enum AgentMode : std::uint8_t { kWaiting = 0, kRunning = 1, kFaultInputTimeout = 2, kShutdown = 3 };
}  // namespace

int run_agent(const FleetConfig& config, const std::string& robot, const ProcessOptions& options) {
  install_stop_handlers();
  apply_realtime(config.realtime, "agent " + robot);
  const AgentCore core(config, robot);  // throws ConfigError for an unknown robot
  const AgentConfig& ac = config.agent;
  RunLog log(config.log_dir + "/agent_" + robot + ".log");
  const double t0 = steady_seconds();
  auto event = [&](const std::string& what) {
    log.line(log_wall_time(wall_seconds()) + " t=" + log_number(steady_seconds() - t0) + " " + what);
  };

  AgentState state = core.initial_state();
  const std::string state_path = ac.state_dir + "/" + robot + ".theta_hat";
  if (ac.persist_theta_hat) {
    std::filesystem::create_directories(ac.state_dir);
    std::string why;
    if (auto th = load_theta_hat(state_path, robot, why)) {
      state.theta_hat = *th;
      event("theta_hat_restored " + log_number((*th)[0]) + " " + log_number((*th)[1]) + " from " +
            state_path);
    } else {
      event("theta_hat_initial " + log_number(state.theta_hat[0]) + " " +
            log_number(state.theta_hat[1]) + " (" + why + ")");
    }
  }

  auto participant = std::make_unique<Participant>(participant_names::agent(robot), config.transport,
                                                   options.domain_id());
  const bool stamped = config.topics.cmd_vel_type == CmdVelType::kTwistStamped;
  dds::TypeSupport cmd_ts(
      stamped ? static_cast<dds::TopicDataType*>(new geometry_msgs::msg::TwistStampedPubSubType())
              : new geometry_msgs::msg::TwistPubSubType());
  auto bearing_type = new CountingType<rendezvous_msgs::msg::BearingMeasurementsPubSubType>();
  auto undecodable = bearing_type->rejected_;
  dds::TypeSupport bearing_ts(bearing_type);
  dds::TypeSupport status_ts(new rendezvous_msgs::msg::AgentStatusPubSubType());
  auto* cmd_writer = participant->writer(FleetConfig::topic_for(config.topics.cmd_vel, robot), cmd_ts,
                                         QosProfile::kDefault);
  auto* status_writer = participant->writer(FleetConfig::topic_for(config.topics.agent_status, robot),
                                            status_ts, QosProfile::kDefault);

  std::mutex mutex;
  double last_input = -1e300;  // steady time of the last accepted input
  bool odom_seen = false;
  double odom_time = -1e300;
  Eigen::Vector2d odom_heading_rate = Eigen::Vector2d::Zero();
  Pose2d odom_pose;  // own pose in the odometry frame (the safety filter's odometry)

  // The safety filter (docs/safety.md) and the state it needs: the newest scan and
  // the odometry pose it arrived at. Reported in the log and in AgentStatus.
  std::optional<SafetyFilter> safety;
  if (config.safety.filter == SafetyFilterKind::kCbf) safety.emplace(safety_filter_parameters(config));
  std::optional<SafetyFilter::Obstacles> held_scan;  // the newest scan's points, odometry frame
  double scan_time = -1e300;
  std::uint64_t safety_interventions = 0, safety_infeasible = 0, safety_no_scan = 0, bad_scans = 0;
  double safety_min_barrier = std::numeric_limits<double>::infinity();
  double safety_max_correction = 0.0;
  PoseStream odom_stream;  // the boundary rules' memory of the odometry poses
  AgentMode mode = kWaiting;
  RejectionCounter rejected;  // per reason (sample_guard.hpp)
  std::uint64_t rejected_exceptions = 0;
  std::uint64_t accepted = 0;

  geometry_msgs::msg::Twist twist;
  geometry_msgs::msg::TwistStamped twist_stamped;
  auto publish = [&](const Eigen::Vector2d& cmd, const builtin_interfaces::msg::Time& stamp) {
    geometry_msgs::msg::Vector3 lin, ang;
    lin.x(cmd[0]);
    ang.z(cmd[1]);
    if (stamped) {
      twist_stamped.header().stamp(stamp);
      twist_stamped.header().frame_id(robot + "/base_link");
      twist_stamped.twist().linear(lin);
      twist_stamped.twist().angular(ang);
      cmd_writer->write(&twist_stamped);
    } else {
      twist.linear(lin);
      twist.angular(ang);
      cmd_writer->write(&twist);
    }
  };

  // The law's command through the safety filter (when on), under `mutex`. Without a
  // scan newer than safety.scan_timeout the robot cannot see: zero command.
  auto safe_command = [&](const Eigen::Vector2d& command, double now) -> Eigen::Vector2d {
    if (!safety) return command;
    if (!held_scan || now - scan_time > config.safety.scan_timeout) {
      ++safety_no_scan;
      if (safety_no_scan <= 20 || safety_no_scan % 100 == 0) {
        event("safety_no_scan age=" + log_number(std::min(now - scan_time, 1e9)) +
              " count=" + std::to_string(safety_no_scan) + " -> zero velocity");
      }
      safety_min_barrier = std::numeric_limits<double>::infinity();
      return Eigen::Vector2d::Zero();
    }
    const auto result = safety->filter(*held_scan, odom_pose, command);
    const auto& r = result.report;
    safety_min_barrier = r.min_barrier;
    if (r.intervened) {
      ++safety_interventions;
      safety_infeasible += r.infeasible;
      safety_max_correction = std::max(safety_max_correction, r.correction);
      if (safety_interventions <= 20 || safety_interventions % 100 == 0 || r.infeasible) {
        event("safety_intervened count=" + std::to_string(safety_interventions) +
              " correction=" + log_number(r.correction) + " active=" + std::to_string(r.num_active) +
              " min_barrier=" + log_number(r.min_barrier) + " infeasible=" + (r.infeasible ? "1" : "0") +
              " cmd=" + log_number(command[0]) + "," + log_number(command[1]) + " -> " +
              log_number(result.command[0]) + "," + log_number(result.command[1]));
      }
    }
    return result.command;
  };

  auto on_bearings = [&](const ReceivedMeasurements& in, builtin_interfaces::msg::Time stamp) {
    std::lock_guard lock(mutex);
    if (stop_requested() || mode == kShutdown) return;
    std::optional<Eigen::Vector2d> measured;
    const double now = steady_seconds();
    if (ac.heading_source == HeadingSource::kOdometry) {
      if (!odom_seen || now - odom_time > ac.input_timeout) return;  // the watchdog stops the robot
      measured = odom_heading_rate;
    }
    AgentStep step;
    try {
      step = core.step(state, in, wall_seconds(), measured);
    } catch (const std::exception& e) {  // never expected: inputs are checked first
      ++rejected_exceptions;
      event(std::string("rejected_input reason=exception what=") + e.what());
      return;
    }
    if (step.verdict != InputVerdict::kAccepted) {
      const auto count = rejected.add(step.verdict);
      if (RejectionCounter::worth_logging(count)) {
        event(std::string("rejected_input reason=") + to_string(step.verdict) +
              " count=" + std::to_string(count));
      }
      return;
    }
    ++accepted;
    last_input = now;
    if (mode != kRunning) {
      event(std::string(mode == kWaiting ? "inputs_ok" : "fault_cleared") + " running");
      mode = kRunning;
    }
    publish(safe_command(step.command, now), stamp);
  };

  ImpairedLink link(config.impairment, std::hash<std::string>{}(robot) ^ 0x5eedULL);
  CallbackListener<rendezvous_msgs::msg::BearingMeasurements> bearing_listener(
      [&](const rendezvous_msgs::msg::BearingMeasurements& m) {
        auto in = received_measurements(m);
        auto stamp = m.header().stamp();
        link.deliver([&, in = std::move(in), stamp] { on_bearings(in, stamp); });
      });
  participant->reader(FleetConfig::topic_for(config.topics.bearings, robot), bearing_ts,
                      QosProfile::kSensorData, &bearing_listener);
  std::unique_ptr<CallbackListener<nav_msgs::msg::Odometry>> odom_listener;
  if (ac.heading_source == HeadingSource::kOdometry || safety) {
    dds::TypeSupport odom_ts(new nav_msgs::msg::OdometryPubSubType());
    odom_listener = std::make_unique<CallbackListener<nav_msgs::msg::Odometry>>(
        [&](const nav_msgs::msg::Odometry& o) {
          std::lock_guard lock(mutex);
          const PoseSample pose = pose_sample(o);
          const double turn_rate = o.twist().twist().angular().z();
          const bool fresh = odom_seen && steady_seconds() - odom_time <= ac.input_timeout;
          auto v = std::isfinite(turn_rate)
                       ? admit_pose(config.boundary, odom_stream, pose, fresh, wall_seconds()).verdict
                       : InputVerdict::kNonFinite;
          if (v != InputVerdict::kAccepted) {
            const auto count = rejected.add(v);
            if (RejectionCounter::worth_logging(count)) {
              event(std::string("rejected_odometry reason=") + to_string(v) +
                    " count=" + std::to_string(count));
            }
            return;
          }
          odom_seen = true;
          odom_time = steady_seconds();
          odom_heading_rate = {pose.yaw(), turn_rate};
          odom_pose = {pose.position.x(), pose.position.y(), pose.yaw()};
        });
    participant->reader(FleetConfig::topic_for(config.topics.odom, robot), odom_ts, QosProfile::kDefault,
                        odom_listener.get());
  }
  std::unique_ptr<CallbackListener<sensor_msgs::msg::LaserScan>> scan_listener;
  if (safety) {
    dds::TypeSupport scan_ts(new sensor_msgs::msg::LaserScanPubSubType());
    scan_listener = std::make_unique<CallbackListener<sensor_msgs::msg::LaserScan>>(
        [&](const sensor_msgs::msg::LaserScan& m) {
          std::lock_guard lock(mutex);
          if (!usable(m)) {
            if (++bad_scans <= 20 || bad_scans % 100 == 0)
              event("rejected_scan reason=bad_geometry count=" + std::to_string(bad_scans));
            return;
          }
          // Moved into the odometry frame at the pose where the robot saw it.
          held_scan = safety->obstacles(from_message(m), odom_pose);
          scan_time = steady_seconds();
        });
    participant->reader(FleetConfig::topic_for(config.topics.scan, robot), scan_ts,
                        QosProfile::kSensorData, scan_listener.get());
    event("safety filter=cbf margin=" + log_number(config.safety.margin) + " alpha=" +
          log_number(config.safety.alpha) + " body_radius=" + log_number(config.safety.body_radius) +
          " scan=" + FleetConfig::topic_for(config.topics.scan, robot));
  }
  event("start domain=" + std::to_string(participant->domain_id()) + " neighbours=" +
        std::to_string(core.neighbour_names().size()) + " a_ij=" + log_number(config.weight) +
        " k_c=" + log_number(ac.gains.k_c) + " gamma=" + log_number(ac.gains.gamma));

  // The watchdog thread's status message. Filled under `mutex`, written to DDS and to
  // the theta_hat file after it is released, so that a bearing callback never waits
  // behind that I/O (it is on the pose -> cmd_vel path).
  rendezvous_msgs::msg::AgentStatus status;
  status.robot(robot);
  auto fill_status = [&](const std::string& detail, double age) {
    status.header().stamp(now_stamp());
    status.state(mode);
    const std::string reasons = rejected.summary();
    status.detail(reasons.empty() ? detail : detail + "; rejected " + reasons);
    status.theta_hat({state.theta_hat[0], state.theta_hat[1]});
    status.rejected_messages(rejected.total() + rejected_exceptions + undecodable->load());
    status.input_age(age);
    status.safety_filter(safety.has_value());
    status.safety_interventions(safety_interventions);
    status.safety_infeasible(safety_infeasible);
    status.safety_min_barrier(safety_min_barrier);
  };
  auto publish_status = [&](const std::string& detail, double age) {
    fill_status(detail, age);
    status_writer->write(&status);
  };

  const double period = 1.0 / ac.watchdog_rate_hz;
  double next = steady_seconds();
  double next_status = next, next_persist = next;
  std::uint64_t undecodable_reported = 0;
  while (!stop_requested() && (options.duration <= 0.0 || steady_seconds() - t0 < options.duration)) {
    next += period;
    sleep_unless_stopped(next - steady_seconds());
    if (stop_requested()) break;
    bool send_status = false, persist = false;
    Eigen::Vector2d theta_to_save = Eigen::Vector2d::Zero();
    {
      std::lock_guard lock(mutex);
      const double now = steady_seconds();
      const double age = now - last_input;
      if (age > ac.input_timeout) {
        if (mode == kRunning) {
          event("fault input_timeout age=" + log_number(age) + " -> zero velocity");
          mode = kFaultInputTimeout;
          publish_status("input_timeout", age);
        }
        AgentCore::stop(state);
        publish(Eigen::Vector2d::Zero(), now_stamp());  // safety: zero at the fixed watchdog rate
      }
      if (const auto u = undecodable->load(); u != undecodable_reported) {
        event("rejected_input reason=undecodable_payload count=" + std::to_string(u));
        undecodable_reported = u;
      }
      if (now >= next_status) {
        fill_status(mode == kRunning ? "ok"
                                     : (mode == kWaiting ? "waiting_for_inputs" : "input_timeout"),
                    std::min(age, 1e9));
        send_status = true;
        next_status = now + 0.2;
      }
      if (ac.persist_theta_hat && now >= next_persist) {
        theta_to_save = state.theta_hat;
        persist = true;
        next_persist = now + 0.5;
      }
    }
    if (send_status) status_writer->write(&status);
    if (persist) save_theta_hat(state_path, robot, theta_to_save);
  }
  {
    std::lock_guard lock(mutex);
    mode = kShutdown;
    AgentCore::stop(state);
    for (int k = 0; k < 3; ++k) publish(Eigen::Vector2d::Zero(), now_stamp());
    publish_status(stop_requested() ? "shutdown_signal" : "shutdown_duration", 0.0);
    if (ac.persist_theta_hat) save_theta_hat(state_path, robot, state.theta_hat);
  }
  cmd_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500000000));
  event("end reason=" +
        std::string(stop_requested() ? "signal=" + std::to_string(stop_signal()) : "duration") +
        " accepted=" + std::to_string(accepted) +
        " rejected=" + std::to_string(rejected.total() + rejected_exceptions + undecodable->load()) +
        (rejected.total() > 0 ? " {" + rejected.summary() + "}" : std::string()) +
        " theta_hat=" + log_number(state.theta_hat[0]) + "," + log_number(state.theta_hat[1]) +
        (safety ? " safety_interventions=" + std::to_string(safety_interventions) +
                      " safety_infeasible=" + std::to_string(safety_infeasible) +
                      " safety_no_scan=" + std::to_string(safety_no_scan) +
                      " safety_max_correction=" + log_number(safety_max_correction)
                : std::string()));
  participant.reset();
  log.close();
  return 0;
}

}  // namespace rendezvous::deploy
