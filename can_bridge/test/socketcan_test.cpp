// What can be checked of SocketCan without a CAN-capable kernel: the errno mapping the bridge's
// recovery relies on, and the error frame descriptions. Real sockets: tests/system (UML).
#include "irpos/can/socketcan.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include <cerrno>

namespace irpos::can {
namespace {

TEST(SocketCan, WriteErrnoMapping) {
  EXPECT_EQ(classifyWriteErrno(ENOBUFS), WriteStatus::QueueFull);
  EXPECT_EQ(classifyWriteErrno(EAGAIN), WriteStatus::QueueFull);
  EXPECT_EQ(classifyWriteErrno(ENETDOWN), WriteStatus::LinkDown);
  EXPECT_EQ(classifyWriteErrno(ENODEV), WriteStatus::LinkDown);
  EXPECT_EQ(classifyWriteErrno(ENXIO), WriteStatus::LinkDown);
  EXPECT_EQ(classifyWriteErrno(EINVAL), WriteStatus::Failed);
}

TEST(SocketCan, ErrorFrameDescriptions) {
  std::uint8_t data[8] = {};
  EXPECT_EQ(describeErrorFrame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, data), "bus-off");
  data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  EXPECT_EQ(describeErrorFrame(CAN_ERR_FLAG | CAN_ERR_CRTL, data), "controller error passive");
  data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  EXPECT_EQ(describeErrorFrame(CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_ACK, data),
            "controller buffer overflow, no ACK on transmission");
  EXPECT_EQ(describeErrorFrame(CAN_ERR_FLAG, data), "unclassified error frame");
}

// On a kernel without AF_CAN (this CI host) opening must say so, not "no such interface".
TEST(SocketCan, OpenNamesTheMissingPiece) {
  std::string af_error;
  const bool has_af_can = kernelHasAfCan(af_error);
  SocketCan s("irposnone0");
  std::string error;
  const OpenStatus st = s.open(error);
  if (has_af_can) {
    EXPECT_EQ(st, OpenStatus::NoSuchInterface) << error;
    EXPECT_NE(error.find("'irposnone0' does not exist"), std::string::npos) << error;
  } else {
    EXPECT_EQ(st, OpenStatus::NoAfCan) << error;
    EXPECT_NE(error.find("no AF_CAN"), std::string::npos) << error;
    EXPECT_NE(af_error.find("no AF_CAN"), std::string::npos) << af_error;
  }
  EXPECT_FALSE(s.isOpen());
  EXPECT_EQ(s.write(CanFrame{}, error), WriteStatus::LinkDown);
}

}  // namespace
}  // namespace irpos::can
