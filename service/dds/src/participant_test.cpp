// makeParticipant's XML profiles, seen from outside: what a participant announces in discovery
// is what the profile says (creates participants: integration). The announcement is read off the
// wire by a plain UDP socket, not by a Fast DDS peer: Fast DDS rewrites a same-host peer's LAN
// addresses to 127.0.0.1 and drops locators of transports it lacks, which would hide the fault.
#include "irpos/dds/participant.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace irpos::dds {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

std::uint32_t testDomain() {
  return 1 + static_cast<std::uint32_t>(getpid()) % 200;
}

// The RTPS 2.x well-known metatraffic unicast port of participant 0 in `domain`
// (PB 7400 + DG 250 * domain + d1 10).
std::uint16_t participantZeroDiscoveryPort(std::uint32_t domain) {
  return static_cast<std::uint16_t>(7400 + 250 * domain + 10);
}

std::uint32_t le32(const Bytes& b, std::size_t at) {
  return b[at] | b[at + 1] << 8 | b[at + 2] << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}
std::uint16_t le16(const Bytes& b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | b[at + 1] << 8);
}

// What one participant announcement (SPDP DATA(p), little-endian as Fast DDS sends it) says.
struct Announcement {
  std::string name;                  // PID_ENTITY_NAME
  std::vector<std::string> unicast;  // metatraffic and default unicast locators, "udpv4:a.b.c.d"
                                     // or "kind N" for any other transport (16: shared memory)
};

std::string locatorText(const Bytes& b, std::size_t at) {
  const std::uint32_t kind = le32(b, at);
  if (kind != 1) return "kind " + std::to_string(kind);
  return "udpv4:" + std::to_string(b[at + 20]) + "." + std::to_string(b[at + 21]) + "." +
         std::to_string(b[at + 22]) + "." + std::to_string(b[at + 23]);
}

// The end of the parameter list starting at `p` (after its PID_SENTINEL), or `end`.
std::size_t skipParameters(const Bytes& b, std::size_t p, std::size_t end) {
  while (p + 4 <= end) {
    const std::uint16_t pid = le16(b, p), len = le16(b, p + 2);
    p += 4 + len;
    if (pid == 0x0001) return p;  // PID_SENTINEL
  }
  return end;
}

// The participant announcement in one RTPS message, if it carries one.
std::optional<Announcement> parseSpdp(const Bytes& msg) {
  if (msg.size() < 20 || std::memcmp(msg.data(), "RTPS", 4) != 0) return std::nullopt;
  for (std::size_t at = 20; at + 4 <= msg.size();) {
    const std::uint8_t id = msg[at], flags = msg[at + 1];
    const std::size_t length = le16(msg, at + 2), body = at + 4, end = body + length;
    if ((flags & 1) == 0 || end > msg.size()) return std::nullopt;  // big-endian: not Fast DDS
    // DATA (0x15) from the SPDP writer (entity 0x000100c2), with its payload (D flag 0x04).
    if (id == 0x15 && length >= 24 && msg[body + 8] == 0x00 && msg[body + 9] == 0x01 &&
        msg[body + 10] == 0x00 && msg[body + 11] == 0xc2 && (flags & 0x04)) {
      std::size_t p = body + 4 + le16(msg, body + 2);     // octetsToInlineQos
      if (flags & 0x02) p = skipParameters(msg, p, end);  // inline QoS (Q flag)
      p += 4;                                             // encapsulation header
      Announcement a;
      while (p + 4 <= end) {
        const std::uint16_t pid = le16(msg, p), len = le16(msg, p + 2);
        const std::size_t value = p + 4;
        if (pid == 0x0001 || value + len > end) break;  // PID_SENTINEL
        // PID_DEFAULT_UNICAST_LOCATOR, PID_METATRAFFIC_UNICAST_LOCATOR
        if ((pid == 0x0031 || pid == 0x0032) && len >= 24) {
          a.unicast.push_back(locatorText(msg, value));
        }
        if (pid == 0x0062 && len >= 4 && le32(msg, value) >= 1 &&
            le32(msg, value) <= len - 4u) {  // PID_ENTITY_NAME
          a.name.assign(reinterpret_cast<const char*>(&msg[value + 4]), le32(msg, value) - 1);
        }
        p = value + len;
      }
      return a;
    }
    at = end;
  }
  return std::nullopt;
}

// A UDP socket on 127.0.0.1 where participant 0 of the domain listens for discovery: the
// participant under test, with unicast peer 127.0.0.1, sends its announcements there.
class DiscoveryListener {
 public:
  explicit DiscoveryListener(std::uint32_t domain) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(participantZeroDiscoveryPort(domain));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bound_ = fd_ >= 0 && bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~DiscoveryListener() {
    if (fd_ >= 0) close(fd_);
  }
  DiscoveryListener(const DiscoveryListener&) = delete;
  DiscoveryListener& operator=(const DiscoveryListener&) = delete;
  bool bound() const { return bound_; }

  // The first announcement of participant `name` within `timeout`.
  std::optional<Announcement> waitFor(const std::string& name, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 100) != 1) continue;
      Bytes msg(65536);
      const ssize_t n = recv(fd_, msg.data(), msg.size(), 0);
      if (n <= 0) continue;
      msg.resize(static_cast<std::size_t>(n));
      if (auto a = parseSpdp(msg); a && a->name == name) return a;
    }
    return std::nullopt;
  }

 private:
  int fd_;
  bool bound_ = false;
};

// The shipped loopback profile (service/dds/profiles/loopback.xml: UDPv4 on 127.0.0.1 only, no
// shared memory) must be what the participant uses, not only parsed: it announces 127.0.0.1 over
// UDPv4 and nothing else (no LAN address, no shared-memory locator).
TEST(Participant, LoopbackProfileAnnouncesOnlyLoopbackUdp) {
  DiscoveryListener wire(testDomain());
  ASSERT_TRUE(wire.bound()) << "port " << participantZeroDiscoveryPort(testDomain());

  ParticipantConfig config;
  config.domain_id = testDomain();
  config.name = "irpos_profile_under_test";
  config.xml_profiles_file = IRPOS_LOOPBACK_PROFILE;
  ParticipantPtr participant = makeParticipant(config);

  const auto seen = wire.waitFor(config.name, 10s);
  ASSERT_TRUE(seen.has_value()) << "no announcement of " << config.name << " on 127.0.0.1";
  ASSERT_FALSE(seen->unicast.empty());
  for (const std::string& l : seen->unicast) EXPECT_EQ(l, "udpv4:127.0.0.1");
}

}  // namespace
}  // namespace irpos::dds
