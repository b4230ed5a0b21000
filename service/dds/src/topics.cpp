#include "irpos/dds/topics.hpp"

#include <stdexcept>

#include "irpos/common/ros_name.hpp"

namespace irpos::dds {

bool isValidNamePart(std::string_view name) {
  return common::isValidRosName(name);
}

TopicNames topicNames(std::string_view ns, std::string_view vehicle) {
  if (!isValidNamePart(ns)) {
    throw std::invalid_argument(common::rosNameError("DDS namespace", ns));
  }
  if (!vehicle.empty() && !isValidNamePart(vehicle)) {
    throw std::invalid_argument(common::rosNameError("vehicle name", vehicle));
  }
  std::string prefix = "rt/";
  if (!vehicle.empty()) prefix.append(vehicle).append("/");
  prefix.append(ns).append("/");
  return {prefix + "fix",    prefix + "pose",       prefix + "pose_cov",
          prefix + "status", prefix + "can_status", prefix + "imu",
          prefix + "body",   prefix + "odom",       prefix + "site"};
}

std::string px4VisualOdometryTopic(std::string_view px4_ns) {
  if (!px4_ns.empty() && !isValidNamePart(px4_ns)) {
    throw std::invalid_argument(common::rosNameError("PX4 namespace", px4_ns));
  }
  std::string topic = "rt/";
  if (!px4_ns.empty()) topic.append(px4_ns).append("/");
  return topic + "fmu/in/vehicle_visual_odometry";
}

std::string ddsTopicOf(std::string_view ros_topic, std::string_view what) {
  if (ros_topic.empty() || ros_topic.front() != '/' || !isValidNamePart(ros_topic.substr(1))) {
    throw std::invalid_argument(common::rosNameError(std::string(what), ros_topic) +
                                " (an absolute ROS 2 topic name, e.g. /mavros/imu/data)");
  }
  return "rt" + std::string(ros_topic);
}

}  // namespace irpos::dds
