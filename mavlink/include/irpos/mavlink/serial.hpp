// MAVLink over a serial port (termios: raw 8N1, no flow control, non-blocking). An unplugged
// adapter (EIO, ENXIO, ENODEV, hang-up) is LinkDown; the link reopens the device path with
// backoff, which finds the adapter again once it is back (a udev by-id symlink keeps the path).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "irpos/mavlink/transport.hpp"

namespace irpos::mavlink {

// The termios speed constant of a baud rate, nullopt if the kernel has none.
std::optional<unsigned> baudConstant(int baud);

struct SerialOptions {
  std::string device = "/dev/ttyAMA0";  // device path
  int baud = 921600;                    // bits per second (a rate baudConstant knows)
};

class SerialTransport : public Transport {
 public:
  explicit SerialTransport(SerialOptions options) : options_(std::move(options)) {}
  ~SerialTransport() override;

  OpenStatus open(std::string& error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  WriteStatus write(std::span<const std::uint8_t> frame, std::string& error) override;
  ReadResult read(std::span<std::uint8_t> buffer, std::string& error) override;
  int pollFd() const override { return fd_; }
  std::string describe() const override;

 private:
  // Writes what is left of a frame the kernel took only in part; true once nothing is left.
  bool flushTail(std::string& error, bool& down);

  SerialOptions options_;
  int fd_ = -1;
  std::vector<std::uint8_t> tail_;  // the rest of a partly written frame, written first
};

}  // namespace irpos::mavlink
