// A CanSocket that appends every frame to a file in candump's log format (`candump -L`:
// "(seconds.micros) <interface> <id>#<data hex>"), for irpos-can-bridge --can-log: the bridge's
// system tests run on kernels without SocketCAN, and a bench can dry-run a config. Everything
// else of the bridge (DDS link, failsafe, encoder) is the same as with SocketCan.
#pragma once

#include <cstdio>
#include <string>

#include "irpos/can/can_socket.hpp"

namespace irpos::can {

class CanLogSocket final : public CanSocket {
 public:
  // `interface_name` is written on every line, as candump does.
  CanLogSocket(std::string path, std::string interface_name);
  ~CanLogSocket() override;
  CanLogSocket(const CanLogSocket&) = delete;
  CanLogSocket& operator=(const CanLogSocket&) = delete;

  OpenStatus open(std::string& error) override;  // appends; Failed names the file and errno
  void close() override;
  bool isOpen() const override { return file_ != nullptr; }
  WriteStatus write(const CanFrame& frame, std::string& error) override;  // flushed per line
  ErrorFrames drainErrorFrames() override { return {}; }

 private:
  std::string path_;
  std::string interface_name_;
  std::FILE* file_ = nullptr;
};

}  // namespace irpos::can
