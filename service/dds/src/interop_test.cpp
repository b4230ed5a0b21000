// ServicePublisher (Fast DDS) -> plain Cyclone DDS C programs (interop/cyclone_*_reader.c), the
// way a ROS 2 node on rmw_cyclonedds would read rt/irpos/pose, PX4's topic and, joining late, the
// latched rt/irpos/site. UDPv4 on loopback only.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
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

// Runs a Cyclone reader (bound to lo) on `topic` while `publish` is called at 20 Hz; the
// reader exits on its first sample or after 5 s, so the test needs neither side's matched state
// (volatile: early samples are simply lost). Returns its exit status and output.
std::pair<int, std::string> cycloneReads(const char* reader, const std::string& topic,
                                         std::uint32_t domain,
                                         const std::function<void()>& publish) {
  std::atomic<bool> done{false};
  std::thread writer([&] {
    while (!done) {
      publish();
      std::this_thread::sleep_for(50ms);
    }
  });
  const std::string cmd = std::string("CYCLONEDDS_URI='") + kCycloneConfig + "' " + reader + " " +
                          std::to_string(domain) + " " + topic + " 5";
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

PublisherConfig loopbackConfig() {
  const pid_t pid = getpid();
  PublisherConfig config;
  config.participant.domain_id = 1 + static_cast<std::uint32_t>(pid) % 200;  // this process's
  config.vehicle = "c" + std::to_string(pid);
  config.participant.udp_only = true;
  config.participant.initial_peers = {"127.0.0.1"};
  config.participant.interface_whitelist = {"127.0.0.1"};  // Cyclone is bound to lo
  return config;
}

TEST(Interop, CycloneReaderReceivesPoseStamped) {
  const PublisherConfig config = loopbackConfig();
  ServicePublisher pub(config);
  const auto [status, out] =
      cycloneReads(IRPOS_CYCLONE_READER, pub.topics().pose, config.participant.domain_id,
                   [&pub] { pub.publish(validFix(), 2'500'000'000); });
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "Cyclone reader got nothing: " << out;
  EXPECT_EQ(out, kExpectedPose);
}

// A body at (1, 2, 3) ENU facing north (world +y), moving north at 2 m/s, in PX4's namespace.
TEST(Interop, CycloneReaderReceivesPx4VehicleOdometryInNed) {
  PublisherConfig config = loopbackConfig();
  config.body.px4 = true;
  config.body.px4_ns = "px4_" + std::to_string(getpid() % 1000);
  config.body.px4_frame = Px4PoseFrame::Ned;
  ServicePublisher pub(config);
  EXPECT_EQ(pub.px4Topic(), "rt/" + config.body.px4_ns + "/fmu/in/vehicle_visual_odometry");
  body::BodyEstimate e;
  e.status = vision::FixStatus::Ok;
  e.pose.position_m = {1, 2, 3};
  e.pose.orientation = Eigen::Quaterniond(std::sqrt(0.5), 0, 0, std::sqrt(0.5));  // yaw 90 ENU
  e.pose.covariance.topLeftCorner<3, 3>() = Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal();
  e.velocity_mps = {0, 2, 0};
  e.velocity_cov = Eigen::Vector3d(0.01, 0.04, 0.09).asDiagonal();
  e.velocity_valid = true;
  e.reset_counter = 3;
  e.quality = 77;
  const auto [status, out] =
      cycloneReads(IRPOS_CYCLONE_PX4_READER, pub.px4Topic(), config.participant.domain_id,
                   [&pub, &e] { pub.publishBody(e, 2'500'000'000); });
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "Cyclone reader got nothing: " << out;
  EXPECT_EQ(out,
            "timestamp_sample=2500000 pose_frame=1 velocity_frame=1 position=2.000,1.000,-3.000 "
            "q=1.000,0.000,0.000,0.000 velocity=2.000,0.000,0.000 angular_nan=1 "
            "position_variance=0.00040,0.00010,0.00090 orientation_nan=1 "
            "velocity_variance=0.040,0.010,0.090 reset_counter=3 quality=77\n");
}

// The latched irpos/site, written once before the Cyclone reader exists: a reader of another DDS
// implementation joining late (transient-local) still gets the whole map.
TEST(Interop, CycloneReaderJoiningLateReceivesTheSiteMap) {
  const PublisherConfig config = loopbackConfig();
  ServicePublisher pub(config);
  vision::SiteMap site;
  site.sets.resize(2);
  site.sets[0].id = 1;
  site.sets[0].world_from_set.translation = {0.3, 7.5, 0.5};
  site.sets[1].id = 2;
  // yaw -90 degrees, written out (an AngleAxis gives -0 for x and y, printed "-0.000")
  site.sets[1].world_from_set.rotation = Eigen::Quaterniond(std::sqrt(0.5), 0, 0, -std::sqrt(0.5));
  site.sets[1].world_from_set.translation = {15, 14.7, 2.6};
  ASSERT_TRUE(pub.publishSite(site));
  const std::string cmd =
      std::string("CYCLONEDDS_URI='") + kCycloneConfig + "' " + IRPOS_CYCLONE_SITE_READER + " " +
      std::to_string(config.participant.domain_id) + " " + pub.topics().site + " 5";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "Cyclone reader got no site map: " << out;
  EXPECT_EQ(out,
            "frame_id=world sets=2\n"
            "id=1 origin=0.300,7.500,0.500 q=1.000,0.000,0.000,0.000 led0=0.300,7.000,0.500 "
            "led1=0.800,7.500,0.500 led2=0.300,8.000,0.500\n"
            "id=2 origin=15.000,14.700,2.600 q=0.707,0.000,0.000,-0.707 led0=14.500,14.700,2.600 "
            "led1=15.000,14.200,2.600 led2=15.500,14.700,2.600\n");
}

}  // namespace
}  // namespace irpos::dds
