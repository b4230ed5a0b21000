// The real transports: UDP on 127.0.0.1, serial on a pseudo-terminal pair (the test holds the
// master side, as the flight controller's end of the cable), including unplug and replug.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>

#include "irpos/mavlink/link.hpp"
#include "irpos/mavlink/serial.hpp"
#include "irpos/mavlink/udp.hpp"

namespace irpos::mavlink {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kMs = 1'000'000;

// Reads what arrives on `fd` within `timeout_ms` and parses it.
std::vector<Frame> readFrames(int fd, Parser& parser, int timeout_ms = 500) {
  std::vector<Frame> out;
  pollfd p{fd, POLLIN, 0};
  while (::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN)) {
    std::uint8_t buffer[1024];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    for (const Frame& f : parser.feed(std::span(buffer, static_cast<std::size_t>(n)))) {
      out.push_back(f);
    }
    timeout_ms = 50;  // the rest of what was written comes soon
  }
  return out;
}

std::vector<std::uint8_t> heartbeat(std::uint8_t seq) {
  Heartbeat hb;
  hb.autopilot = 12;
  return encodeFrame(kHeartbeat, {seq, 1, 1}, payloadOf(hb));
}

// A pseudo-terminal reached through a symlink, as a udev by-id name reaches a USB adapter.
class Pty {
 public:
  explicit Pty(fs::path link) : link_(std::move(link)) { plug(); }
  ~Pty() { unplug(); }
  void plug() {
    int slave = -1;
    char name[256] = {};
    if (::openpty(&master_, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("pty");
    termios t{};
    ::tcgetattr(master_, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(master_, TCSANOW, &t);
    ::close(slave);
    fs::remove(link_);
    fs::create_symlink(name, link_);
  }
  void unplug() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
    fs::remove(link_);
  }
  int master() const { return master_; }

 private:
  fs::path link_;
  int master_ = -1;
};

class SerialTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("irpos_mavlink_pty_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SerialTest, FramesBothWays) {
  Pty pty(dir_ / "ttyFC");
  SerialTransport serial({(dir_ / "ttyFC").string(), 921600});
  std::string error;
  ASSERT_EQ(serial.open(error), OpenStatus::Ok) << error;
  const auto hb = heartbeat(5);
  ASSERT_EQ(serial.write(hb, error), WriteStatus::Ok) << error;
  Parser parser;
  const std::vector<Frame> got = readFrames(pty.master(), parser);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].header.sequence, 5);

  ASSERT_EQ(::write(pty.master(), hb.data(), hb.size()), static_cast<ssize_t>(hb.size()));
  pollfd p{serial.pollFd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);
  std::uint8_t buffer[64];
  const ReadResult r = serial.read(buffer, error);
  EXPECT_FALSE(r.link_down);
  EXPECT_EQ(r.bytes, hb.size());
}

TEST_F(SerialTest, MissingDeviceIsRetried) {
  SerialTransport serial({(dir_ / "nothing").string(), 57600});
  std::string error;
  EXPECT_EQ(serial.open(error), OpenStatus::Retry);
  EXPECT_NE(error.find("nothing"), std::string::npos) << error;
}

TEST_F(SerialTest, LinkSurvivesUnplugAndReplug) {
  auto pty = std::make_unique<Pty>(dir_ / "ttyFC");
  BodySlot slot;
  std::int64_t steady = 1000 * kMs;
  LinkOptions o;
  o.timesync_period_ns = 0;
  o.reopen_min_ns = 100 * kMs;
  o.reopen_max_ns = 400 * kMs;
  Link link(
      o, std::make_unique<SerialTransport>(SerialOptions{(dir_ / "ttyFC").string(), 115200}), slot,
      [&] { return steady; }, [&] { return steady; });
  link.step();
  Parser parser;
  ASSERT_EQ(readFrames(pty->master(), parser).size(), 1u);  // the first heartbeat

  pty->unplug();  // the adapter is pulled: the tty hangs up, its name goes away
  link.step();
  EXPECT_FALSE(link.counters().link_up) << link.counters().last_error;
  steady += 100 * kMs;
  link.step();  // the device is not there: retried later
  EXPECT_FALSE(link.counters().link_up);

  pty->plug();  // back, under the same name
  steady += 400 * kMs;
  link.step();
  EXPECT_TRUE(link.counters().link_up) << link.counters().last_error;
  EXPECT_EQ(link.counters().reconnects, 1u);
  steady += 1000 * kMs;
  link.step();
  Parser again;
  const std::vector<Frame> frames = readFrames(pty->master(), again);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().message_id, kHeartbeat.id);
}

// A UDP socket on 127.0.0.1 playing the flight controller.
class UdpPeer {
 public:
  UdpPeer() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ~UdpPeer() { ::close(fd_); }
  int port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }
  void sendTo(int port, std::span<const std::uint8_t> bytes) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  int fd() const { return fd_; }

 private:
  int fd_;
};

TEST(Udp, SendsToTheConfiguredRemote) {
  UdpPeer fc;
  UdpTransport udp({"127.0.0.1", 0, UdpEndpoint{"127.0.0.1", fc.port()}});
  std::string error;
  ASSERT_EQ(udp.open(error), OpenStatus::Ok) << error;
  ASSERT_EQ(udp.write(heartbeat(3), error), WriteStatus::Ok) << error;
  Parser parser;
  const std::vector<Frame> got = readFrames(fc.fd(), parser);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].header.sequence, 3);
}

TEST(Udp, AnswersWhoeverTalksToUs) {
  UdpPeer fc;
  UdpTransport udp({"127.0.0.1", 0, std::nullopt});
  std::string error;
  ASSERT_EQ(udp.open(error), OpenStatus::Ok);
  EXPECT_EQ(udp.write(heartbeat(1), error), WriteStatus::Failed);  // nobody known yet
  fc.sendTo(udp.localPort(), heartbeat(9));
  pollfd p{udp.pollFd(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);
  std::uint8_t buffer[512];
  EXPECT_EQ(udp.read(buffer, error).bytes, heartbeat(9).size());
  ASSERT_EQ(udp.write(heartbeat(2), error), WriteStatus::Ok) << error;
  Parser parser;
  const std::vector<Frame> got = readFrames(fc.fd(), parser);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].header.sequence, 2);
}

TEST(Udp, ParsesEndpoints) {
  std::string why;
  const auto e = parseUdpEndpoint("127.0.0.1:14540", why);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->port, 14540);
  EXPECT_FALSE(parseUdpEndpoint("127.0.0.1", why));
  EXPECT_FALSE(parseUdpEndpoint("127.0.0.1:0", why));
  EXPECT_FALSE(parseUdpEndpoint("127.0.0.1:70000", why));
  EXPECT_FALSE(parseUdpEndpoint("localhost:14540", why));
  EXPECT_NE(why.find("localhost"), std::string::npos);
}

}  // namespace
}  // namespace irpos::mavlink
