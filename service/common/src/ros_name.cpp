#include "irpos/common/ros_name.hpp"

#include "irpos/common/excerpt.hpp"

namespace irpos::common {

namespace {

bool isTokenChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

}  // namespace

bool isValidRosName(std::string_view name) {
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

std::string rosNameError(std::string_view what, std::string_view name) {
  return std::string(what) + " " + quoteValue(name) + " is not a ROS name (" +
         std::string(kRosNameRule) + ")";
}

}  // namespace irpos::common
