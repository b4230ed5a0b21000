// /foxglove on a real Dashboard (ephemeral port, synthetic frames): the handshake and what a
// Foxglove client is sent, subscriptions, the image only while subscribed, hostile clients and a
// slow one.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "irpos/channels/channels.hpp"
#include "sensor_msgs/msg/CompressedImage.h"
#include "test_server.hpp"

namespace irpos::dashboard {
namespace {

using namespace test;
using nlohmann::json;

std::uint32_t channelOf(const std::string& topic) {
  const auto table = channels::channels();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].topic == topic) return static_cast<std::uint32_t>(i + 1);
  }
  ADD_FAILURE() << "no channel " << topic;
  return 0;
}

std::string subscribe(std::uint32_t id, std::uint32_t channel) {
  return json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}
      .dump();
}

// A Message Data frame taken apart.
struct Data {
  std::uint32_t subscription = 0;
  std::uint64_t stamp_ns = 0;
  std::vector<std::uint8_t> payload;
};

std::optional<Data> dataOf(const FoxgloveReader::Message& m) {
  if (m.text || m.data.size() < 13 || m.data[0] != 0x01) return std::nullopt;
  Data d;
  std::memcpy(&d.subscription, m.data.data() + 1, 4);  // little-endian, as this host
  std::memcpy(&d.stamp_ns, m.data.data() + 5, 8);
  d.payload.assign(m.data.begin() + 13, m.data.end());
  return d;
}

// The next data frame, skipping text messages.
std::optional<Data> nextData(FoxgloveReader& fox, std::chrono::milliseconds timeout = 5s) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    const auto m = fox.next(timeout);
    if (!m) return std::nullopt;
    if (auto d = dataOf(*m)) return d;
  }
  return std::nullopt;
}

template <class Msg>
Msg fromCdr(std::vector<std::uint8_t> bytes) {
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(bytes.data()), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.read_encapsulation();
  Msg m;
  m.deserialize(cdr);
  return m;
}

TEST(DashboardFoxglove, HandshakeSendsServerInfoAndAdvertisesTheTable) {
  Server server(fastOptions());
  FoxgloveReader fox(server.port());
  ASSERT_FALSE(fox.handshakeError()) << fox.handshakeError().message();
  EXPECT_EQ(fox.subprotocol(), "foxglove.websocket.v1");
  const auto info = fox.next();
  ASSERT_TRUE(info && info->text);
  EXPECT_EQ(info->json["op"], "serverInfo");
  EXPECT_EQ(info->json["name"], "irpos 0.1.0");
  const auto advertise = fox.next();
  ASSERT_TRUE(advertise && advertise->text);
  EXPECT_EQ(advertise->json["op"], "advertise");
  ASSERT_EQ(advertise->json["channels"].size(), channels::channels().size());
  EXPECT_EQ(advertise->json["channels"][1]["topic"], "/irpos/pose_cov");

  // The newer clients' subprotocol name.
  FoxgloveReader sdk(server.port(), "/foxglove", "foxglove.sdk.v1");
  ASSERT_FALSE(sdk.handshakeError()) << sdk.handshakeError().message();
  EXPECT_EQ(sdk.subprotocol(), "foxglove.sdk.v1");
  // None offered: refused (400), as a plain /ws client on /foxglove would be.
  FoxgloveReader none(server.port(), "/foxglove", "graphql-ws");
  EXPECT_TRUE(none.handshakeError());
}

TEST(DashboardFoxglove, SubscribedPoseIsTheFixAndStopsAfterUnsubscribe) {
  Server server(fastOptions());
  FoxgloveReader fox(server.port());
  ASSERT_TRUE(fox.nextOp("advertise"));
  server.startPublishing();
  ASSERT_FALSE(fox.send(subscribe(42, channelOf("/irpos/pose_cov"))));
  for (int i = 0; i < 20; ++i) {
    const auto d = nextData(fox);
    ASSERT_TRUE(d) << fox.error().message();
    EXPECT_EQ(d->subscription, 42u);
    const auto m = fromCdr<geometry_msgs::msg::PoseWithCovarianceStamped>(d->payload);
    EXPECT_EQ(m.header().frame_id(), "irpos_tripod");
    // The data frame's timestamp is the header's: the capture time.
    EXPECT_EQ(static_cast<std::uint64_t>(m.header().stamp().sec()) * 1'000'000'000ull +
                  m.header().stamp().nanosec(),
              d->stamp_ns);
    const auto& p = m.pose().pose().position();
    const Eigen::Vector3d expected = positionOf(static_cast<std::uint64_t>(p.x() * 100.0 + 0.5));
    EXPECT_EQ(p.x(), expected.x());
    EXPECT_EQ(p.y(), expected.y());
    EXPECT_EQ(p.z(), expected.z());
  }
  ASSERT_FALSE(fox.send(R"({"op":"unsubscribe","subscriptionIds":[42]})"));
  // What was on its way when the unsubscribe came may still arrive; then nothing.
  while (nextData(fox, 300ms)) {
  }
  EXPECT_FALSE(nextData(fox, 1s)) << "data after unsubscribe";
  const auto metrics = get(server.port(), "/metrics").body();
  EXPECT_EQ(metric(metrics, "irpos_dashboard_clients{kind=\"foxglove\"}"), 1);
}

TEST(DashboardFoxglove, ImageIsTheAnnotatedJpegOnlyWhileSubscribed) {
  Server server(fastOptions());
  server.startPublishing();
  FoxgloveReader fox(server.port());
  ASSERT_TRUE(fox.nextOp("advertise"));
  std::this_thread::sleep_for(300ms);
  auto metrics = get(server.port(), "/metrics").body();
  EXPECT_EQ(metric(metrics, "irpos_dashboard_jpegs_encoded_total"), 0) << "encoded unwatched";
  ASSERT_FALSE(fox.send(subscribe(1, channelOf("/irpos/camera/image/compressed"))));
  const auto d = nextData(fox);
  ASSERT_TRUE(d) << fox.error().message();
  const auto m = fromCdr<sensor_msgs::msg::CompressedImage>(d->payload);
  EXPECT_EQ(m.format(), "jpeg");
  EXPECT_EQ(m.header().frame_id(), "irpos_camera");
  const cv::Mat image = cv::imdecode(m.data(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(image.cols, 752);
  EXPECT_EQ(image.rows, 480);
  ASSERT_FALSE(fox.send(R"({"op":"unsubscribe","subscriptionIds":[1]})"));
  while (nextData(fox, 300ms)) {
  }
  metrics = get(server.port(), "/metrics").body();
  const double encoded = metric(metrics, "irpos_dashboard_jpegs_encoded_total");
  std::this_thread::sleep_for(500ms);
  metrics = get(server.port(), "/metrics").body();
  EXPECT_EQ(metric(metrics, "irpos_dashboard_jpegs_encoded_total"), encoded)
      << "the encoder kept running after the last subscriber left";
}

TEST(DashboardFoxglove, FixAndStatusJsonAreTheDashboardsMessagesAndTheSiteMapIsLatched) {
  Server server(fastOptions());
  FoxgloveReader fox(server.port());
  ASSERT_TRUE(fox.nextOp("advertise"));
  server.startPublishing();
  const json subs = {{"op", "subscribe"},
                     {"subscriptions",
                      {{{"id", 1}, {"channelId", channelOf("/irpos/fix_json")}},
                       {{"id", 2}, {"channelId", channelOf("/irpos/status_json")}},
                       {{"id", 3}, {"channelId", channelOf("/irpos/site_map")}}}}};
  ASSERT_FALSE(fox.send(subs.dump()));
  bool fix = false;
  bool status = false;
  bool site = false;
  for (int i = 0; i < 200 && !(fix && status && site); ++i) {
    const auto d = nextData(fox);
    ASSERT_TRUE(d);
    const json j = json::parse(d->payload.begin(), d->payload.end());
    if (d->subscription == 1) {
      EXPECT_EQ(j["type"], "fix");
      EXPECT_EQ(j["stamp_ns"].get<std::uint64_t>(), d->stamp_ns);
      fix = true;
    } else if (d->subscription == 2) {
      EXPECT_EQ(j["type"], "status");
      EXPECT_EQ(j["clients"]["foxglove"], 1);
      status = true;
    } else if (d->subscription == 3) {
      // The test scene's context is a default config's: the one tripod as set 0.
      ASSERT_EQ(j["entities"].size(), 1u);
      EXPECT_EQ(j["entities"][0]["id"], "led_set_0");
      site = true;
    }
  }
  EXPECT_TRUE(fix && status && site) << fix << status << site;
}

TEST(DashboardFoxglove, HostileMessagesGetAStatusAndTheSessionGoesOn) {
  Server server(fastOptions());
  FoxgloveReader fox(server.port());
  ASSERT_TRUE(fox.nextOp("advertise"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{not json", "malformed JSON"},
      {R"({"op":"explode"})", "unknown op 'explode'"},
      {R"({"op":"setParameters","parameters":[]})", "is not offered"},
      {subscribe(1, 999), "no channel 999"},
      {subscribe(1, 1), ""},  // fine
      {subscribe(1, 2), "subscription id 1 is in use"},
      {subscribe(5, 1), "channel 1 is already subscribed as 1"},
      {R"({"op":"unsubscribe","subscriptionIds":[77]})", "no subscription 77"},
  };
  for (const auto& [text, says] : cases) {
    ASSERT_FALSE(fox.send(text)) << text;
    if (says.empty()) continue;
    const auto status = fox.nextOp("status");
    ASSERT_TRUE(status) << text;
    EXPECT_NE((*status)["message"].get<std::string>().find(says), std::string::npos)
        << text << " -> " << (*status)["message"];
  }
  ASSERT_FALSE(fox.send("\x01\x00\x00\x00\x00", true));
  const auto binary = fox.nextOp("status");
  ASSERT_TRUE(binary);
  EXPECT_EQ((*binary)["level"], 2);
  EXPECT_NE((*binary)["message"].get<std::string>().find("binary messages are not accepted"),
            std::string::npos);
  // Still served: its subscription (channel 1, the image) delivers.
  server.startPublishing();
  EXPECT_TRUE(nextData(fox));
  const auto metrics = get(server.port(), "/metrics").body();
  EXPECT_EQ(metric(metrics, "irpos_dashboard_foxglove_requests_rejected_total"), 8);
}

TEST(DashboardFoxglove, OversizedMessageIsClosedAsTooBigAndOthersAreServed) {
  DashboardOptions o = fastOptions();
  o.ws_message_limit = 4096;
  Server server(o);
  FoxgloveReader fox(server.port());
  ASSERT_TRUE(fox.nextOp("advertise"));
  // Just over the limit: the whole frame is in the socket before the server reads its header.
  ASSERT_FALSE(fox.send(std::string(5000, ' ')));
  while (fox.next(2s)) {
  }
  EXPECT_EQ(fox.error(), websocket::error::closed) << fox.error().message();
  EXPECT_EQ(fox.closeReason().code, websocket::close_code::too_big);
  FoxgloveReader next(server.port());
  EXPECT_TRUE(next.nextOp("advertise"));
}

// A client that stops reading with a small receive window, then reads again: it is handed the
// pose that is latest when it has room, not the queue of the second it was away (100 fixes).
TEST(DashboardFoxglove, SlowClientGetsTheLatestPoseNotABacklog) {
  DashboardOptions o = fastOptions();
  o.socket_send_buffer = 8192;
  Server server(o, 10ms);  // 100 fixes/s
  FoxgloveReader fox(server.port(), "/foxglove", "foxglove.websocket.v1", 4096);
  ASSERT_TRUE(fox.nextOp("advertise"));
  server.startPublishing();
  ASSERT_FALSE(fox.send(subscribe(3, channelOf("/irpos/pose_cov"))));
  ASSERT_TRUE(nextData(fox));
  std::this_thread::sleep_for(1s);  // not reading
  const auto resumed = std::chrono::system_clock::now().time_since_epoch();
  const auto resumed_ns = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(resumed).count());
  int stale = 0;  // messages older than the pause's last 100 ms
  for (;;) {
    const auto d = nextData(fox);
    ASSERT_TRUE(d);
    if (d->stamp_ns + 100'000'000ull >= resumed_ns) break;
    ++stale;
  }
  // The socket buffers hold a few (4 kB window, 8 kB send buffer: ~30 of 373 bytes); a queue
  // would hold the ~90 of the pause.
  EXPECT_LT(stale, 45);
  const auto metrics = get(server.port(), "/metrics").body();
  EXPECT_GT(metric(metrics, "irpos_dashboard_foxglove_messages_dropped_total"), 30);
}

}  // namespace
}  // namespace irpos::dashboard
