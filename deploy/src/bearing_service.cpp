#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "rendezvous_deploy/bearing_service_core.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/processes.hpp"
#include "rendezvous_deploy/run_log.hpp"
#include "rendezvous_deploy/runtime.hpp"
#include "rendezvous_deploy/security.hpp"
#include "rendezvous_deploy/wire.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"

namespace rendezvous::deploy {

namespace dds = eprosima::fastdds::dds;

int ProcessOptions::domain_id() const { return domain ? *domain : ros_domain_id(); }

int run_bearing_service(const FleetConfig& config, const ProcessOptions& options) {
  install_stop_handlers();
  apply_realtime(config.realtime, "bearing-service");
  const int n = config.num_robots();
  RunLog csv(config.log_dir + "/bearing_service.csv");
  RunLog events(config.log_dir + "/bearing_service.events.log");
  BearingServiceCore core(config);
  std::mutex mutex;

  std::string header = "wall_time,t,rendezvous,total_distance,active_edges,stale_robots,rejected_poses";
  for (const auto& r : config.robots) header += "," + r + "_x," + r + "_y";
  csv.line(header);  // a plain CSV (pandas.read_csv): what would be a banner goes to the events log

  auto participant = std::make_unique<Participant>(participant_names::kBearingService, config.transport,
                                                   options.domain_id());
  auto pose_type = new CountingType<geometry_msgs::msg::PoseStampedPubSubType>();
  auto pose_rejected = pose_type->rejected_;
  dds::TypeSupport pose_ts(pose_type);
  dds::TypeSupport bearing_ts(new rendezvous_msgs::msg::BearingMeasurementsPubSubType());
  dds::TypeSupport status_ts(new rendezvous_msgs::msg::RendezvousStatusPubSubType());

  std::vector<dds::DataWriter*> bearing_writers;
  for (const auto& r : config.robots) {
    bearing_writers.push_back(participant->writer(FleetConfig::topic_for(config.topics.bearings, r),
                                                  bearing_ts, QosProfile::kSensorData));
  }
  auto* status_writer =
      participant->writer(config.topics.rendezvous_status, status_ts, QosProfile::kDefault);

  std::vector<RejectionCounter> rejected(n);  // per robot and reason (sample_guard.hpp)
  std::uint64_t rejected_total = 0;
  std::vector<std::uint64_t> sequence(n, 0);
  const double t0 = steady_seconds();
  auto event = [&](const std::string& what) {
    events.line(log_wall_time(wall_seconds()) + " t=" + log_number(steady_seconds() - t0) + " " + what);
  };
  event("start fleet=" + config.name + " robots=" + std::to_string(n) + " edges=" +
        std::to_string(config.graph().num_edges()) + " delta=" + log_number(config.sensing.delta) +
        " domain=" + std::to_string(participant->domain_id()));

  rendezvous_msgs::msg::BearingMeasurements out;
  auto on_pose = [&](int i, const geometry_msgs::msg::PoseStamped& msg) {
    const double now = steady_seconds();
    std::lock_guard lock(mutex);
    const PoseVerdict v = core.on_pose(i, pose_sample(msg), now, wall_seconds());
    if (v != PoseVerdict::kAccepted) {
      const auto count = rejected[i].add(v);
      ++rejected_total;
      if (RejectionCounter::worth_logging(count)) {
        event(std::string("rejected_pose robot=") + config.robots[i] + " reason=" + to_string(v) +
              " count=" + std::to_string(count));
      }
      return;
    }
    const MeasurementSet m = core.measurement(i, now);
    out.header().stamp(msg.header().stamp());
    out.header().frame_id("world");
    out.robot(config.robots[i]);
    out.sequence_number(++sequence[i]);
    out.heading(m.heading);
    out.turn_rate(m.turn_rate);
    out.pose_valid(m.pose_valid);
    out.neighbours().resize(m.neighbours.size());
    for (std::size_t k = 0; k < m.neighbours.size(); ++k) {
      auto& nb = out.neighbours()[k];
      const auto& r = m.neighbours[k];
      nb.neighbour(config.robots[r.j]);
      nb.active(r.active);
      nb.valid(r.valid);
      nb.g({r.g[0], r.g[1]});
      nb.g_dot({r.g_dot[0], r.g_dot[1]});
    }
    bearing_writers[i]->write(&out);
  };

  std::vector<std::unique_ptr<CallbackListener<geometry_msgs::msg::PoseStamped>>> listeners;
  for (int i = 0; i < n; ++i) {
    listeners.push_back(std::make_unique<CallbackListener<geometry_msgs::msg::PoseStamped>>(
        [&, i](const geometry_msgs::msg::PoseStamped& m) { on_pose(i, m); }));
    participant->reader(FleetConfig::topic_for(config.topics.mocap_pose, config.robots[i]), pose_ts,
                        QosProfile::kSensorData, listeners.back().get());
  }

  std::vector<bool> was_fresh(n, false);
  bool was_rendezvous = false;
  std::uint64_t decode_reported = 0;
  const double period = 1.0 / config.sensing.status_rate_hz;
  double next = steady_seconds();
  std::uint64_t rows = 0;
  while (!stop_requested() && (options.duration <= 0.0 || steady_seconds() - t0 < options.duration)) {
    next += period;
    sleep_unless_stopped(next - steady_seconds());
    if (stop_requested()) break;
    const double now = steady_seconds();
    FleetStatus s;
    std::string row;
    {
      std::lock_guard lock(mutex);
      s = core.status(now);
      for (int i = 0; i < n; ++i) {
        const bool f = core.fresh(i, now);
        if (f != was_fresh[i]) {
          event(std::string(f ? "pose_fresh" : "pose_stale") + " robot=" + config.robots[i]);
          was_fresh[i] = f;
        }
      }
      const auto decode = pose_rejected->load();
      if (decode != decode_reported) {
        event("rejected_pose reason=undecodable_payload count=" + std::to_string(decode));
        decode_reported = decode;
      }
      row = log_wall_time(wall_seconds()) + "," + log_number(now - t0) + "," +
            (s.rendezvous ? "1" : "0") + "," + log_number(s.total_distance) + "," +
            std::to_string(s.active_edges) + "," + std::to_string(s.stale_robots) + "," +
            std::to_string(rejected_total + decode);
      for (int i = 0; i < n; ++i) {
        const auto p = core.head_point(i);
        row += "," + log_number(p[0]) + "," + log_number(p[1]);
      }
    }
    if (s.rendezvous != was_rendezvous) {
      event(std::string(s.rendezvous ? "rendezvous_reached" : "rendezvous_lost") +
            " total_distance=" + log_number(s.total_distance));
      was_rendezvous = s.rendezvous;
    }
    csv.line(row);
    ++rows;
    rendezvous_msgs::msg::RendezvousStatus st;
    st.header().stamp(now_stamp());
    st.header().frame_id("world");
    st.rendezvous(s.rendezvous);
    st.total_distance(s.total_distance);
    st.active_edges(static_cast<uint32_t>(s.active_edges));
    st.stale_robots(static_cast<uint32_t>(s.stale_robots));
    st.delta(config.sensing.delta);
    status_writer->write(&st);
  }
  participant.reset();  // no callback runs past this point
  const std::string reason = stop_requested() ? "signal=" + std::to_string(stop_signal()) : "duration";
  {
    std::lock_guard lock(mutex);
    std::string summary = "end reason=" + reason + " rows=" + std::to_string(rows) +
                          " rejected_poses=" + std::to_string(rejected_total + pose_rejected->load());
    for (int i = 0; i < n; ++i) {
      if (rejected[i].total() > 0)
        summary += " " + config.robots[i] + ":{" + rejected[i].summary() + "}";
    }
    event(summary);
  }
  csv.close();
  events.close();
  return 0;
}

}  // namespace rendezvous::deploy
