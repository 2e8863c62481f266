// The ros2msg schemas of the MCAP recordings (deploy/src/ros2_schemas.cpp):
// definitions with their dependencies, each once, as `ros2 bag record` writes them.
#include "rendezvous_deploy/ros2_schemas.hpp"

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous::deploy {
namespace {

const std::string kRule = "\n" + std::string(80, '=') + "\n";

TEST(Ros2Schemas, PoseStampedCarriesEveryTypeItUsesOnceInFirstUseOrder) {
  // Written out by hand from the ROS 2 definitions.
  const std::string expected =
      "std_msgs/Header header\nPose pose\n" + kRule +
      "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + kRule +
      "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n" + kRule +
      "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" + kRule +
      "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + kRule +
      "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
  EXPECT_EQ(ros2msg_schema("geometry_msgs/msg/PoseStamped"), expected);
}

TEST(Ros2Schemas, ArraysCommentsAndOtherPackagesAreFollowed) {
  const std::string s = ros2msg_schema("rendezvous_msgs/msg/BearingMeasurements");
  // NeighbourBearing[] (same package, a sequence) and std_msgs/Header (another one).
  EXPECT_NE(s.find(kRule + "MSG: rendezvous_msgs/NeighbourBearing\n"), std::string::npos);
  EXPECT_NE(s.find(kRule + "MSG: std_msgs/Header\n"), std::string::npos);
  EXPECT_NE(s.find(kRule + "MSG: builtin_interfaces/Time\n"), std::string::npos);
  EXPECT_EQ(s.find("MSG: float64"), std::string::npos);  // primitives and comments are not types
  const std::string odom = ros2msg_schema("nav_msgs/msg/Odometry");
  std::size_t vector3 = 0;
  for (auto p = odom.find("MSG: geometry_msgs/Vector3\n"); p != std::string::npos;
       p = odom.find("MSG: geometry_msgs/Vector3\n", p + 1))
    ++vector3;
  EXPECT_EQ(vector3, 1u);  // used by Twist, twice, and listed once
}

TEST(Ros2Schemas, LaserScanIsSensorMsgsDefinition) {
  // sensor_msgs/msg/LaserScan of ROS 2 without its comments, then its header types.
  const std::string expected =
      "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
      "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
      "float32[] ranges\nfloat32[] intensities\n" +
      kRule + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + kRule +
      "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
  EXPECT_EQ(ros2msg_schema("sensor_msgs/msg/LaserScan"), expected);
}

TEST(Ros2Schemas, AnUnknownTypeIsNamed) {
  try {
    ros2msg_schema("geometry_msgs/msg/Wrench");
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "ros2msg schema: no definition of 'geometry_msgs/msg/Wrench'");
  }
}

}  // namespace
}  // namespace rendezvous::deploy
