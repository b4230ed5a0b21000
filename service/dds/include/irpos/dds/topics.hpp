// DDS topic and type names as ROS 2 sees them. A ROS 2 topic /<ns>/<name> is the DDS topic
// "rt/<ns>/<name>" (the rmw's "rt/" mangling); its type "pkg::msg::dds_::Type_" (-typeros2).
#pragma once

#include <string>
#include <string_view>

namespace irpos::dds {

// The topics of one irpos instance (the service's, the CAN bridge's health and the vehicle's IMU
// the service may read).
struct TopicNames {
  std::string fix;         // irpos_msgs/Fix: every frame
  std::string pose;        // geometry_msgs/PoseStamped: valid fixes
  std::string pose_cov;    // geometry_msgs/PoseWithCovarianceStamped: valid fixes
  std::string status;      // irpos_msgs/Status: periodic health
  std::string can_status;  // irpos_msgs/CanStatus: irpos-can-bridge's health, 1 Hz
  std::string imu;         // sensor_msgs/Imu: the vehicle's attitude, read (attitude.topic "")
  std::string body;        // irpos_msgs/BodyState: the vehicle body, every frame
  std::string odom;        // nav_msgs/Odometry: the vehicle body, valid fixes
  std::string site;        // irpos_msgs/SiteMap: the LED sets, once per run, latched
};

// Topic names "rt/[<vehicle>/]<ns>/{fix,pose,pose_cov,status,can_status,imu,body,odom,site}". `ns`
// and `vehicle` are ROS names (irpos/common/ros_name.hpp: tokens of [A-Za-z0-9_] not starting with
// a digit, joined by '/'). `vehicle` may be empty (no vehicle prefix). Throws
// std::invalid_argument.
TopicNames topicNames(std::string_view ns = "irpos", std::string_view vehicle = "");

// ROS 2's /tf (tf2_msgs/TFMessage), shared by every node of the domain.
inline constexpr std::string_view kTfTopic = "rt/tf";
// PX4's external vision input over uXRCE-DDS: "rt/[<px4_ns>/]fmu/in/vehicle_visual_odometry"
// (px4_ns: PX4's multi-vehicle namespace, e.g. px4_1; empty for none). Throws
// std::invalid_argument unless px4_ns is empty or a ROS name.
std::string px4VisualOdometryTopic(std::string_view px4_ns);

// The DDS topic of an absolute ROS 2 topic name: "/mavros/imu/data" -> "rt/mavros/imu/data".
// Throws std::invalid_argument naming `what` unless `ros_topic` is '/' + a ROS name.
std::string ddsTopicOf(std::string_view ros_topic, std::string_view what = "topic");

// common::isValidRosName, here for the topic names' users.
bool isValidNamePart(std::string_view name);

// DDS type names, as fastddsgen -typeros2 registers them (and as ROS 2 rmws expect).
inline constexpr std::string_view kFixTypeName = "irpos_msgs::msg::dds_::Fix_";
inline constexpr std::string_view kStatusTypeName = "irpos_msgs::msg::dds_::Status_";
inline constexpr std::string_view kCanStatusTypeName = "irpos_msgs::msg::dds_::CanStatus_";
inline constexpr std::string_view kPoseStampedTypeName = "geometry_msgs::msg::dds_::PoseStamped_";
inline constexpr std::string_view kPoseWithCovarianceStampedTypeName =
    "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_";
inline constexpr std::string_view kImuTypeName = "sensor_msgs::msg::dds_::Imu_";
inline constexpr std::string_view kBodyStateTypeName = "irpos_msgs::msg::dds_::BodyState_";
inline constexpr std::string_view kSiteMapTypeName = "irpos_msgs::msg::dds_::SiteMap_";
inline constexpr std::string_view kOdometryTypeName = "nav_msgs::msg::dds_::Odometry_";
inline constexpr std::string_view kTfMessageTypeName = "tf2_msgs::msg::dds_::TFMessage_";
inline constexpr std::string_view kVehicleOdometryTypeName =
    "px4_msgs::msg::dds_::VehicleOdometry_";

}  // namespace irpos::dds
