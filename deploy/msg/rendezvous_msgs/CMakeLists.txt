# ROS 2 package (colcon build in a ROS 2 workspace); not part of the project build.
cmake_minimum_required(VERSION 3.8)
project(rendezvous_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/NeighbourBearing.msg" "msg/BearingMeasurements.msg" "msg/RendezvousStatus.msg"
  "msg/AgentStatus.msg" "msg/RelocateRobot.msg"
  DEPENDENCIES std_msgs)
ament_package()
