// The bytes on the wire: plain little-endian CDR (XCDR1) in the field order and alignment ROS 2
// uses for geometry_msgs/PoseStamped, so any ROS 2 rmw decodes them.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cstring>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "irpos/dds/convert.hpp"

namespace irpos::dds {
namespace {

template <class T>
T at(const eprosima::fastrtps::rtps::SerializedPayload_t& p, std::size_t body_offset) {
  T v;
  std::memcpy(&v, p.data + 4 + body_offset, sizeof v);  // +4: encapsulation header
  return v;
}

TEST(Wire, PoseStampedIsPlainCdrInRosFieldOrder) {
  vision::Fix f;
  f.position_m = {1, 2, 3};
  f.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);  // w, x, y, z
  geometry_msgs::msg::PoseStamped m = toPoseStamped(f, "world", toTime(7'000'000'008));

  geometry_msgs::msg::PoseStampedPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&m, &payload));
  // Encapsulation: CDR_LE (0x0001), options 0: XCDR1, what Cyclone and every ROS 2 rmw read.
  ASSERT_GE(payload.length, 4u);
  EXPECT_EQ(payload.data[0], 0x00);
  EXPECT_EQ(payload.data[1], 0x01);
  // header.stamp.sec, .nanosec, frame_id (length with NUL, chars), pad to 8, 7 doubles.
  ASSERT_EQ(payload.length, 4u + 80u);
  EXPECT_EQ(at<std::int32_t>(payload, 0), 7);
  EXPECT_EQ(at<std::uint32_t>(payload, 4), 8u);
  EXPECT_EQ(at<std::uint32_t>(payload, 8), 6u);
  EXPECT_EQ(std::memcmp(payload.data + 4 + 12, "world", 6), 0);
  const double expected[7] = {1, 2, 3, 0.5, -0.5, 0.5, 0.5};  // x y z, qx qy qz qw
  for (int i = 0; i < 7; ++i) EXPECT_EQ(at<double>(payload, 24 + 8 * i), expected[i]) << i;

  geometry_msgs::msg::PoseStamped back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back, m);
}

}  // namespace
}  // namespace irpos::dds
