#pragma once

// The DDS samples the fleet processes accept, decoded into what the boundary checks
// (sample_guard.hpp) and the cores take. One decoding per message type, used by the
// processes and by the fuzz harness of the decoders (fuzz/dds_messages.cpp).

#include <Eigen/Dense>

#include "rendezvous_deploy/agent_core.hpp"
#include "rendezvous_deploy/sample_guard.hpp"
#include "rendezvous_msgs.h"
#include "ros2_std.h"

namespace rendezvous::deploy {

/// A motion-capture pose (the bearing service's input).
PoseSample pose_sample(const geometry_msgs::msg::PoseStamped& m);
/// The pose part of odometry (an agent's heading source kOdometry).
PoseSample pose_sample(const nav_msgs::msg::Odometry& m);
/// A bearing message (an agent's input).
ReceivedMeasurements received_measurements(const rendezvous_msgs::msg::BearingMeasurements& m);
/// (linear.x, angular.z) of a velocity command (the fleet simulator's input).
Eigen::Vector2d command_of(const geometry_msgs::msg::Twist& m);

}  // namespace rendezvous::deploy
