// Every DDS message type a fleet process accepts (deploy/idl), decoded from the same
// arbitrary bytes through Fast DDS's CDR deserialisation (the generated type
// supports, as a DataReader runs them), then through what the receiving process does
// next (deploy/include/rendezvous_deploy/wire.hpp and sample_guard.hpp, and the
// cores). Properties: a decoded sample encodes back to bytes that decode to the same
// bytes again; a sample the boundary checks accept leaves the bearing service's
// track, the agent's command and the plant's state finite, and the agent's command
// within the robot's limits; a scan the agent accepts gives a safety-filtered command
// that is finite and within the limits, and the desired command itself when the scan
// shows nothing.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "dds_codec.hpp"
#include "fuzz_check.hpp"
#include "rendezvous_deploy/agent_core.hpp"
#include "rendezvous_deploy/bearing_service_core.hpp"
#include "rendezvous_deploy/config.hpp"
#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/fleet_plant.hpp"
#include "rendezvous_deploy/laser_scan_msg.hpp"
#include "rendezvous_deploy/sample_guard.hpp"
#include "rendezvous_deploy/wire.hpp"
#include "rendezvous/safety/safety_filter.hpp"
#include "rendezvous_msgsPubSubTypes.h"
#include "ros2_stdPubSubTypes.h"

namespace rd = rendezvous::deploy;
namespace fz = rendezvous::fuzz;

namespace {
// The receiver's clock: the seeds are stamped 1000 s (fuzz/dds_seeds.cpp).
constexpr double kWallNow = 1000.0;
std::unique_ptr<rd::FleetConfig> config;
std::unique_ptr<rd::AgentCore> agent;
std::unique_ptr<rendezvous::SafetyFilter> safety;

template <typename PubSub, typename T>
std::optional<T> decode_and_round_trip(const std::uint8_t* data, std::size_t size, const char* type) {
  auto sample = fz::decode<PubSub, T>(data, size);
  if (!sample) return sample;
  const auto bytes = fz::encode<PubSub, T>(*sample);
  fz::check(!bytes.empty(), std::string(type) + ": a decoded sample does not encode");
  const auto again = fz::decode<PubSub, T>(bytes.data(), bytes.size());
  fz::check(again.has_value(), std::string(type) + ": an encoded sample does not decode");
  fz::check(fz::encode<PubSub, T>(*again) == bytes,
            std::string(type) + ": encode(decode(encode(x))) != encode(x)");
  return sample;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  config = std::make_unique<rd::FleetConfig>(
      rd::load_fleet_config(RENDEZVOUS_SOURCE_DIR "/deploy/config/experiment2.yaml"));
  agent = std::make_unique<rd::AgentCore>(*config, config->robots[0]);
  safety = std::make_unique<rendezvous::SafetyFilter>(rd::safety_filter_parameters(*config));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace geometry_msgs::msg;
  const rd::BoundaryLimits& limits = config->boundary;

  // The bearing service: motion-capture poses.
  if (auto m = decode_and_round_trip<PoseStampedPubSubType, PoseStamped>(data, size, "PoseStamped")) {
    rd::BearingServiceCore service(*config);
    const rd::PoseSample pose = rd::pose_sample(*m);
    const auto v = service.on_pose(0, pose, 10.0, kWallNow);
    rd::PoseStream stream;
    fz::check(v == rd::admit_pose(limits, stream, pose, false, kWallNow).verdict,
              "the service and admit_pose disagree");
    if (v == rd::SampleVerdict::kAccepted) {
      fz::check(service.head_point(0).allFinite(), "an accepted pose left a non-finite track");
      const auto ms = service.measurement(0, 10.0);
      fz::check(std::isfinite(ms.heading) && std::isfinite(ms.turn_rate),
                "non-finite heading from an accepted pose");
      // The same pose again, then one step later 1 km away: a duplicate and a jump.
      fz::check(service.on_pose(0, pose, 10.01, kWallNow) == rd::SampleVerdict::kDuplicate,
                "a duplicate was taken");
      rd::PoseSample far = pose;
      far.stamp += 0.01;
      far.position[0] += 1000.0;
      if (far.position[0] - pose.position[0] > 999.0 && far.stamp - kWallNow <= limits.max_future)
        fz::check(service.on_pose(0, far, 10.01, kWallNow) == rd::SampleVerdict::kImpossibleJump,
                  "a jump was taken");
    }
  }
  // An agent: its bearing message, and odometry (heading source kOdometry).
  if (auto m = decode_and_round_trip<rendezvous_msgs::msg::BearingMeasurementsPubSubType,
                                     rendezvous_msgs::msg::BearingMeasurements>(data, size,
                                                                                "BearingMeasurements")) {
    const rd::ReceivedMeasurements in = rd::received_measurements(*m);
    auto state = agent->initial_state();
    // Twice: the first accepted sample only sets the stamp, the second (10 ms later) runs the law.
    for (int k = 0; k < 2; ++k) {
      auto msg = in;
      msg.stamp += 0.01 * k;
      const auto step = agent->step(state, msg, kWallNow);
      if (step.verdict != rd::InputVerdict::kAccepted) break;
      fz::check(step.command.allFinite() && state.theta_hat.allFinite(),
                "an accepted bearing message gave a non-finite command");
      fz::check(std::abs(step.command[0]) <= config->agent.limits.max_linear + 1e-12 &&
                    std::abs(step.command[1]) <= config->agent.limits.max_angular + 1e-12,
                "a command beyond the robot's limits");
    }
  }
  if (auto m = decode_and_round_trip<nav_msgs::msg::OdometryPubSubType, nav_msgs::msg::Odometry>(
          data, size, "Odometry")) {
    const rd::PoseSample pose = rd::pose_sample(*m);
    rd::PoseStream stream;
    if (rd::admit_pose(limits, stream, pose, false, kWallNow).verdict == rd::SampleVerdict::kAccepted)
      fz::check(std::isfinite(pose.yaw()), "an accepted odometry pose has a non-finite yaw");
  }
  // An agent with `safety: {filter: cbf}` (deploy/src/agent.cpp): its LiDAR scan, kept
  // when `usable`, filters the law's command. Here the robot has moved 2 cm since the
  // scan and wants full speed ahead while turning.
  if (auto m = decode_and_round_trip<sensor_msgs::msg::LaserScanPubSubType, sensor_msgs::msg::LaserScan>(
          data, size, "LaserScan")) {
    if (rd::usable(*m)) {
      const rendezvous::LaserScan scan = rd::from_message(*m);
      const auto& box = safety->parameters().limits;
      const Eigen::Vector2d desired(box.max_linear, 0.5 * box.max_angular);
      const auto r = safety->filter(scan, rendezvous::Pose2d{0.0, 0.0, 0.0},
                                    rendezvous::Pose2d{0.02, 0.0, 0.01}, desired);
      fz::check(r.command.allFinite() && box.contains(r.command, 1e-12),
                "an accepted scan gave a filtered command that is non-finite or beyond the limits");
      if (rendezvous::scan_points(scan).empty())
        fz::check(!r.report.intervened && r.command == desired,
                  "a scan that shows nothing changed the command");
    }
  }
  // The fleet simulator: cmd_vel (Twist or TwistStamped) and relocations.
  rd::FleetPlant plant(*config);
  auto drive = [&](const Eigen::Vector2d& cmd) {
    plant.set_command(0, cmd, 0.0);
    plant.step(0.005, 0.0);
    fz::check(plant.state(0).allFinite(), "an accepted command made the plant's state non-finite");
  };
  if (auto m = decode_and_round_trip<TwistPubSubType, Twist>(data, size, "Twist")) {
    const Eigen::Vector2d cmd = rd::command_of(*m);
    if (rd::check_command(limits, cmd, std::nullopt, std::nullopt, kWallNow) ==
        rd::SampleVerdict::kAccepted)
      drive(cmd);
  }
  if (auto m = decode_and_round_trip<TwistStampedPubSubType, TwistStamped>(data, size, "TwistStamped")) {
    const Eigen::Vector2d cmd = rd::command_of(m->twist());
    const double stamp = rd::stamp_seconds(m->header().stamp());
    if (rd::check_command(limits, cmd, stamp, std::nullopt, kWallNow) == rd::SampleVerdict::kAccepted)
      drive(cmd);
  }
  if (auto m = decode_and_round_trip<rendezvous_msgs::msg::RelocateRobotPubSubType,
                                     rendezvous_msgs::msg::RelocateRobot>(data, size, "RelocateRobot")) {
    const Eigen::Vector3d pose(m->x(), m->y(), m->yaw());
    if (rd::check_relocate(config->robots, m->robot(), pose) == rd::SampleVerdict::kAccepted) {
      const int i = config->index_of(m->robot());
      fz::check(i >= 0, "an accepted relocation names no robot");
      plant.relocate(i, pose);
      fz::check(plant.state(i).allFinite(), "an accepted relocation made the plant's state non-finite");
    }
  }
  // Read by the recorder and the live view (deploy/src/recorder.cpp): decoded only.
  decode_and_round_trip<rendezvous_msgs::msg::AgentStatusPubSubType, rendezvous_msgs::msg::AgentStatus>(
      data, size, "AgentStatus");
  decode_and_round_trip<rendezvous_msgs::msg::RendezvousStatusPubSubType,
                        rendezvous_msgs::msg::RendezvousStatus>(data, size, "RendezvousStatus");
  return 0;
}
