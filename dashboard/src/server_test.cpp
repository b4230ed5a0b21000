// The server through a real client: static files, API, MJPEG, snapshot, WebSocket, token.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "test_server.hpp"

namespace irpos::dashboard::test {
namespace {

TEST(DashboardServer, ServesStaticFilesWithMimeTypes) {
  Server server(fastOptions());
  auto res = get(server.port(), "/");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(res.body(), "<!doctype html><title>irpos</title>");
  res = get(server.port(), "/app.js");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "text/javascript; charset=utf-8");
  res = get(server.port(), "/vendor/style.css?v=3");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "text/css; charset=utf-8");
  res = get(server.port(), "/", "", "HEAD");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_length], "35");
  EXPECT_EQ(get(server.port(), "/nothing.html").result_int(), 404);
}

TEST(DashboardServer, StatusAndMetricsParse) {
  Server server(fastOptions());
  for (int i = 0; i < 20; ++i) server.publishOne();
  app::StatsSnapshot stats;
  stats.fps_in = 60;
  stats.frames_in = 20;
  stats.uptime_s = 3;
  app::SourceStatus source;
  source.state = app::SourceState::kStreaming;
  server.dashboard().publishStatus(stats, source);

  auto res = get(server.port(), "/api/status");
  ASSERT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "application/json");
  const auto j = nlohmann::json::parse(res.body());
  EXPECT_EQ(j["type"], "status");
  EXPECT_EQ(j["fps_in"], 60.0);
  EXPECT_EQ(j["camera_state"], "streaming");
  EXPECT_EQ(j["fix_counts"]["ok"], 20);
  EXPECT_EQ(j["fix_counts"]["no_leds"], 0);
  EXPECT_EQ(j["uptime_s"], 3.0);
  EXPECT_EQ(j["clients"]["mjpeg"], 0);
  EXPECT_TRUE(j["can"].is_null());

  server.dashboard().setCanStatus(CanStatus{"ok", 7, 1, 2, 3, "vcan0", "", "trusted", 0, 0});
  const auto with_can = nlohmann::json::parse(get(server.port(), "/api/status").body());
  EXPECT_EQ(with_can["can"]["state"], "ok");
  EXPECT_EQ(with_can["can"]["sent"], 7);
  EXPECT_GE(with_can["can"]["age_s"].get<double>(), 0.0);

  res = get(server.port(), "/metrics");
  ASSERT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "text/plain; version=0.0.4; charset=utf-8");
  // Every line is a comment or `name{labels} value` (the text format's grammar, simplified).
  const std::regex sample(
      R"(^[a-zA-Z_:][a-zA-Z0-9_:]*(\{[a-z_]+="[^"]*"\})? (-?[0-9.eE+-]+|\+Inf|NaN)$)");
  std::istringstream lines(res.body());
  int samples = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# ", 0) == 0) continue;
    EXPECT_TRUE(std::regex_match(line, sample)) << line;
    ++samples;
  }
  EXPECT_GT(samples, 20);
  EXPECT_EQ(metric(res.body(), "irpos_fixes_total{status=\"ok\"}"), 20);
  EXPECT_EQ(metric(res.body(), "irpos_processing_seconds_count"), 20);
  EXPECT_EQ(metric(res.body(), "irpos_frames_in_total"), 20);
}

TEST(DashboardServer, MjpegPartsAreJpegsOfTheFrameAtTheCappedRate) {
  Server server(fastOptions());
  for (int i = 0; i < 30; ++i) server.publishOne();
  // Nobody watching: no frame copied, nothing encoded.
  auto m = get(server.port(), "/metrics").body();
  EXPECT_EQ(metric(m, "irpos_dashboard_frames_copied_total"), 0);
  EXPECT_EQ(metric(m, "irpos_dashboard_jpegs_encoded_total"), 0);

  server.startPublishing();  // 100 frames/s
  MjpegReader slow(server.port(), "/stream.mjpg?fps=5");
  const auto head = slow.header();
  ASSERT_TRUE(head);
  EXPECT_EQ(head->rfind("HTTP/1.1 200 OK\r\n", 0), 0u);
  EXPECT_NE(head->find("Content-Type: multipart/x-mixed-replace;boundary=irposframe\r\n"),
            std::string::npos);
  std::vector<std::chrono::steady_clock::time_point> times;
  double last_stamp = 0;
  for (int i = 0; i < 7; ++i) {
    auto part = slow.part();
    ASSERT_TRUE(part);
    times.push_back(std::chrono::steady_clock::now());
    EXPECT_EQ(part->headers["content-type"], "image/jpeg");
    const double stamp = std::stod(part->headers.at("x-timestamp"));
    EXPECT_GT(stamp, 1.6e9);
    EXPECT_GE(stamp, last_stamp);
    last_stamp = stamp;
    const std::vector<unsigned char> bytes(part->body.begin(), part->body.end());
    const cv::Mat image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << "part " << i << " is not a JPEG";
    EXPECT_EQ(image.cols, 752);
    EXPECT_EQ(image.rows, 480);
    EXPECT_EQ(image.channels(), 3);  // annotated in colour
  }
  // 6 intervals after the first part: ~1.2 s at 5 fps (the first part may come at once).
  const double slow_fps = 5.0 / std::chrono::duration<double>(times[6] - times[1]).count();
  EXPECT_GT(slow_fps, 3.5);
  EXPECT_LT(slow_fps, 6.5);

  // A second client at the maximum rate gets more, while the first keeps its cap.
  MjpegReader fast(server.port(), "/stream.mjpg");
  ASSERT_TRUE(fast.header());
  ASSERT_TRUE(fast.part());
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 15; ++i) ASSERT_TRUE(fast.part());
  const double fast_fps =
      15.0 / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(fast_fps, 15.0);
  EXPECT_LT(fast_fps, 36.0);
  ASSERT_TRUE(slow.part());

  m = get(server.port(), "/metrics").body();
  EXPECT_EQ(metric(m, "irpos_dashboard_clients{kind=\"mjpeg\"}"), 2);
  // Encoded once per frame for both clients, at most at the fastest client's rate.
  const double encoded = metric(m, "irpos_dashboard_jpegs_encoded_total");
  EXPECT_GT(encoded, 0);
  EXPECT_LT(encoded, static_cast<double>(server.published()) / 2);
}

// A snapshot waits up to snapshot_wait (2 s) for a frame to be encoded, then answers 503: the
// first request, before any frame, must be 503; once frames come, one is 200. The second request
// is repeated while it is 503 (at most 30 times): under a sanitizer on a loaded machine the
// first JPEG may take longer than 2 s, and the test is about the answer, not the encoder's speed.
TEST(DashboardServer, SnapshotIsAJpegOfTheFrame) {
  Server server(fastOptions());
  EXPECT_EQ(get(server.port(), "/snapshot.jpg").result_int(), 503);  // no frame at all yet
  server.startPublishing();
  auto res = get(server.port(), "/snapshot.jpg");
  for (int retry = 0; retry < 30 && res.result_int() == 503; ++retry) {
    res = get(server.port(), "/snapshot.jpg");
  }
  ASSERT_EQ(res.result_int(), 200);
  EXPECT_EQ(res[http::field::content_type], "image/jpeg");
  const std::vector<unsigned char> bytes(res.body().begin(), res.body().end());
  const cv::Mat image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 752);
  EXPECT_EQ(image.rows, 480);
}

TEST(DashboardServer, WebSocketSendsHelloStatusAndThePublishedFixes) {
  Server server(fastOptions());
  WsReader ws(server.port());
  ASSERT_FALSE(ws.handshakeError()) << ws.handshakeError().message();
  const auto hello = ws.next();
  ASSERT_TRUE(hello);
  EXPECT_EQ((*hello)["type"], "hello");
  EXPECT_EQ((*hello)["version"], "0.1.0");
  EXPECT_EQ((*hello)["source"], "sim:figure_eight");
  EXPECT_EQ((*hello)["simulator"], true);
  EXPECT_EQ((*hello)["camera"]["width"], 752);
  EXPECT_EQ((*hello)["camera"]["height"], 480);
  EXPECT_EQ((*hello)["tripod"]["leds_m"].size(), 3u);
  EXPECT_EQ((*hello)["volume"]["min_m"].size(), 3u);
  ASSERT_TRUE(ws.nextOf("status"));

  server.startPublishing();
  std::uint64_t last_seq = 0;
  for (int i = 0; i < 40; ++i) {
    const auto fix = ws.nextOf("fix");
    ASSERT_TRUE(fix);
    const auto seq = (*fix)["seq"].get<std::uint64_t>();
    EXPECT_GT(seq, last_seq);
    last_seq = seq;
    EXPECT_LE(seq, server.published());
    const Eigen::Vector3d p = positionOf(seq);  // what was published with this seq
    EXPECT_EQ((*fix)["position_m"], nlohmann::json::array({p.x(), p.y(), p.z()}));
    EXPECT_EQ((*fix)["status"], "ok");
    EXPECT_EQ((*fix)["valid"], true);
    EXPECT_EQ((*fix)["image_points_px"][1], nlohmann::json::array({375.0, 230.0}));
    EXPECT_DOUBLE_EQ((*fix)["processing_ms"].get<double>(), 0.3);
    EXPECT_GE((*fix)["latency_ms"].get<double>(), 0.0);
    EXPECT_TRUE((*fix)["truth_m"].is_null());
  }
  // Status keeps coming at the period (200 ms here) while fixes flow.
  const auto status = ws.nextOf("status", 2s);
  ASSERT_TRUE(status);
  EXPECT_EQ((*status)["clients"]["ws"], 1);
  EXPECT_GE((*status)["fix_counts"]["ok"].get<int>(), 40);
}

TEST(DashboardServer, TokenIsRequiredWhenSet) {
  DashboardOptions o = fastOptions();
  o.token = "s3cret";
  Server server(o);
  auto res = get(server.port(), "/");
  EXPECT_EQ(res.result_int(), 401);
  EXPECT_EQ(get(server.port(), "/api/status?token=wrong").result_int(), 401);
  EXPECT_EQ(get(server.port(), "/metrics", "Authorization: Bearer nope\r\n").result_int(), 401);
  res = get(server.port(), "/?token=s3cret");
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_NE(res[http::field::set_cookie].find("irpos_token=s3cret"), std::string::npos);
  EXPECT_EQ(get(server.port(), "/api/status", "Authorization: Bearer s3cret\r\n").result_int(),
            200);
  EXPECT_EQ(get(server.port(), "/app.js", "Cookie: a=1; irpos_token=s3cret\r\n").result_int(), 200);
  WsReader refused(server.port());
  EXPECT_TRUE(refused.handshakeError());
  WsReader allowed(server.port(), "/ws?token=s3cret");
  EXPECT_FALSE(allowed.handshakeError());
}

TEST(DashboardServer, StopsWithinASecondWithClientsConnected) {
  auto server = std::make_unique<Server>(fastOptions());
  server->startPublishing();
  MjpegReader mjpeg(server->port(), "/stream.mjpg");
  ASSERT_TRUE(mjpeg.header());
  ASSERT_TRUE(mjpeg.part());
  WsReader ws(server->port());
  ASSERT_TRUE(ws.next());
  Connection idle(server->port());
  server->stopPublishing();
  const auto t0 = std::chrono::steady_clock::now();
  server->dashboard().stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  server.reset();
}

}  // namespace
}  // namespace irpos::dashboard::test
