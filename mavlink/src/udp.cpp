#include "irpos/mavlink/udp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

namespace irpos::mavlink {
namespace {

std::optional<sockaddr_in> toAddress(const std::string& host, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) return std::nullopt;
  return a;
}

bool sameAddress(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

std::string toString(const sockaddr_in& a) {
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(a.sin_port));
}

}  // namespace

std::optional<UdpEndpoint> parseUdpEndpoint(const std::string& text, std::string& why) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos) {
    why = "expected host:port (e.g. 127.0.0.1:14540)";
    return std::nullopt;
  }
  UdpEndpoint e{text.substr(0, colon), 0};
  const std::string port = text.substr(colon + 1);
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), e.port);
  if (ec != std::errc() || end != port.data() + port.size() || e.port < 1 || e.port > 65535) {
    why = "port '" + port + "' is not in 1..65535";
    return std::nullopt;
  }
  if (!toAddress(e.host, e.port)) {
    why = "host '" + e.host + "' is not an IPv4 address";
    return std::nullopt;
  }
  return e;
}

UdpTransport::UdpTransport(UdpOptions options) : options_(std::move(options)) {
  if (options_.remote) remote_ = toAddress(options_.remote->host, options_.remote->port);
}

UdpTransport::~UdpTransport() {
  close();
}

OpenStatus UdpTransport::open(std::string& error) {
  const std::optional<sockaddr_in> local = toAddress(options_.bind_host, options_.bind_port);
  if (!local) {
    error = "udp: bind address '" + options_.bind_host + "' is not IPv4";
    return OpenStatus::Retry;
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("udp: socket: ") + std::strerror(errno);
    return OpenStatus::Retry;
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&*local), sizeof *local) != 0) {
    error = "udp: bind " + toString(*local) + ": " + std::strerror(errno);
    ::close(fd);
    return OpenStatus::Retry;
  }
  fd_ = fd;
  return OpenStatus::Ok;
}

void UdpTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

WriteStatus UdpTransport::write(std::span<const std::uint8_t> frame, std::string& error) {
  if (fd_ < 0) return WriteStatus::LinkDown;
  WriteStatus status = WriteStatus::Failed;  // nobody to send to yet
  error = "udp: no remote configured and nobody has talked to us yet";
  const auto sendTo = [&](const sockaddr_in& to) {
    if (::sendto(fd_, frame.data(), frame.size(), 0, reinterpret_cast<const sockaddr*>(&to),
                 sizeof to) == static_cast<ssize_t>(frame.size())) {
      status = WriteStatus::Ok;
      return;
    }
    const int e = errno;
    error = "udp: sendto " + toString(to) + ": " + std::strerror(e);
    if (status != WriteStatus::Ok) {
      status = (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) ? WriteStatus::QueueFull
                                                                 : WriteStatus::Failed;
    }
  };
  if (remote_) sendTo(*remote_);
  if (peer_ && !(remote_ && sameAddress(*peer_, *remote_))) sendTo(*peer_);
  return status;
}

ReadResult UdpTransport::read(std::span<std::uint8_t> buffer, std::string& error) {
  if (fd_ < 0) return {0, true};
  sockaddr_in from{};
  socklen_t from_len = sizeof from;
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), 0,
                               reinterpret_cast<sockaddr*>(&from), &from_len);
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != ECONNREFUSED) {
      error = std::string("udp: recvfrom: ") + std::strerror(errno);
    }
    return {0, false};  // a UDP socket does not go away
  }
  if (from_len == sizeof from && from.sin_family == AF_INET) peer_ = from;
  return {static_cast<std::size_t>(n), false};
}

int UdpTransport::localPort() const {
  if (fd_ < 0) return 0;
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

std::string UdpTransport::describe() const {
  std::string s = "udp " + options_.bind_host + ":" + std::to_string(options_.bind_port);
  if (options_.remote) {
    s += " -> " + options_.remote->host + ":" + std::to_string(options_.remote->port);
  }
  return s;
}

}  // namespace irpos::mavlink
