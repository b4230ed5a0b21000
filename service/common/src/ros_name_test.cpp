#include "irpos/common/ros_name.hpp"

#include <gtest/gtest.h>

namespace irpos::common {
namespace {

TEST(RosName, AcceptsSlashSeparatedTokens) {
  for (const char* good : {"irpos", "_a", "loc/ir", "_a/b2/C_3", "fleet/mav_2"}) {
    EXPECT_TRUE(isValidRosName(good)) << good;
  }
}

TEST(RosName, RejectsWhatRosRejects) {
  for (const char* bad :
       {"", "/irpos", "irpos/", "a//b", "1abc", "a/2b", "a-b", "a b", "~a", "{ns}", "ä"}) {
    EXPECT_FALSE(isValidRosName(bad)) << bad;
  }
}

TEST(RosName, ErrorNamesWhatAndRule) {
  EXPECT_EQ(rosNameError("dds.namespace", "a//b"),
            "dds.namespace 'a//b' is not a ROS name (tokens of [A-Za-z0-9_] not starting with a "
            "digit, joined by '/')");
}

}  // namespace
}  // namespace irpos::common
