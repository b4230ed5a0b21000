#include "sinks.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "irpos/common/exit_codes.hpp"
#include "irpos/testing/temp_dir.hpp"

namespace irpos::service {
namespace {

app::ServiceConfig quietConfig() {
  app::ServiceConfig c;
  c.dashboard.enabled = false;
  return c;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(SinkRows, EachOutputHasOneRowWithItsOwnName) {
  std::set<std::string_view> names;
  for (const SinkRow& row : sinkRows()) {
    EXPECT_TRUE(names.insert(row.name).second) << "two rows named " << row.name;
    EXPECT_NE(row.wanted, nullptr) << row.name;
    EXPECT_NE(row.open, nullptr) << row.name;
  }
  EXPECT_EQ(names, (std::set<std::string_view>{"dashboard", "record", "record-mcap"}));
}

TEST(SinkRows, AConfigThatAsksForNoOutputOpensNone) {
  const app::ServiceConfig config = quietConfig();
  const vision::CameraModel camera = app::resolveCamera(config);
  EXPECT_TRUE(openSinks({config, camera, nullptr, nullptr, "test"}).empty());
}

// Both recorders are opened in table order, take a frame each, and leave complete files at
// close(): the replay folder's frames.csv row, the MCAP file's closing magic.
TEST(SinkRows, TheRecordersWriteTheirFilesAndFinishThemAtClose) {
  testing::TempDir dir;
  app::ServiceConfig config = quietConfig();
  config.record.dir = dir / "replay";
  config.record.mcap = dir / "flight.mcap";
  const vision::CameraModel camera = app::resolveCamera(config);
  auto opened = openSinks({config, camera, nullptr, nullptr, "test"});
  ASSERT_EQ(opened.size(), 2U);

  const cv::Mat image(camera.height_px, camera.width_px, CV_8UC1, cv::Scalar(10));
  vision::Fix fix;
  const std::vector<vision::Blob> blobs;
  for (const auto& o : opened) o->sink().publish({image, fix, blobs, 1'700'000'000'000'000'000});
  for (const auto& o : opened) o->close();

  const std::string frames = readFile(dir / "replay/frames.csv");
  EXPECT_EQ(std::count(frames.begin(), frames.end(), '\n'), 2) << frames;  // header + 1 frame
  const std::string mcap = readFile(dir / "flight.mcap");
  const std::string magic = "\x89MCAP0\r\n";
  ASSERT_GT(mcap.size(), 2 * magic.size());
  EXPECT_EQ(mcap.substr(0, magic.size()), magic);
  EXPECT_EQ(mcap.substr(mcap.size() - magic.size()), magic) << "no footer: not finished";
}

// A port another process holds is the system's problem (exit 1) and the message says what to
// do; a TLS key that is not one is the configuration's (exit 2), named by its key.
TEST(SinkRows, ADashboardThatCannotOpenSaysWhyWithItsExitCode) {
  const int held = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(held, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(held, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(held, 1), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(::getsockname(held, reinterpret_cast<sockaddr*>(&a), &len), 0);

  app::ServiceConfig config;
  config.dashboard.port = ntohs(a.sin_port);
  const vision::CameraModel camera = app::resolveCamera(config);
  try {
    openSinks({config, camera, nullptr, nullptr, "test"});
    ADD_FAILURE() << "the dashboard opened on a port in use";
  } catch (const SinkError& e) {
    EXPECT_EQ(e.exit_code, 1);
    EXPECT_NE(std::string(e.what()).find("--dashboard-port"), std::string::npos) << e.what();
  }
  ::close(held);

  testing::TempDir dir;
  std::ofstream(dir / "key.pem") << "not a key\n";
  std::ofstream(dir / "cert.pem") << "not a certificate\n";
  config.dashboard.port = 0;
  config.dashboard.tls_cert = dir / "cert.pem";
  config.dashboard.tls_key = dir / "key.pem";
  try {
    openSinks({config, camera, nullptr, nullptr, "test"});
    ADD_FAILURE() << "the dashboard opened with a bad TLS key";
  } catch (const SinkError& e) {
    EXPECT_EQ(e.exit_code, common::kExitBadConfig);
    EXPECT_NE(std::string(e.what()).find("config: dashboard.tls_"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace irpos::service
