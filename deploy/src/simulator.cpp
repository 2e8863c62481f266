#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

#include "rendezvous/io/printable.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous/safety/lidar.hpp"
#include "rendezvous_deploy/fleet_plant.hpp"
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

int run_simulator(const FleetConfig& config, const ProcessOptions& options) {
  install_stop_handlers();
  apply_realtime(config.realtime, "sim");
  require(config.simulator.enabled, config.source,
          ": simulator.enabled is false (or no simulator section)");
  const int n = config.num_robots();
  const auto& sc = config.simulator;
  FleetPlant plant(config);
  std::mutex mutex;
  RunLog csv(config.log_dir + "/simulator.csv");
  RunLog events(config.log_dir + "/simulator.events.log");
  const double t0 = steady_seconds();
  auto event = [&](const std::string& what) {
    events.line(log_wall_time(wall_seconds()) + " t=" + log_number(steady_seconds() - t0) + " " + what);
  };
  std::string header = "wall_time,t";
  for (const auto& r : config.robots) {
    for (const char* f : {"x", "y", "phi", "v", "omega", "stopped"}) header += "," + r + "_" + f;
  }
  csv.line(header);
  event(std::string("plant ") + (plant.physics() ? plant.physics()->name() : "kinematic"));

  auto participant = std::make_unique<Participant>(participant_names::kSimulator, config.transport,
                                                   options.domain_id());
  const bool stamped = config.topics.cmd_vel_type == CmdVelType::kTwistStamped;
  dds::TypeSupport pose_ts(new geometry_msgs::msg::PoseStampedPubSubType());
  dds::TypeSupport odom_ts(new nav_msgs::msg::OdometryPubSubType());
  auto twist_type = new CountingType<geometry_msgs::msg::TwistPubSubType>();
  auto twist_stamped_type = new CountingType<geometry_msgs::msg::TwistStampedPubSubType>();
  auto undecodable_a = twist_type->rejected_;
  auto undecodable_b = twist_stamped_type->rejected_;
  dds::TypeSupport twist_ts(twist_type), twist_stamped_ts(twist_stamped_type);
  dds::TypeSupport relocate_ts(new rendezvous_msgs::msg::RelocateRobotPubSubType());

  dds::TypeSupport scan_ts(new sensor_msgs::msg::LaserScanPubSubType());
  std::vector<dds::DataWriter*> pose_writers, odom_writers, scan_writers;
  for (const auto& r : config.robots) {
    if (sc.lidar.enabled) {
      // As a Burger's LDS-01 driver: /<robot>/scan, sensor-data QoS.
      scan_writers.push_back(participant->writer(FleetConfig::topic_for(config.topics.scan, r), scan_ts,
                                                 QosProfile::kSensorData));
    }
    pose_writers.push_back(participant->writer(FleetConfig::topic_for(config.topics.mocap_pose, r),
                                               pose_ts, QosProfile::kSensorData));
    odom_writers.push_back(participant->writer(FleetConfig::topic_for(config.topics.odom, r), odom_ts,
                                               QosProfile::kDefault));
  }

  std::vector<std::optional<double>> last_cmd_stamp(n);
  std::vector<RejectionCounter> rejected_cmds(n);  // per robot and reason (sample_guard.hpp)
  RejectionCounter rejected_relocations;
  std::vector<bool> was_stopped(n, true);
  std::vector<std::unique_ptr<ImpairedLink>> links;
  for (int i = 0; i < n; ++i)
    links.push_back(std::make_unique<ImpairedLink>(config.impairment, 1000 + i));
  bool quitting = false;
  auto on_cmd = [&](int i, const Eigen::Vector2d& cmd, std::optional<double> stamp) {
    std::lock_guard lock(mutex);
    if (quitting) return;
    const SampleVerdict v =
        check_command(config.boundary, cmd, stamp, last_cmd_stamp[i], wall_seconds());
    if (v != SampleVerdict::kAccepted) {
      const auto count = rejected_cmds[i].add(v);
      if (RejectionCounter::worth_logging(count)) {
        event("rejected_cmd robot=" + config.robots[i] + " reason=" + to_string(v) +
              " count=" + std::to_string(count));
      }
      return;
    }
    if (stamp) last_cmd_stamp[i] = *stamp;
    plant.set_command(i, cmd, steady_seconds());
  };
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners;
  for (int i = 0; i < n; ++i) {
    const auto topic = FleetConfig::topic_for(config.topics.cmd_vel, config.robots[i]);
    if (stamped) {
      auto l = std::make_unique<CallbackListener<geometry_msgs::msg::TwistStamped>>(
          [&, i](const geometry_msgs::msg::TwistStamped& m) {
            const Eigen::Vector2d c = command_of(m.twist());
            const double s = stamp_seconds(m.header().stamp());
            links[i]->deliver([&, i, c, s] { on_cmd(i, c, s); });
          });
      participant->reader(topic, twist_stamped_ts, QosProfile::kDefault, l.get());
      listeners.push_back(std::move(l));
    } else {
      auto l = std::make_unique<CallbackListener<geometry_msgs::msg::Twist>>(
          [&, i](const geometry_msgs::msg::Twist& m) {
            const Eigen::Vector2d c = command_of(m);
            links[i]->deliver([&, i, c] { on_cmd(i, c, std::nullopt); });
          });
      participant->reader(topic, twist_ts, QosProfile::kDefault, l.get());
      listeners.push_back(std::move(l));
    }
  }
  CallbackListener<rendezvous_msgs::msg::RelocateRobot> relocate_listener(
      [&](const rendezvous_msgs::msg::RelocateRobot& m) {
        std::lock_guard lock(mutex);
        const Eigen::Vector3d pose(m.x(), m.y(), m.yaw());
        const SampleVerdict v = check_relocate(config.robots, m.robot(), pose);
        if (v != SampleVerdict::kAccepted) {
          const auto count = rejected_relocations.add(v);
          if (RejectionCounter::worth_logging(count)) {
            event("rejected_relocate robot=" + printable(m.robot(), 64) + " reason=" + to_string(v) +
                  " count=" + std::to_string(count));
          }
          return;
        }
        const int i = config.index_of(m.robot());
        plant.relocate(i, pose);
        event("relocate robot=" + m.robot() + " pose=" + log_number(pose[0]) + "," +
              log_number(pose[1]) + "," + log_number(pose[2]));
      });
  participant->reader(config.topics.relocate, relocate_ts, QosProfile::kDefault, &relocate_listener);
  event("start robots=" + std::to_string(n) + " domain=" + std::to_string(participant->domain_id()) +
        " rate_hz=" + log_number(sc.rate_hz) + " lag=" + log_number(sc.time_constant) +
        " command_timeout=" + log_number(sc.command_timeout) +
        " footprint_radius=" + log_number(sc.footprint_radius) +
        " scan_hz=" + log_number(sc.lidar.enabled ? sc.lidar.rate_hz : 0.0));

  const double dt = 1.0 / sc.rate_hz;
  const int mocap_every = std::max(1, static_cast<int>(std::lround(sc.rate_hz / sc.mocap_rate_hz)));
  const int odom_every = std::max(1, static_cast<int>(std::lround(sc.rate_hz / sc.odom_rate_hz)));
  const int log_every = std::max(1, static_cast<int>(std::lround(sc.rate_hz / 20.0)));
  const int scan_every = std::max(1, static_cast<int>(std::lround(sc.rate_hz / sc.lidar.rate_hz)));
  LidarModel::Parameters lidar_parameters;
  lidar_parameters.num_beams = sc.lidar.num_beams;
  lidar_parameters.range_min = sc.lidar.range_min;
  lidar_parameters.range_max = sc.lidar.range_max;
  lidar_parameters.scan_time = scan_every / sc.rate_hz;
  const LidarModel lidar(lidar_parameters);
  std::vector<Disc> others;
  // The smallest clearance between two footprints over the run, checked every step.
  double min_clearance = std::numeric_limits<double>::infinity(), min_clearance_t = 0.0;
  std::string min_clearance_pair = "none";
  geometry_msgs::msg::PoseStamped pose_msg;
  nav_msgs::msg::Odometry odom_msg;
  double next = steady_seconds();
  std::uint64_t k = 0;
  while (!stop_requested() && (options.duration <= 0.0 || steady_seconds() - t0 < options.duration)) {
    next += dt;
    const double wait = next - steady_seconds();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    ++k;
    std::lock_guard lock(mutex);
    const double now = steady_seconds();
    plant.step(dt, now);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double c =
            (plant.state(i).head<2>() - plant.state(j).head<2>()).norm() - 2.0 * sc.footprint_radius;
        if (c < min_clearance) {
          min_clearance = c;
          min_clearance_t = now - t0;
          min_clearance_pair = config.robots[i] + "," + config.robots[j];
        }
      }
    }
    const auto stamp = now_stamp();
    for (int i = 0; i < n; ++i) {
      const bool s = plant.stopped(i, now);
      if (s != was_stopped[i]) {
        event(std::string(s ? "robot_stopped" : "robot_commanded") + " robot=" + config.robots[i] +
              " command_age=" + log_number(std::min(plant.command_age(i, now), 1e9)));
        was_stopped[i] = s;
      }
      const auto& x = plant.state(i);
      geometry_msgs::msg::Point pt;
      pt.x(x[0]);
      pt.y(x[1]);
      if (k % mocap_every == 0) {
        pose_msg.header().stamp(stamp);
        pose_msg.header().frame_id("world");
        pose_msg.pose().position(pt);
        pose_msg.pose().orientation(quaternion_of_yaw(x[2]));
        pose_writers[i]->write(&pose_msg);
      }
      if (k % odom_every == 0) {
        odom_msg.header().stamp(stamp);
        odom_msg.header().frame_id("odom");
        odom_msg.child_frame_id(config.robots[i] + "/base_footprint");
        odom_msg.pose().pose().position(pt);
        odom_msg.pose().pose().orientation(quaternion_of_yaw(x[2]));
        odom_msg.twist().twist().linear().x(x[3]);
        odom_msg.twist().twist().angular().z(x[4]);
        odom_writers[i]->write(&odom_msg);
      }
    }
    if (sc.lidar.enabled && k % scan_every == 0) {
      // Each robot's LiDAR, at its centroid, sees the other robots' footprints (the
      // fleet is small: every other robot is a candidate; LidarModel culls by range).
      for (int i = 0; i < n; ++i) {
        others.clear();
        for (int j = 0; j < n; ++j) {
          if (j != i) others.push_back({plant.state(j).head<2>(), sc.footprint_radius});
        }
        const auto& x = plant.state(i);
        const LaserScan scan = lidar.scan({x[0], x[1], x[2]}, others);
        auto message = to_message(scan, stamp, config.robots[i] + "/base_scan");
        scan_writers[i]->write(&message);
      }
    }
    if (k % log_every == 0) {
      std::string row = log_wall_time(wall_seconds()) + "," + log_number(now - t0);
      for (int i = 0; i < n; ++i) {
        const auto& x = plant.state(i);
        for (int c = 0; c < 5; ++c) row += "," + log_number(x[c]);
        row += plant.stopped(i, now) ? ",1" : ",0";
      }
      csv.line(row);
    }
  }
  {
    std::lock_guard lock(mutex);
    quitting = true;
  }
  participant.reset();
  links.clear();
  std::uint64_t rej = undecodable_a->load() + undecodable_b->load();
  std::string reasons;
  for (int i = 0; i < n; ++i) {
    rej += rejected_cmds[i].total();
    if (rejected_cmds[i].total() > 0)
      reasons += " " + config.robots[i] + ":{" + rejected_cmds[i].summary() + "}";
  }
  if (rejected_relocations.total() > 0) reasons += " relocate:{" + rejected_relocations.summary() + "}";
  event("end reason=" +
        std::string(stop_requested() ? "signal=" + std::to_string(stop_signal()) : "duration") +
        " steps=" + std::to_string(k) + " rejected_cmds=" + std::to_string(rej) + reasons +
        " min_clearance=" + log_number(min_clearance) + " pair=" + min_clearance_pair +
        " at_t=" + log_number(min_clearance_t));
  csv.close();
  events.close();
  return 0;
}

}  // namespace rendezvous::deploy
