// ServicePublisher (Fast DDS) -> a plain Cyclone DDS C program (interop/cyclone_pose_reader.c), the
// way a ROS 2 node on rmw_cyclonedds would read rt/irpos/pose. UDPv4 on loopback only.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>

#include "irpos/dds/publisher.hpp"

namespace irpos::dds {
namespace {

using namespace std::chrono_literals;

// Cyclone on loopback without multicast: unicast discovery to 127.0.0.1, fixed participant
// indices so the well-known ports Fast DDS's initial peers try are the ones Cyclone listens on.
constexpr const char* kCycloneConfig =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "</Discovery></Domain></CycloneDDS>";

vision::Fix validFix() {
  vision::Fix fix;
  fix.status = vision::FixStatus::Ok;
  fix.position_m = {3.0, 0.5, -0.25};
  fix.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);  // w, x, y, z
  return fix;
}

// Runs the Cyclone reader (bound to lo) on `pub`'s pose topic while `pub` publishes at 20 Hz;
// the reader exits on its first sample or after 5 s, so the test needs neither side's matched
// state (volatile: early samples are simply lost). Returns its exit status and output.
std::pair<int, std::string> cycloneReads(ServicePublisher& pub, std::uint32_t domain) {
  std::atomic<bool> done{false};
  std::thread writer([&] {
    while (!done) {
      pub.publish(validFix(), 2'500'000'000);
      std::this_thread::sleep_for(50ms);
    }
  });
  const std::string cmd = std::string("CYCLONEDDS_URI='") + kCycloneConfig + "' " +
                          IRPOS_CYCLONE_READER + " " + std::to_string(domain) + " " +
                          pub.topics().pose + " 5";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p != nullptr) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  }
  const int status = p != nullptr ? pclose(p) : -1;
  done = true;
  writer.join();
  return {status, out};
}

constexpr const char* kExpectedPose =
    "frame_id=world sec=2 nanosec=500000000 x=3.000 y=0.500 z=-0.250 qx=0.500 qy=-0.500 "
    "qz=0.500 qw=0.500\n";

TEST(Interop, CycloneReaderReceivesPoseStamped) {
  const pid_t pid = getpid();
  PublisherConfig config;
  config.participant.domain_id = 1 + static_cast<std::uint32_t>(pid) % 200;  // this process's
  config.vehicle = "c" + std::to_string(pid);
  config.participant.udp_only = true;
  config.participant.initial_peers = {"127.0.0.1"};
  config.participant.interface_whitelist = {"127.0.0.1"};  // Cyclone is bound to lo
  ServicePublisher pub(config);
  const auto [status, out] = cycloneReads(pub, config.participant.domain_id);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "Cyclone reader got nothing: " << out;
  EXPECT_EQ(out, kExpectedPose);
}

}  // namespace
}  // namespace irpos::dds
