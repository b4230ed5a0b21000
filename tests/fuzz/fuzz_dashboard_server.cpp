// libFuzzer target: the dashboard server itself, over loopback TCP: the HTTP session (request
// line, headers, target, query, the handlers, errors, keep-alive) and, after an upgrade, the
// WebSocket session reading client frames. One Dashboard serves the whole run; each input is
// one connection. Byte 0, bit 0 set: a valid WebSocket upgrade request is sent first and the rest
// of the input are WebSocket frames; else the rest is raw HTTP. The client then half-closes and
// reads the answer until the server closes or 300 ms pass (an MJPEG stream never closes). A crash
// or sanitizer report in a server thread ends the run like any other.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "irpos/dashboard/dashboard.hpp"

namespace {

irpos::dashboard::Dashboard& server() {
  static const std::unique_ptr<irpos::dashboard::Dashboard> dashboard = [] {
    irpos::dashboard::DashboardOptions options;
    options.port = 0;
    options.max_clients = 256;  // sessions of earlier inputs may still be closing
    options.snapshot_wait = std::chrono::milliseconds(10);
    options.idle_timeout = std::chrono::milliseconds(1000);
    options.write_timeout = std::chrono::milliseconds(1000);
    options.status_period = std::chrono::milliseconds(50);
    return std::make_unique<irpos::dashboard::Dashboard>(options, irpos::dashboard::SceneInfo{});
  }();
  return *dashboard;
}

void sendAll(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;  // libFuzzer's timer signal
    if (n <= 0) return;                     // the server closed: its answer is still read
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

// Each input is a new loopback connection: at ~850 inputs/s the TIME_WAIT tuples of closed ones
// used up the 28 000 ephemeral ports within 20 s, and connect() failed with EADDRNOTAVAIL (a
// harness abort, not a server fault). The close in LLVMFuzzerTestOneInput resets the connection
// instead (no TIME_WAIT on either end); should the ports still run short, wait for them.
// libFuzzer's timer (SIGALRM) can interrupt the blocking connect() (EINTR, a harness abort in
// the hour's run of 2026-12-25): the attempt goes on, a repeated connect() says EALREADY until it
// is done and EISCONN after, so wait for it.
bool connectToDashboard(int fd, const sockaddr_in& addr) {
  for (int tries = 0; tries <= 200; ++tries) {
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0 ||
        errno == EISCONN) {
      return true;
    }
    if (errno == EINTR || errno == EALREADY) {
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 10);
    } else if (errno == EADDRNOTAVAIL) {
      ::usleep(10000);
    } else {
      return false;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  irpos::dashboard::Dashboard& dashboard = server();
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) std::abort();
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(dashboard.port());
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (!connectToDashboard(fd, addr)) {
    std::perror("fuzz_dashboard_server: connect to the dashboard");
    std::abort();
  }
  if (data[0] & 1u) {
    static const std::string kUpgrade =
        "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
    sendAll(fd, kUpgrade.data(), kUpgrade.size());
  }
  sendAll(fd, data + 1, size - 1);
  ::shutdown(fd, SHUT_WR);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  char buffer[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
  }
  const linger reset{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
  ::close(fd);
  return 0;
}
