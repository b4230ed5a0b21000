#include "irpos/dds/topics.hpp"

#include <stdexcept>

namespace irpos::dds {

namespace {

bool isTokenChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

}  // namespace

bool isValidNamePart(std::string_view name) {
  if (name.empty()) return false;
  bool token_start = true;
  for (const char c : name) {
    if (c == '/') {
      if (token_start) return false;  // leading or double '/'
      token_start = true;
      continue;
    }
    if (!isTokenChar(c)) return false;
    if (token_start && c >= '0' && c <= '9') return false;  // ROS: tokens do not start with a digit
    token_start = false;
  }
  return !token_start;  // no trailing '/'
}

TopicNames topicNames(std::string_view ns, std::string_view vehicle) {
  if (!isValidNamePart(ns)) {
    throw std::invalid_argument("DDS namespace '" + std::string(ns) +
                                "' is not a ROS name (tokens of [A-Za-z0-9_] joined by '/')");
  }
  if (!vehicle.empty() && !isValidNamePart(vehicle)) {
    throw std::invalid_argument("vehicle name '" + std::string(vehicle) +
                                "' is not a ROS name (tokens of [A-Za-z0-9_] joined by '/')");
  }
  std::string prefix = "rt/";
  if (!vehicle.empty()) prefix.append(vehicle).append("/");
  prefix.append(ns).append("/");
  return {prefix + "fix", prefix + "pose", prefix + "pose_cov", prefix + "status",
          prefix + "can_status"};
}

}  // namespace irpos::dds
