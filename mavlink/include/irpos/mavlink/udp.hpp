// MAVLink over UDP: a socket bound to a local port (0: any), sending each frame to the configured
// remote host:port (if any) and to whoever last sent us a datagram, as MAVLink routers and PX4's
// onboard links expect ("answering whoever talks to us").
#pragma once

#include <netinet/in.h>

#include <optional>
#include <string>

#include "irpos/mavlink/transport.hpp"

namespace irpos::mavlink {

struct UdpEndpoint {
  std::string host;  // IPv4 address (dotted quad)
  int port = 0;      // 1..65535
};

// "127.0.0.1:14540" -> {host, port}; nullopt with `why` if it is not an IPv4 address and port.
std::optional<UdpEndpoint> parseUdpEndpoint(const std::string& text, std::string& why);

struct UdpOptions {
  std::string bind_host = "0.0.0.0";  // local address to bind
  int bind_port = 0;                  // local port, 0: any (then only `remote` hears us)
  std::optional<UdpEndpoint> remote;  // where every frame goes; empty: only to the last sender
};

class UdpTransport : public Transport {
 public:
  explicit UdpTransport(UdpOptions options);
  ~UdpTransport() override;

  OpenStatus open(std::string& error) override;
  void close() override;
  bool isOpen() const override { return fd_ >= 0; }
  WriteStatus write(std::span<const std::uint8_t> frame, std::string& error) override;
  ReadResult read(std::span<std::uint8_t> buffer, std::string& error) override;
  int pollFd() const override { return fd_; }
  std::string describe() const override;

  int localPort() const;  // the bound port (after open), 0 if closed

 private:
  UdpOptions options_;
  int fd_ = -1;
  std::optional<sockaddr_in> remote_;  // options_.remote, resolved
  std::optional<sockaddr_in> peer_;    // the last sender of a datagram
};

}  // namespace irpos::mavlink
