#include "irpos/can/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace irpos::can {
namespace {

std::string errnoText(int err) {
  return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")";
}

constexpr const char* kAfCanHint =
    "the kernel has no AF_CAN (SocketCAN): load the can and can-raw modules "
    "(modprobe can-raw) or use a kernel built with CONFIG_CAN and CONFIG_CAN_RAW";

}  // namespace

SocketCan::SocketCan(std::string interface_name) : interface_(std::move(interface_name)) {}

SocketCan::~SocketCan() {
  close();
}

void SocketCan::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

OpenStatus SocketCan::open(std::string& error) {
  close();
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      error = std::string("socket(AF_CAN, CAN_RAW): ") + errnoText(err) + ": " + kAfCanHint;
      return OpenStatus::NoAfCan;
    }
    error = "socket(AF_CAN, CAN_RAW): " + errnoText(err);
    return OpenStatus::Failed;
  }
  const auto fail = [&](OpenStatus status, std::string message) {
    ::close(fd);
    error = std::move(message);
    return status;
  };
  if (interface_.size() >= IFNAMSIZ) {
    return fail(OpenStatus::Failed, "CAN interface name '" + interface_ + "' is too long");
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface_.c_str(), interface_.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    if (err == ENODEV) {
      return fail(OpenStatus::NoSuchInterface,
                  "CAN interface '" + interface_ + "' does not exist (driver loaded? for a " +
                      "virtual bus: ip link add dev " + interface_ + " type vcan)");
    }
    return fail(OpenStatus::Failed, "CAN interface '" + interface_ + "': " + errnoText(err));
  }
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
    return fail(OpenStatus::InterfaceDown,
                "CAN interface '" + interface_ + "' is down (ip link set " + interface_ + " up)");
  }
  // Receive nothing but error frames: the bridge only sends.
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) < 0) {
    return fail(OpenStatus::Failed, "CAN_RAW_FILTER: " + errnoText(errno));
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL |
                                  CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF |
                                  CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    return fail(OpenStatus::Failed, "CAN_RAW_ERR_FILTER: " + errnoText(errno));
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    const int err = errno;
    if (err == ENODEV) {
      return fail(OpenStatus::NoSuchInterface, "CAN interface '" + interface_ + "' vanished");
    }
    return fail(OpenStatus::Failed,
                "bind to CAN interface '" + interface_ + "': " + errnoText(err));
  }
  fd_ = fd;
  return OpenStatus::Ok;
}

WriteStatus classifyWriteErrno(int err) {
  switch (err) {
    case ENOBUFS:
    case EAGAIN:
      return WriteStatus::QueueFull;
    case ENETDOWN:
    case ENODEV:
    case ENXIO:
    case ENETUNREACH:
      return WriteStatus::LinkDown;
    default:
      return WriteStatus::Failed;
  }
}

WriteStatus SocketCan::write(const CanFrame& frame, std::string& error) {
  if (fd_ < 0) {
    error = "CAN socket on '" + interface_ + "' is closed";
    return WriteStatus::LinkDown;
  }
  can_frame f{};
  f.can_id =
      frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  f.can_dlc = frame.len > 8 ? 8 : frame.len;
  std::memcpy(f.data, frame.data.data(), 8);
  const ssize_t n = ::write(fd_, &f, sizeof(f));
  if (n == static_cast<ssize_t>(sizeof(f))) return WriteStatus::Ok;
  if (n >= 0) {
    error = "short write to '" + interface_ + "'";
    return WriteStatus::Failed;
  }
  const int err = errno;
  error = "write to CAN interface '" + interface_ + "': " + errnoText(err);
  return classifyWriteErrno(err);
}

ErrorFrames SocketCan::drainErrorFrames() {
  ErrorFrames out;
  if (fd_ < 0) return out;
  for (;;) {
    can_frame f{};
    const ssize_t n = ::recv(fd_, &f, sizeof(f), MSG_DONTWAIT);
    if (n != static_cast<ssize_t>(sizeof(f))) break;  // EAGAIN (empty) or an error: done
    if (!(f.can_id & CAN_ERR_FLAG)) continue;         // no data frames are subscribed
    ++out.total;
    if (f.can_id & CAN_ERR_BUSOFF) ++out.bus_off;
    if (f.can_id & CAN_ERR_CRTL) ++out.controller;
    out.last = describeErrorFrame(f.can_id, f.data);
  }
  return out;
}

std::string describeErrorFrame(std::uint32_t can_id, const std::uint8_t* data) {
  std::string s;
  const auto add = [&s](const char* what) { s += (s.empty() ? "" : ", ") + std::string(what); };
  if (can_id & CAN_ERR_TX_TIMEOUT) add("TX timeout");
  if (can_id & CAN_ERR_LOSTARB) add("lost arbitration");
  if (can_id & CAN_ERR_CRTL) {
    const std::uint8_t c = data[1];
    if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW))
      add("controller buffer overflow");
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) add("controller error warning");
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) add("controller error passive");
    if (c & CAN_ERR_CRTL_ACTIVE) add("controller back to error active");
    if (!(c & 0x7Fu)) add("controller problem");
  }
  if (can_id & CAN_ERR_PROT) add("protocol violation");
  if (can_id & CAN_ERR_TRX) add("transceiver problem");
  if (can_id & CAN_ERR_ACK) add("no ACK on transmission");
  if (can_id & CAN_ERR_BUSOFF) add("bus-off");
  if (can_id & CAN_ERR_BUSERROR) add("bus error");
  if (can_id & CAN_ERR_RESTARTED) add("controller restarted");
  return s.empty() ? "unclassified error frame" : s;
}

bool kernelHasAfCan(std::string& error) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd >= 0) {
    ::close(fd);
    return true;
  }
  const int err = errno;
  if (err != EAFNOSUPPORT && err != EPROTONOSUPPORT) return true;  // open() reports the rest
  error = std::string("socket(AF_CAN, CAN_RAW): ") + errnoText(err) + ": " + kAfCanHint;
  return false;
}

}  // namespace irpos::can
