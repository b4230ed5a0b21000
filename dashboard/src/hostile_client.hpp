// Test side: what a hostile client does, with plain sockets (no io_context per connection, so
// a test can hold hundreds): connections that send nothing from a chosen local address, and a
// WebSocket client that reads raw frames at a fixed byte rate (a slow link).
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <optional>
#include <string>

#include "test_client.hpp"

namespace irpos::dashboard::test {

// A TCP connection from `from` (any of 127.0.0.0/8) that sends nothing.
class IdleSocket {
 public:
  IdleSocket(std::uint16_t port, const char* from) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    ::inet_pton(AF_INET, from, &local.sin_addr);
    sockaddr_in server{};
    server.sin_family = AF_INET;
    server.sin_port = htons(port);
    ::inet_pton(AF_INET, "127.0.0.1", &server.sin_addr);
    connected_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) == 0 &&
                 ::connect(fd_, reinterpret_cast<sockaddr*>(&server), sizeof server) == 0;
  }
  ~IdleSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  IdleSocket(const IdleSocket&) = delete;
  IdleSocket& operator=(const IdleSocket&) = delete;

  bool connected() const { return connected_; }
  // The server closed it (EOF or reset), without waiting.
  bool closedByServer() const {
    char byte = 0;
    const auto n = ::recv(fd_, &byte, 1, MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK);
  }

 private:
  int fd_;
  bool connected_ = false;
};

// A valid WebSocket opening handshake for /ws (RFC 6455's sample key).
inline std::string wsUpgrade(const std::string& key = "dGhlIHNhbXBsZSBub25jZQ==") {
  return "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Key: " +
         key + "\r\nSec-WebSocket-Version: 13\r\n\r\n";
}

// Splits unmasked server frames off the front of `raw`: the payload of the next complete text
// frame, nullopt when none is complete yet. Other frames (ping) are dropped.
inline std::optional<std::string> nextTextFrame(std::string& raw) {
  for (;;) {
    if (raw.size() < 2) return std::nullopt;
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(raw[i]); };
    std::size_t length = byte(1) & 0x7f;
    std::size_t head = 2;
    if (length == 126) {
      if (raw.size() < 4) return std::nullopt;
      length = (std::size_t{byte(2)} << 8) | byte(3);
      head = 4;
    } else if (length == 127) {
      if (raw.size() < 10) return std::nullopt;
      length = 0;
      for (std::size_t i = 2; i < 10; ++i) length = (length << 8) | byte(i);
      head = 10;
    }
    if (raw.size() < head + length) return std::nullopt;
    const int opcode = byte(0) & 0x0f;
    std::string payload = raw.substr(head, length);
    raw.erase(0, head + length);
    if (opcode == 1) return payload;
  }
}

}  // namespace irpos::dashboard::test
