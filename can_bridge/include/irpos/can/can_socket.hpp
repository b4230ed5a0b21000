// The CAN channel as the bridge sees it: open, non-blocking write, error frames. SocketCan is
// the Linux implementation (CAN_RAW); the bridge's unit tests use a fake.
#pragma once

#include <cstdint>
#include <string>

#include "irpos/can/frames.hpp"

namespace irpos::can {

// Outcome of opening the channel.
enum class OpenStatus {
  Ok,               // ready to write
  NoAfCan,          // the kernel has no AF_CAN (socket() gave EAFNOSUPPORT): fatal
  NoSuchInterface,  // the interface does not exist (yet): retry with backoff
  InterfaceDown,    // it exists but is not up: retry with backoff
  Failed,           // anything else (permissions, ...): retry with backoff
};

// Outcome of one write.
enum class WriteStatus {
  Ok,         // the frame is in the kernel's queue
  QueueFull,  // ENOBUFS / EAGAIN: the TX queue is full, try again a little later
  LinkDown,   // ENETDOWN, ENODEV, ENXIO: the interface went down or away; reopen
  Failed,     // anything else: the frame is lost
};

// CAN error frames seen since the last drain (CAN_RAW_ERR_FILTER).
struct ErrorFrames {
  std::uint64_t total = 0;       // error frames of any class
  std::uint64_t bus_off = 0;     // CAN_ERR_BUSOFF
  std::uint64_t controller = 0;  // CAN_ERR_CRTL: RX/TX overflow, error warning or passive
  std::string last;              // description of the last one, empty if none
};

class CanSocket {
 public:
  virtual ~CanSocket() = default;
  // (Re)opens the channel, closing any previous one. `error` gets a message naming the
  // interface and the cause when the result is not Ok.
  virtual OpenStatus open(std::string& error) = 0;
  virtual void close() = 0;
  virtual bool isOpen() const = 0;
  // Never blocks. `error` gets the message for a result other than Ok.
  virtual WriteStatus write(const CanFrame& frame, std::string& error) = 0;
  // Reads, without blocking, every error frame queued on the socket.
  virtual ErrorFrames drainErrorFrames() = 0;
};

}  // namespace irpos::can
