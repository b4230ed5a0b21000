#include "udp_floor.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <stdexcept>

#include "irpos/app/clock.hpp"

extern char** environ;

namespace irpos::latency {
namespace {

constexpr std::size_t kDatagramBytes = 400;  // about an irpos/fix sample with RTPS headers

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {
    if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  }
  ~Fd() { ::close(fd_); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  return a;
}

}  // namespace

int runUdpSender(std::uint16_t port, std::size_t count, std::chrono::microseconds period) {
  const Fd s(::socket(AF_INET, SOCK_DGRAM, 0));
  const sockaddr_in to = loopback(port);
  std::array<char, kDatagramBytes> buf{};
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (std::size_t i = 0; i < count; ++i) {
    if (period.count() > 0) {
      next.tv_nsec += static_cast<long>(period.count() * 1000);
      while (next.tv_nsec >= 1'000'000'000L) {
        next.tv_nsec -= 1'000'000'000L;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
    const std::int64_t stamp = app::steadyNowNs();
    std::memcpy(buf.data(), &stamp, sizeof stamp);
    // Back to back, a full socket buffer only drops datagrams; the receiver counts arrivals.
    ::sendto(s.get(), buf.data(), buf.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
  return 0;
}

std::vector<UdpArrival> measureUdpFloor(const std::string& self, std::size_t samples,
                                        std::size_t skip, std::chrono::microseconds period) {
  const Fd r(::socket(AF_INET, SOCK_DGRAM, 0));
  sockaddr_in at = loopback(0);
  socklen_t len = sizeof at;
  if (::bind(r.get(), reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0 ||
      ::getsockname(r.get(), reinterpret_cast<sockaddr*>(&at), &len) != 0) {
    throw std::runtime_error(std::string("bind 127.0.0.1: ") + std::strerror(errno));
  }
  const std::string port = std::to_string(ntohs(at.sin_port));
  const std::string count = std::to_string(samples + skip);
  const std::string period_us = std::to_string(period.count());
  std::vector<std::string> argv_s{self,  "--udp-sender",    port,     "--udp-count",
                                  count, "--udp-period-us", period_us};
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot start " + self);
  }
  std::vector<UdpArrival> arrivals;
  arrivals.reserve(samples);
  std::array<char, kDatagramBytes> buf{};
  std::size_t seen = 0;
  pollfd p{r.get(), POLLIN, 0};
  // 2 s without a datagram: the sender has finished (or died); what arrived is the result.
  while (arrivals.size() < samples && ::poll(&p, 1, 2000) == 1) {
    if (::recv(r.get(), buf.data(), buf.size(), 0) < static_cast<ssize_t>(sizeof(std::int64_t))) {
      continue;
    }
    const std::int64_t now = app::steadyNowNs();
    std::int64_t stamp = 0;
    std::memcpy(&stamp, buf.data(), sizeof stamp);
    if (seen++ >= skip) arrivals.push_back({now, static_cast<double>(now - stamp) * 1e-3});
  }
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  return arrivals;
}

}  // namespace irpos::latency
