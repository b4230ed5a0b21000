// SocketCAN (CAN_RAW) implementation of CanSocket: non-blocking writes, no receive filter but
// error frames (bus-off, controller problems, protocol and bus errors), interface checked for
// IFF_UP on open so a down interface is retried rather than written into.
#pragma once

#include <string>

#include "irpos/can/can_socket.hpp"

namespace irpos::can {

class SocketCan final : public CanSocket {
 public:
  explicit SocketCan(std::string interface_name);
  ~SocketCan() override;
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;

  OpenStatus open(std::string& error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  WriteStatus write(const CanFrame& frame, std::string& error) override;
  ErrorFrames drainErrorFrames() override;

 private:
  std::string interface_;
  int fd_ = -1;
};

// Maps a write()'s errno to what the bridge does about it.
WriteStatus classifyWriteErrno(int err);

// True if this kernel can make a CAN_RAW socket (false: no AF_CAN; `error` says so).
bool kernelHasAfCan(std::string& error);

// A readable description of an error frame (can_id with CAN_ERR_FLAG, data[0..7]).
std::string describeErrorFrame(std::uint32_t can_id, const std::uint8_t* data);

}  // namespace irpos::can
