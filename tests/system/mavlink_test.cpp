// irpos-mavlink as a separate process: this test writes irpos_msgs/BodyState on rt/irpos/body
// (its own Fast DDS participant on loopback, as irpos-service would) and plays the flight
// controller on a UDP socket at 127.0.0.1: ODOMETRY while estimates come, none once they are
// invalid or stop, HEARTBEAT all along, TIMESYNC answered. The bytes received are saved for the
// node-mavlink decoder (mavlink/test-mavlink/udp.test.mjs), which checks every field.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "irpos/mavlink/frame.hpp"
#include "irpos/mavlink/messages.hpp"
#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos_msgs/msg/BodyStatePubSubTypes.h"
#include "logged_service.hpp"

namespace irpos {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::readLog;
using testing::startLogged;
using testing::stopCleanly;
using testing::TempDir;
namespace mav = irpos::mavlink;

// The flight controller's end: a UDP socket on 127.0.0.1 recording every datagram.
class FakeFc {
 public:
  FakeFc() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ~FakeFc() { ::close(fd_); }
  int port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }
  // Receives for `d`, parsing as it goes; frames and raw bytes accumulate.
  void receiveFor(std::chrono::milliseconds d) {
    const auto until = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < until) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0) continue;
      std::uint8_t buffer[2048];
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n =
          ::recvfrom(fd_, buffer, sizeof buffer, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0) continue;
      peer_ = from;
      bytes.insert(bytes.end(), buffer, buffer + n);
      for (const mav::Frame& f : parser_.feed(std::span(buffer, static_cast<std::size_t>(n)))) {
        frames.push_back({f, std::chrono::steady_clock::now()});
      }
    }
  }
  void send(const std::vector<std::uint8_t>& frame) {
    ::sendto(fd_, frame.data(), frame.size(), 0, reinterpret_cast<const sockaddr*>(&peer_),
             sizeof peer_);
  }
  std::size_t count(std::uint32_t id) const {
    return static_cast<std::size_t>(std::count_if(
        frames.begin(), frames.end(), [&](const auto& f) { return f.frame.message_id == id; }));
  }

  struct Received {
    mav::Frame frame;
    std::chrono::steady_clock::time_point at;
  };
  std::vector<Received> frames;
  std::vector<std::uint8_t> bytes;

 private:
  int fd_;
  sockaddr_in peer_{};
  mav::Parser parser_;
};

// A body estimate facing north (ENU yaw +90°), moving east at 0.5 m/s.
irpos_msgs::msg::BodyState bodyState(int i, std::int64_t stamp_ns, bool valid) {
  irpos_msgs::msg::BodyState m;
  m.header().stamp().sec(static_cast<std::int32_t>(stamp_ns / 1'000'000'000));
  m.header().stamp().nanosec(static_cast<std::uint32_t>(stamp_ns % 1'000'000'000));
  m.header().frame_id("world");
  m.child_frame_id("base_link");
  m.frame_sequence(static_cast<std::uint64_t>(i));
  m.status(valid ? 0 : 4);
  m.reset_counter(1);
  m.quality(static_cast<std::int8_t>(valid ? 90 : -1));
  m.pose().pose().position().x(1.0 + 0.01 * i);
  m.pose().pose().position().y(2.0);
  m.pose().pose().position().z(3.0);
  m.pose().pose().orientation().w(std::sqrt(0.5));
  m.pose().pose().orientation().z(std::sqrt(0.5));
  for (int k = 0; k < 6; ++k) m.pose().covariance()[static_cast<std::size_t>(7 * k)] = 0.01;
  m.velocity().x(0.5);
  m.velocity_covariance()[0] = m.velocity_covariance()[4] = m.velocity_covariance()[8] = 0.04;
  m.velocity_valid(true);
  return m;
}

TEST(MavlinkSystem, BodyEstimateReachesTheFlightControllerOverUdp) {
  TempDir dir;
  const std::filesystem::path log = dir.path() / "mavlink.log";
  const std::uint32_t domain = testing::testDomain();
  FakeFc fc;
  ChildProcess mavlink =
      startLogged(log, IRPOS_MAVLINK_EXE,
                  {"--domain-id", std::to_string(domain), "--xml-profiles", IRPOS_LOOPBACK_PROFILE,
                   "--udp-bind", "127.0.0.1:0", "--udp-remote",
                   "127.0.0.1:" + std::to_string(fc.port()), "--stale-timeout-ms", "300"});
  fc.receiveFor(1500ms);
  ASSERT_GE(fc.count(mav::kHeartbeat.id), 1u) << "no heartbeat before any estimate\n"
                                              << readLog(log);

  testing::Reader dds(domain);
  auto* writer = dds.advertise(new irpos_msgs::msg::BodyStatePubSubType(), "rt/irpos/body");
  // Wait for irpos-mavlink's reader.
  for (int i = 0; i < 200; ++i) {
    eprosima::fastdds::dds::PublicationMatchedStatus s;
    writer->get_publication_matched_status(s);
    if (s.current_count > 0) break;
    std::this_thread::sleep_for(50ms);
  }
  nlohmann::json expect;
  const std::int64_t t0 = 1'700'000'000'000'000'000;  // stamps: Unix time, ns
  int i = 0;
  for (; i < 40; ++i) {  // 2 s at 20 Hz
    const std::int64_t stamp = t0 + i * 50'000'000LL;
    irpos_msgs::msg::BodyState m = bodyState(i, stamp, true);
    writer->write(&m);
    // ENU (1 + 0.01 i, 2, 3) facing north -> NED (2, 1 + 0.01 i, -3), yaw 0; moving east =
    // to the right in the body FRD frame.
    expect["positions"].push_back({{"time_usec", std::to_string(stamp / 1000)},
                                   {"xyz", {2.0, 1.0 + 0.01 * i, -3.0}},
                                   {"rpy_deg", {0, 0, 0}},
                                   {"v_body", {0, 0.5, 0}}});
    fc.receiveFor(50ms);
  }
  // The FC asks for our time.
  fc.send(mav::encodeFrame(mav::kTimesync, {0, 1, 1}, mav::payloadOf(mav::Timesync{0, 777, 0, 0})));
  irpos_msgs::msg::BodyState invalid = bodyState(i, t0 + i * 50'000'000LL, false);
  writer->write(&invalid);
  fc.receiveFor(300ms);
  const std::size_t odometry_before_stop = fc.count(mav::kOdometry.id);
  const std::size_t beats_before_stop = fc.count(mav::kHeartbeat.id);
  fc.receiveFor(2500ms);  // nothing written: stale
  stopCleanly(mavlink, log);

  EXPECT_GE(odometry_before_stop, 30u) << "of 40 estimates\n" << readLog(log);
  EXPECT_EQ(fc.count(mav::kOdometry.id), odometry_before_stop) << "positions after invalid/stale";
  EXPECT_GE(fc.count(mav::kHeartbeat.id), beats_before_stop + 2) << "heartbeats must go on";
  bool answered = false;
  for (const auto& r : fc.frames) {
    if (const auto ts = mav::readTimesync(r.frame); ts && ts->ts1 == 777 && ts->tc1 != 0) {
      answered = true;
    }
  }
  EXPECT_TRUE(answered) << "the TIMESYNC request was not answered";
  const auto last_beat = std::find_if(fc.frames.rbegin(), fc.frames.rend(), [](const auto& r) {
    return r.frame.message_id == mav::kHeartbeat.id;
  });
  ASSERT_NE(last_beat, fc.frames.rend());
  EXPECT_EQ(mav::readHeartbeat(last_beat->frame)->system_status, mav::kMavStateCritical);

  // For the node-mavlink decoder.
  const std::string out = IRPOS_MAVLINK_CAPTURE_DIR;
  std::ofstream(out + "/udp_capture.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(fc.bytes.data()),
             static_cast<std::streamsize>(fc.bytes.size()));
  std::ofstream(out + "/udp_expected.json") << expect.dump(2) << "\n";
}

}  // namespace
}  // namespace irpos
