// irpos-service with its dashboard on an ephemeral port (--dashboard-port 0), on the simulator:
// the log line names the port; the snapshot, /api/status, MJPEG parts and WebSocket fixes come
// from the real pipeline (fixes checked against the simulator's truth); SIGINT with clients
// connected still stops it within a second.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "logged_service.hpp"
#include "test_client.hpp"

namespace irpos::testing {
namespace {

using namespace irpos::dashboard::test;

TEST(DashboardService, ServesTheSimulatorRunAndStopsOnSigint) {
  TempDir dir;
  const auto log = dir.path() / "service.log";
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  const std::string domain = std::to_string(testDomain());
  ChildProcess service = startLogged(log, IRPOS_SERVICE_EXE,
                                     {"--source", "sim:figure_eight", "--domain-id", domain,
                                      "--xml-profiles", xml, "--dashboard-port", "0"});
  const std::uint16_t port = waitForPort(log, 15s);
  ASSERT_NE(port, 0) << "no listening line in the log:\n" << readLog(log);

  // Status: the service's 1 Hz report arrives within a few seconds.
  nlohmann::json status;
  for (int i = 0; i < 50; ++i) {
    status = nlohmann::json::parse(get(port, "/api/status").body());
    if (status["fps_out"].get<double>() > 0 && status["fix_counts"]["ok"].get<int>() > 0) break;
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(status["type"], "status");
  EXPECT_GT(status["fps_out"].get<double>(), 10.0) << status.dump();
  EXPECT_EQ(status["camera_state"], "streaming");
  EXPECT_GT(status["fix_counts"]["ok"].get<int>(), 0);
  EXPECT_GT(status["uptime_s"].get<double>(), 0.0);

  const auto snapshot = get(port, "/snapshot.jpg");
  ASSERT_EQ(snapshot.result_int(), 200);
  const std::vector<unsigned char> bytes(snapshot.body().begin(), snapshot.body().end());
  const cv::Mat image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 752);
  EXPECT_EQ(image.rows, 480);

  MjpegReader mjpeg(port, "/stream.mjpg?fps=10");
  ASSERT_TRUE(mjpeg.header());
  for (int i = 0; i < 3; ++i) {
    const auto part = mjpeg.part();
    ASSERT_TRUE(part);
    const std::vector<unsigned char> jpeg(part->body.begin(), part->body.end());
    const cv::Mat frame = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    ASSERT_FALSE(frame.empty()) << "part " << i;
    EXPECT_EQ(frame.cols, 752);
    EXPECT_EQ(frame.rows, 480);
  }

  WsReader ws(port);
  ASSERT_FALSE(ws.handshakeError()) << ws.handshakeError().message();
  const auto hello = ws.next();
  ASSERT_TRUE(hello);
  EXPECT_EQ((*hello)["type"], "hello");
  EXPECT_EQ((*hello)["source"], "sim:figure_eight");
  EXPECT_EQ((*hello)["simulator"], true);
  EXPECT_EQ((*hello)["camera"]["width"], 752);
  int valid = 0;
  std::uint64_t last_seq = 0;
  for (int i = 0; i < 30; ++i) {
    const auto fix = ws.nextOf("fix");
    ASSERT_TRUE(fix);
    const auto seq = (*fix)["seq"].get<std::uint64_t>();
    EXPECT_NE(seq, last_seq);
    last_seq = seq;
    ASSERT_FALSE((*fix)["truth_m"].is_null()) << "the simulator has truth";
    if (!(*fix)["valid"].get<bool>()) continue;
    ++valid;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR((*fix)["position_m"][k].get<double>(), (*fix)["truth_m"][k].get<double>(), 0.1)
          << fix->dump();
    }
  }
  EXPECT_GT(valid, 20);

  // SIGINT with an MJPEG and a WebSocket client connected: clean exit within a second.
  const double stop_s = stopCleanly(service, log);
  EXPECT_LT(stop_s, 1.0) << "stopped " << stop_s << " s after SIGINT";
  std::printf("irpos-service stopped %.3f s after SIGINT with dashboard clients connected\n",
              stop_s);
}

TEST(DashboardService, NoDashboardMeansNoServer) {
  TempDir dir;
  const auto log = dir.path() / "service.log";
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  ChildProcess service =
      startLogged(log, IRPOS_SERVICE_EXE,
                  {"--source", "sim:roll", "--domain-id", std::to_string(testDomain()),
                   "--xml-profiles", xml, "--no-dashboard"});
  std::this_thread::sleep_for(1500ms);
  EXPECT_TRUE(service.running()) << readLog(log);
  EXPECT_EQ(readLog(log).find("dashboard: listening"), std::string::npos) << readLog(log);
  stopCleanly(service, log);
}

}  // namespace
}  // namespace irpos::testing
