// Discovery server: `fastdds discovery -i 0 -l 127.0.0.1 -p <port>` (its binary, directly), two
// irpos-service instances (vehicles v1 and v2) and a reader, all clients through
// ROS_DISCOVERY_SERVER (Fast DDS 2.9 turns a participant with the default SIMPLE discovery into a
// client of the servers listed there). Nobody has initial peers and lo has no multicast, so without
// the server nothing would match.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"

namespace irpos::testing {
namespace {

using namespace std::chrono_literals;

// `fastdds discovery` (Debian fastdds-tools) is a Python wrapper around this binary.
std::string findServer() {
  for (const char* p : {"/usr/bin/fast-discovery-server", "/usr/local/bin/fast-discovery-server"}) {
    if (std::filesystem::exists(p)) return p;
  }
  return "";
}

TEST(DiscoveryServer, ReaderGetsPosesOfTwoVehiclesThroughTheServer) {
  const std::string server_exe = findServer();
  if (server_exe.empty()) GTEST_SKIP() << "fast-discovery-server (fastdds-tools) not installed";
  // A port of this process alone (parallel ctest runs), above the DDS well-known ports.
  const int port = 42000 + static_cast<int>(getpid() % 5000);
  const std::string server_env = "ROS_DISCOVERY_SERVER=127.0.0.1:" + std::to_string(port);

  TempDir dir;
  const std::string xml =
      writeFile(dir.path() / "client.xml", loopbackProfileXml(/*initial_peers=*/false));
  ChildProcess server({server_exe, "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port)});
  std::this_thread::sleep_for(500ms);
  if (!server.running()) GTEST_SKIP() << "the discovery server exited at start-up";

  const std::string domain = std::to_string(testDomain());
  auto service = [&](const std::string& vehicle) {
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{IRPOS_SERVICE_EXE, "--source", "sim:figure_eight", "--vehicle",
                                 vehicle, "--domain-id", domain, "--xml-profiles", xml,
                                 "--log-level", "warn", "--no-dashboard"},
        std::vector<std::string>{server_env});
  };
  const auto v1 = service("v1");
  const auto v2 = service("v2");

  // The reader is a client too: the variable is read when the participant is made.
  setenv("ROS_DISCOVERY_SERVER", server_env.substr(server_env.find('=') + 1).c_str(), 1);
  Collector<geometry_msgs::msg::PoseStamped> p1;
  Collector<geometry_msgs::msg::PoseStamped> p2;
  {
    Reader reader(testDomain(), /*unicast_peer=*/false);
    reader.subscribe(new geometry_msgs::msg::PoseStampedPubSubType(), "rt/v1/irpos/pose", &p1);
    reader.subscribe(new geometry_msgs::msg::PoseStampedPubSubType(), "rt/v2/irpos/pose", &p2);
    const bool got1 = p1.waitFor([&] { return p1.samples.size() >= 10; }, 15s);
    const bool got2 = p2.waitFor([&] { return p2.samples.size() >= 10; }, 5s);
    std::printf("through the discovery server on port %d: %zu poses from v1, %zu from v2\n", port,
                p1.count(), p2.count());
    EXPECT_TRUE(got1) << "no poses on rt/v1/irpos/pose";
    EXPECT_TRUE(got2) << "no poses on rt/v2/irpos/pose";
  }
  unsetenv("ROS_DISCOVERY_SERVER");
  EXPECT_TRUE(v1->running() && v2->running() && server.running());
}

}  // namespace
}  // namespace irpos::testing
