// CanBridgeStatus::summary(): what the dashboard's CAN panel shows as the bridge's state.
#include "irpos/dds/can_status_reader.hpp"

#include <gtest/gtest.h>

namespace irpos::dds {
namespace {

CanBridgeStatus status(std::string link, std::uint8_t bridge_state) {
  CanBridgeStatus s;
  s.link_state = std::move(link);
  s.bridge_state = bridge_state;
  return s;
}

TEST(CanBridgeStatus, SummaryIsTheFrameStateWhileTheLinkIsUp) {
  EXPECT_EQ(status("up", 0).summary(), "ok");
  EXPECT_EQ(status("up", 1).summary(), "invalid");
  EXPECT_EQ(status("up", 2).summary(), "stale");
  EXPECT_EQ(status("up", 200).summary(), "stale") << "an unknown state is not ok";
}

TEST(CanBridgeStatus, SummaryIsTheLinkStateOtherwise) {
  EXPECT_EQ(status("down", 0).summary(), "down");
  EXPECT_EQ(status("no_af_can", 2).summary(), "no_af_can");
}

}  // namespace
}  // namespace irpos::dds
