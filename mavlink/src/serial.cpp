#include "irpos/mavlink/serial.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace irpos::mavlink {
namespace {

bool isGone(int e) {
  return e == EIO || e == ENXIO || e == ENODEV || e == EBADF || e == EPIPE;
}

}  // namespace

std::optional<unsigned> baudConstant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    default:
      return std::nullopt;
  }
}

SerialTransport::~SerialTransport() {
  close();
}

OpenStatus SerialTransport::open(std::string& error) {
  const int fd = ::open(options_.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = "serial " + options_.device + ": " + std::strerror(errno);
    return OpenStatus::Retry;
  }
  termios t{};
  const std::optional<unsigned> speed = baudConstant(options_.baud);
  if (::tcgetattr(fd, &t) != 0 || !speed) {
    error = "serial " + options_.device + ": not a terminal or no such baud rate (" +
            std::strerror(errno) + ")";
    ::close(fd);
    return OpenStatus::Retry;
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, *speed);
  ::cfsetospeed(&t, *speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    error = "serial " + options_.device + ": tcsetattr: " + std::strerror(errno);
    ::close(fd);
    return OpenStatus::Retry;
  }
  ::tcflush(fd, TCIOFLUSH);  // nothing stale from before
  fd_ = fd;
  tail_.clear();
  return OpenStatus::Ok;
}

void SerialTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  tail_.clear();
}

bool SerialTransport::flushTail(std::string& error, bool& down) {
  while (!tail_.empty()) {
    const ssize_t n = ::write(fd_, tail_.data(), tail_.size());
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return false;
      error = "serial " + options_.device + ": write: " + std::strerror(errno);
      down = isGone(errno);
      return false;
    }
    tail_.erase(tail_.begin(), tail_.begin() + n);
  }
  return true;
}

WriteStatus SerialTransport::write(std::span<const std::uint8_t> frame, std::string& error) {
  if (fd_ < 0) return WriteStatus::LinkDown;
  bool down = false;
  if (!flushTail(error, down)) return down ? WriteStatus::LinkDown : WriteStatus::QueueFull;
  const ssize_t n = ::write(fd_, frame.data(), frame.size());
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return WriteStatus::QueueFull;
    error = "serial " + options_.device + ": write: " + std::strerror(errno);
    return isGone(errno) ? WriteStatus::LinkDown : WriteStatus::Failed;
  }
  // Taken in part: the rest goes first next time, so no half frame is followed by another.
  tail_.assign(frame.begin() + n, frame.end());
  return WriteStatus::Ok;
}

ReadResult SerialTransport::read(std::span<std::uint8_t> buffer, std::string& error) {
  if (fd_ < 0) return {0, true};
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n > 0) return {static_cast<std::size_t>(n), false};
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return {0, false};
  if (n == 0) {
    // With VMIN = 0, 0 is "nothing waiting" on a live tty and end of file on a hung-up one (a
    // pty whose master closed, an adapter unplugged): poll tells which.
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
      error = "serial " + options_.device + ": hung up";
      return {0, true};
    }
    return {0, false};
  }
  error = "serial " + options_.device + ": read: " + std::strerror(errno);
  return {0, isGone(errno)};
}

std::string SerialTransport::describe() const {
  return "serial " + options_.device + " " + std::to_string(options_.baud);
}

}  // namespace irpos::mavlink
