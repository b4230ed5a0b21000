#include "irpos/dds/topics.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/PoseWithCovarianceStampedPubSubTypes.h"
#include "irpos_msgs/msg/CanStatusPubSubTypes.h"
#include "irpos_msgs/msg/FixPubSubTypes.h"
#include "irpos_msgs/msg/SiteMapPubSubTypes.h"
#include "irpos_msgs/msg/StatusPubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"

namespace irpos::dds {
namespace {

TEST(Topics, DefaultsAreRosMangled) {
  const TopicNames t = topicNames();
  EXPECT_EQ(t.fix, "rt/irpos/fix");
  EXPECT_EQ(t.pose, "rt/irpos/pose");
  EXPECT_EQ(t.pose_cov, "rt/irpos/pose_cov");
  EXPECT_EQ(t.status, "rt/irpos/status");
  EXPECT_EQ(t.can_status, "rt/irpos/can_status");
  EXPECT_EQ(t.imu, "rt/irpos/imu");
  EXPECT_EQ(t.site, "rt/irpos/site");
}

TEST(Topics, VehiclePrefixesTheNamespace) {
  const TopicNames t = topicNames("irpos", "v1");
  EXPECT_EQ(t.fix, "rt/v1/irpos/fix");
  EXPECT_EQ(t.pose, "rt/v1/irpos/pose");
  EXPECT_EQ(t.pose_cov, "rt/v1/irpos/pose_cov");
  EXPECT_EQ(t.status, "rt/v1/irpos/status");
  EXPECT_EQ(t.can_status, "rt/v1/irpos/can_status");
  EXPECT_EQ(t.imu, "rt/v1/irpos/imu");
  EXPECT_EQ(t.site, "rt/v1/irpos/site");
  EXPECT_EQ(topicNames("loc/ir", "fleet/mav_2").pose, "rt/fleet/mav_2/loc/ir/pose");
}

TEST(Topics, RejectsNonRosNames) {
  for (const char* bad : {"", "/irpos", "irpos/", "a//b", "1abc", "a-b", "a b", "ä"}) {
    EXPECT_FALSE(isValidNamePart(bad)) << bad;
    EXPECT_THROW(topicNames(bad), std::invalid_argument) << bad;
  }
  EXPECT_THROW(topicNames("irpos", "v 1"), std::invalid_argument);
  EXPECT_THROW(topicNames("irpos", "/v1"), std::invalid_argument);
  EXPECT_TRUE(isValidNamePart("_a/b2/C_3"));
}

TEST(Topics, AbsoluteRosTopicsAreMangled) {
  EXPECT_EQ(ddsTopicOf("/mavros/imu/data"), "rt/mavros/imu/data");
  EXPECT_EQ(ddsTopicOf("/imu"), "rt/imu");
  for (const char* bad : {"", "/", "mavros/imu", "/mavros//imu", "/imu/", "/1imu", "/a b"}) {
    EXPECT_THROW(ddsTopicOf(bad), std::invalid_argument) << bad;
  }
  try {
    ddsTopicOf("imu", "attitude.topic:");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("attitude.topic: 'imu'"), std::string::npos) << e.what();
  }
}

// The constants must be what the generated (-typeros2) code registers.
TEST(Topics, TypeNamesMatchGeneratedCode) {
  EXPECT_EQ(irpos_msgs::msg::FixPubSubType().getName(), kFixTypeName);
  EXPECT_EQ(irpos_msgs::msg::StatusPubSubType().getName(), kStatusTypeName);
  EXPECT_EQ(irpos_msgs::msg::CanStatusPubSubType().getName(), kCanStatusTypeName);
  EXPECT_EQ(geometry_msgs::msg::PoseStampedPubSubType().getName(), kPoseStampedTypeName);
  EXPECT_EQ(geometry_msgs::msg::PoseWithCovarianceStampedPubSubType().getName(),
            kPoseWithCovarianceStampedTypeName);
  EXPECT_EQ(sensor_msgs::msg::ImuPubSubType().getName(), kImuTypeName);
  EXPECT_EQ(irpos_msgs::msg::SiteMapPubSubType().getName(), kSiteMapTypeName);
  EXPECT_EQ(kImuTypeName, "sensor_msgs::msg::dds_::Imu_");
  EXPECT_EQ(kPoseStampedTypeName, "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(kFixTypeName, "irpos_msgs::msg::dds_::Fix_");
}

}  // namespace
}  // namespace irpos::dds
