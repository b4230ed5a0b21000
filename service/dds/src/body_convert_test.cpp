#include "irpos/dds/body_convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "irpos/dds/convert.hpp"
#include "irpos/dds/topics.hpp"

namespace irpos::dds {
namespace {

namespace pc = px4_msgs::msg::VehicleOdometry_Constants;

// A body at (1, 2, 3) facing world +y (north in ENU), moving forward at 2 m/s.
body::BodyEstimate movingNorth() {
  body::BodyEstimate e;
  e.frame_sequence = 42;
  e.status = vision::FixStatus::Ok;
  e.pose.position_m = {1, 2, 3};
  e.pose.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  e.pose.covariance.setZero();
  e.pose.covariance.topLeftCorner<3, 3>() = Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal();
  e.pose.covariance.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * 1e6;
  e.velocity_mps = {0, 2, 0};
  e.velocity_cov = Eigen::Vector3d(0.01, 0.04, 0.09).asDiagonal();
  e.velocity_valid = true;
  e.reset_counter = 7;
  e.quality = 80;
  return e;
}

const BodyFrames kFrames{"irpos_tripod", "base_link"};

TEST(BodyConvert, BodyStateCarriesEveryField) {
  const auto m = toBodyStateMsg(movingNorth(), kFrames, toTime(2'500'000'000));
  EXPECT_EQ(m.header().frame_id(), "irpos_tripod");
  EXPECT_EQ(m.header().stamp().sec(), 2);
  EXPECT_EQ(m.header().stamp().nanosec(), 500'000'000u);
  EXPECT_EQ(m.child_frame_id(), "base_link");
  EXPECT_EQ(m.frame_sequence(), 42u);
  EXPECT_EQ(m.status(), irpos_msgs::msg::Fix_Constants::STATUS_OK);
  EXPECT_EQ(m.reset_counter(), 7);
  EXPECT_EQ(m.quality(), 80);
  EXPECT_EQ(m.pose().pose().position().y(), 2.0);
  EXPECT_NEAR(m.pose().pose().orientation().z(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(m.pose().covariance()[7], 4e-4);
  EXPECT_EQ(m.pose().covariance()[35], 1e6);
  EXPECT_EQ(m.velocity().y(), 2.0);  // world frame
  EXPECT_EQ(m.velocity_covariance()[4], 0.04);
  EXPECT_TRUE(m.velocity_valid());
}

TEST(BodyConvert, AnInvalidFrameHasQualityMinusOne) {
  body::BodyEstimate e = movingNorth();
  e.status = vision::FixStatus::NoTriplet;
  e.velocity_valid = false;
  const auto m = toBodyStateMsg(e, kFrames, toTime(1));
  EXPECT_EQ(m.status(), irpos_msgs::msg::Fix_Constants::STATUS_NO_TRIPLET);
  EXPECT_EQ(m.quality(), -1);
  EXPECT_FALSE(m.velocity_valid());
}

TEST(BodyConvert, OdometryTwistIsInTheBodyFrame) {
  const auto m = toOdometryMsg(movingNorth(), kFrames, toTime(1));
  EXPECT_EQ(m.child_frame_id(), "base_link");
  EXPECT_NEAR(m.twist().twist().linear().x(), 2.0, 1e-12);  // straight ahead
  EXPECT_NEAR(m.twist().twist().linear().y(), 0.0, 1e-12);
  const auto& c = m.twist().covariance();
  EXPECT_NEAR(c[0], 0.04, 1e-15);  // world y variance is body x's
  EXPECT_NEAR(c[7], 0.01, 1e-15);
  EXPECT_NEAR(c[14], 0.09, 1e-15);
  EXPECT_EQ(c[21], kUnknownOrientationVariance);  // angular velocity: not estimated
  EXPECT_EQ(m.twist().twist().angular().z(), 0.0);
  EXPECT_EQ(m.pose().covariance()[0], 1e-4);
}

TEST(BodyConvert, OdometryWithoutVelocityMarksTheTwistUnknown) {
  body::BodyEstimate e = movingNorth();
  e.velocity_valid = false;
  const auto m = toOdometryMsg(e, kFrames, toTime(1));
  EXPECT_EQ(m.twist().twist().linear().x(), 0.0);
  EXPECT_EQ(m.twist().covariance()[0], kUnknownOrientationVariance);
}

TEST(BodyConvert, TfIsWorldToBody) {
  const auto m = toTfMessage(movingNorth(), kFrames, toTime(3'000'000'000));
  ASSERT_EQ(m.transforms().size(), 1u);
  const auto& t = m.transforms()[0];
  EXPECT_EQ(t.header().frame_id(), "irpos_tripod");
  EXPECT_EQ(t.child_frame_id(), "base_link");
  EXPECT_EQ(t.header().stamp().sec(), 3);
  EXPECT_EQ(t.transform().translation().z(), 3.0);
  EXPECT_NEAR(t.transform().rotation().w(), std::sqrt(0.5), 1e-12);
}

TEST(BodyConvert, Px4FacingNorthIsTheIdentityInNed) {
  const auto m = toVehicleOdometryMsg(movingNorth(), Px4PoseFrame::Ned, 5'000'000, 4'990'000);
  EXPECT_EQ(m.timestamp(), 5'000'000u);
  EXPECT_EQ(m.timestamp_sample(), 4'990'000u);
  EXPECT_EQ(m.pose_frame(), pc::POSE_FRAME_NED);
  EXPECT_EQ(m.velocity_frame(), pc::VELOCITY_FRAME_NED);
  EXPECT_EQ(m.position()[0], 2.0f);  // north = ENU y
  EXPECT_EQ(m.position()[1], 1.0f);  // east = ENU x
  EXPECT_EQ(m.position()[2], -3.0f);
  EXPECT_NEAR(m.q()[0], 1.0f, 1e-6f);  // w first
  EXPECT_NEAR(m.q()[3], 0.0f, 1e-6f);
  EXPECT_NEAR(m.velocity()[0], 2.0f, 1e-6f);  // north
  EXPECT_NEAR(m.velocity()[1], 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(m.position_variance()[0], 4e-4f);
  EXPECT_FLOAT_EQ(m.position_variance()[1], 1e-4f);
  EXPECT_FLOAT_EQ(m.position_variance()[2], 9e-4f);
  EXPECT_FLOAT_EQ(m.velocity_variance()[0], 0.04f);
  EXPECT_TRUE(std::isnan(m.orientation_variance()[0]));  // unknown: the vision core has none
  EXPECT_TRUE(std::isnan(m.angular_velocity()[0]));
  EXPECT_EQ(m.reset_counter(), 7);
  EXPECT_EQ(m.quality(), 80);
}

TEST(BodyConvert, Px4FacingEastIsYawNinetyAndFrdIsTheDefaultLabel) {
  body::BodyEstimate e = movingNorth();
  e.pose.orientation = Eigen::Quaterniond::Identity();  // ENU: facing east
  const auto m = toVehicleOdometryMsg(e, Px4PoseFrame::Frd, 1, 1);
  EXPECT_EQ(m.pose_frame(), pc::POSE_FRAME_FRD);
  EXPECT_EQ(m.velocity_frame(), pc::VELOCITY_FRAME_FRD);
  EXPECT_NEAR(m.q()[0], std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(m.q()[3], std::sqrt(0.5f), 1e-6f);  // +90 deg about down: east
}

TEST(BodyConvert, Px4WithoutVelocitySendsNaN) {
  body::BodyEstimate e = movingNorth();
  e.velocity_valid = false;
  const auto m = toVehicleOdometryMsg(e, Px4PoseFrame::Frd, 1, 1);
  EXPECT_TRUE(std::isnan(m.velocity()[0]));
  EXPECT_TRUE(std::isnan(m.velocity_variance()[0]));
  EXPECT_FALSE(std::isnan(m.position()[0]));
}

TEST(BodyConvert, Px4TopicIsNamespacedLikePx4MultiVehicle) {
  EXPECT_EQ(px4VisualOdometryTopic(""), "rt/fmu/in/vehicle_visual_odometry");
  EXPECT_EQ(px4VisualOdometryTopic("px4_1"), "rt/px4_1/fmu/in/vehicle_visual_odometry");
  EXPECT_THROW(px4VisualOdometryTopic("/px4_1"), std::invalid_argument);
  EXPECT_EQ(topicNames().body, "rt/irpos/body");
  EXPECT_EQ(topicNames("irpos", "v1").odom, "rt/v1/irpos/odom");
}

}  // namespace
}  // namespace irpos::dds
