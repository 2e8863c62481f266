#pragma once

#include <string>

namespace rendezvous::deploy {

/// The `ros2msg` schema of a ROS 2 message type, as `ros2 bag record` writes it into
/// an MCAP file: the type's .msg definition, then every type it depends on, once
/// each, after a line of 80 '=' and "MSG: <package>/<Name>". `type` is
/// "<package>/msg/<Name>", e.g. "geometry_msgs/msg/PoseStamped". The definitions are
/// deploy/msg/**.msg, embedded at build time. Throws InvalidArgument for a type
/// without a definition.
std::string ros2msg_schema(const std::string& type);

}  // namespace rendezvous::deploy
