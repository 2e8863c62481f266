// CDR encoding of geometry_msgs/Twist and PoseStamped against byte vectors
// written out by hand from the specifications: OMG CDR, little endian
// (encapsulation 00 01 00 00, the RTPS CDR_LE identifier plus two option bytes),
// natural alignment counted from the first byte after the 4-byte header, ROS 2
// field order from geometry_msgs/msg/*.msg and std_msgs/msg/Header.msg.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/laser_scan_msg.hpp"
#include "ros2_stdPubSubTypes.h"

namespace rd = rendezvous::deploy;
using Bytes = std::vector<std::uint8_t>;

namespace {
template <typename PubSub, typename T>
Bytes encode(T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  std::memset(payload.data, 0, payload.max_size);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}
// IEEE 754 binary64, least significant byte first.
void f64(Bytes& b, std::uint64_t bits) {
  for (int k = 0; k < 8; ++k) b.push_back(static_cast<std::uint8_t>(bits >> (8 * k)));
}
}  // namespace

TEST(CdrEncoding, TwistMatchesHandWrittenBytes) {
  geometry_msgs::msg::Twist t;
  t.linear().x(0.5);    // 0x3FE0000000000000
  t.angular().z(1.25);  // 0x3FF4000000000000
  Bytes expected{0x00, 0x01, 0x00, 0x00};
  f64(expected, 0x3FE0000000000000ULL);  // linear.x at offset 0 (after the header)
  f64(expected, 0);                      // linear.y
  f64(expected, 0);                      // linear.z
  f64(expected, 0);                      // angular.x
  f64(expected, 0);                      // angular.y
  f64(expected, 0x3FF4000000000000ULL);  // angular.z
  EXPECT_EQ(encode<geometry_msgs::msg::TwistPubSubType>(t), expected);
  EXPECT_EQ(expected.size(), 4u + 48u);
}

TEST(CdrEncoding, PoseStampedMatchesHandWrittenBytesWithAlignmentFromAfterHeader) {
  geometry_msgs::msg::PoseStamped p;
  p.header().stamp().sec(7);
  p.header().stamp().nanosec(500);
  p.header().frame_id("world");
  p.pose().position().x(1.0);  // 0x3FF0000000000000
  p.pose().position().y(2.0);  // 0x4000000000000000
  p.pose().orientation().w(1.0);
  Bytes expected{0x00, 0x01, 0x00, 0x00};
  expected.insert(expected.end(), {0x07, 0x00, 0x00, 0x00});         // stamp.sec  int32  @0
  expected.insert(expected.end(), {0xF4, 0x01, 0x00, 0x00});         // stamp.nanosec uint32 @4
  expected.insert(expected.end(), {0x06, 0x00, 0x00, 0x00});         // frame_id length incl. NUL @8
  expected.insert(expected.end(), {'w', 'o', 'r', 'l', 'd', 0x00});  // @12..17
  expected.insert(expected.end(), {0, 0, 0, 0, 0, 0});               // pad 18 -> 24 (8-byte alignment)
  f64(expected, 0x3FF0000000000000ULL);                              // position.x @24
  f64(expected, 0x4000000000000000ULL);                              // position.y
  f64(expected, 0);                                                  // position.z
  f64(expected, 0);                                                  // orientation.x
  f64(expected, 0);                                                  // orientation.y
  f64(expected, 0);                                                  // orientation.z
  f64(expected, 0x3FF0000000000000ULL);                              // orientation.w
  EXPECT_EQ(encode<geometry_msgs::msg::PoseStampedPubSubType>(p), expected);
  EXPECT_EQ(expected.size(), 4u + 24u + 56u);
}

TEST(CdrEncoding, LaserScanMatchesHandWrittenBytes) {
  // sensor_msgs/LaserScan from rendezvous::LaserScan (deploy/src/laser_scan_msg.cpp):
  // float32 fields, then the ranges and the (empty) intensities as sequences.
  rendezvous::LaserScan scan;
  scan.angle_min = 0.0f;
  scan.angle_max = 1.5f;        // 0x3FC00000
  scan.angle_increment = 0.5f;  // 0x3F000000
  scan.time_increment = 0.0f;
  scan.scan_time = 0.25f;                                        // 0x3E800000
  scan.range_min = 0.125f;                                       // 0x3E000000
  scan.range_max = 4.0f;                                         // 0x40800000
  scan.ranges = {2.0f, std::numeric_limits<float>::infinity()};  // 0x40000000, 0x7F800000
  builtin_interfaces::msg::Time stamp;
  stamp.sec(1);
  stamp.nanosec(2);
  sensor_msgs::msg::LaserScan m = rd::to_message(scan, stamp, "a/base_scan");
  Bytes expected{0x00, 0x01, 0x00, 0x00};
  expected.insert(expected.end(), {0x01, 0x00, 0x00, 0x00});  // stamp.sec @0
  expected.insert(expected.end(), {0x02, 0x00, 0x00, 0x00});  // stamp.nanosec @4
  expected.insert(expected.end(), {0x0C, 0x00, 0x00, 0x00});  // frame_id length incl. NUL @8
  expected.insert(expected.end(),
                  {'a', '/', 'b', 'a', 's', 'e', '_', 's', 'c', 'a', 'n', 0x00});  // @12..23
  for (std::uint32_t bits : {0x00000000u, 0x3FC00000u, 0x3F000000u, 0x00000000u, 0x3E800000u,
                             0x3E000000u, 0x40800000u, 2u, 0x40000000u, 0x7F800000u, 0u}) {
    for (int k = 0; k < 4; ++k) expected.push_back(static_cast<std::uint8_t>(bits >> (8 * k)));
  }  // angle_min @24 .. range_max @48, ranges length @52 and its two floats, intensities length @64
  sensor_msgs::msg::LaserScanPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  EXPECT_EQ(Bytes(payload.data, payload.data + payload.length), expected);
  EXPECT_STREQ(type.getName(), "sensor_msgs::msg::dds_::LaserScan_");
  // And back, field for field.
  const rendezvous::LaserScan back = rd::from_message(m);
  EXPECT_EQ(back.ranges, scan.ranges);
  EXPECT_EQ(back.angle_increment, scan.angle_increment);
  EXPECT_EQ(back.range_max, scan.range_max);
  EXPECT_TRUE(rd::usable(m));
  m.angle_increment(0.0f);
  EXPECT_FALSE(rd::usable(m));
}

TEST(CdrEncoding, TypeNamesAreRos2Names) {
  EXPECT_STREQ(geometry_msgs::msg::TwistPubSubType().getName(), "geometry_msgs::msg::dds_::Twist_");
  EXPECT_STREQ(geometry_msgs::msg::PoseStampedPubSubType().getName(),
               "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(nav_msgs::msg::OdometryPubSubType().getName(), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(rd::dds_topic_name("/tb3_0/cmd_vel"), "rt/tb3_0/cmd_vel");
}

TEST(CdrEncoding, TruncatedPayloadIsCountedNotDecoded) {
  geometry_msgs::msg::PoseStamped p;
  p.header().frame_id("world");
  rd::CountingType<geometry_msgs::msg::PoseStampedPubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&p, &payload));
  payload.length = 30;  // cut inside pose.position
  geometry_msgs::msg::PoseStamped out;
  EXPECT_FALSE(type.deserialize(&payload, &out));
  EXPECT_EQ(type.rejected_->load(), 1u);
}
