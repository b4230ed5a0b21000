// The Foxglove protocol's pure parts: what the server sends, and every kind of bad client message
// named (no socket; server_foxglove_test.cpp has the sessions).
#include "irpos/dashboard/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace irpos::dashboard::foxglove {
namespace {

using nlohmann::json;
using Kind = ClientMessage::Kind;

TEST(FoxgloveProtocol, SubprotocolIsChosenFromTheOfferedList) {
  EXPECT_EQ(chooseSubprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(chooseSubprotocol("foxglove.sdk.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(chooseSubprotocol(" foxglove.sdk.v1 ,\tfoxglove.websocket.v1"),
            "foxglove.websocket.v1");
  EXPECT_EQ(chooseSubprotocol(""), std::nullopt);
  EXPECT_EQ(chooseSubprotocol("foxglove.websocket.v2"), std::nullopt);
  EXPECT_EQ(chooseSubprotocol("xfoxglove.websocket.v1"), std::nullopt);
  EXPECT_EQ(chooseSubprotocol(",,,"), std::nullopt);
}

TEST(FoxgloveProtocol, ServerInfoAndStatusAreTheSpecsFields) {
  const json info = json::parse(serverInfoJson("irpos 1.2", "123"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "irpos 1.2");
  EXPECT_EQ(info["capabilities"], json::array());
  EXPECT_EQ(info["sessionId"], "123");
  const json status = json::parse(statusJson(Level::kWarning, "careful \"here\""));
  EXPECT_EQ(status["op"], "status");
  EXPECT_EQ(status["level"], 1);
  EXPECT_EQ(status["message"], "careful \"here\"");
}

TEST(FoxgloveProtocol, AdvertiseListsEveryChannelOfTheTableWithIdsFromOne) {
  const auto table = channels::channels();
  const json a = json::parse(advertiseJson(table));
  EXPECT_EQ(a["op"], "advertise");
  ASSERT_EQ(a["channels"].size(), table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    const json& c = a["channels"][i];
    EXPECT_EQ(c["id"], i + 1);
    EXPECT_EQ(c["topic"], table[i].topic);
    EXPECT_EQ(c["encoding"], table[i].message_encoding);
    EXPECT_EQ(c["schemaName"], table[i].schema_name);
    EXPECT_EQ(c["schemaEncoding"], table[i].schema_encoding);
    EXPECT_EQ(c["schema"], table[i].schema);
    EXPECT_EQ(channelIndex(c["id"].get<std::uint64_t>(), table.size()), i);
  }
  EXPECT_EQ(channelIndex(0, table.size()), std::nullopt);
  EXPECT_EQ(channelIndex(table.size() + 1, table.size()), std::nullopt);
}

TEST(FoxgloveProtocol, MessageDataHeaderIsLittleEndian) {
  const DataHeader h = messageDataHeader(0x04030201u, 0x0c0b0a0908070605ull);
  const DataHeader expected = {0x01, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06,
                               0x07, 0x08, 0x09, 0x0a, 0x0b, 0x0c};
  EXPECT_EQ(h, expected);
}

TEST(FoxgloveProtocol, SubscribeAndUnsubscribeAreParsed) {
  const ClientMessage s = parseClientMessage(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":4294967295,"channelId":1}]})");
  ASSERT_EQ(s.kind, Kind::kSubscribe) << s.error;
  ASSERT_EQ(s.subscriptions.size(), 2u);
  EXPECT_EQ(s.subscriptions[0], (std::pair<std::uint32_t, std::uint64_t>{0, 3}));
  EXPECT_EQ(s.subscriptions[1].first, 4294967295u);
  const ClientMessage u = parseClientMessage(R"({"op":"unsubscribe","subscriptionIds":[0,7]})");
  ASSERT_EQ(u.kind, Kind::kUnsubscribe) << u.error;
  EXPECT_EQ(u.subscription_ids, (std::vector<std::uint32_t>{0, 7}));
}

// Each bad message: rejected at `level`, its error containing `says`.
struct Bad {
  std::string text;
  Level level;
  std::string says;
};

TEST(FoxgloveProtocol, HostileMessagesAreRejectedByName) {
  const std::vector<Bad> cases = {
      {"", Level::kError, "malformed JSON"},
      {"{\"op\":\"subscribe\"", Level::kError, "malformed JSON (17 bytes)"},
      {std::string(3000, '['), Level::kError, "malformed JSON"},
      {"\xff\xfe", Level::kError, "malformed JSON"},
      {"[1,2]", Level::kError, "must be a JSON object"},
      {"{}", Level::kError, "needs \"op\""},
      {R"({"op":5})", Level::kError, "needs \"op\""},
      {R"({"op":"fly"})", Level::kWarning, "unknown op 'fly' ignored"},
      {R"({"op":")" + std::string(100, 'x') + "\"}", Level::kWarning, "xxxx...'"},
      {R"({"op":"getParameters","parameterNames":[]})", Level::kError, "'getParameters' is not"},
      {R"({"op":"advertise","channels":[]})", Level::kError, "'advertise' is not offered"},
      {R"({"op":"subscribe"})", Level::kError, "\"subscriptions\" must be an array"},
      {R"({"op":"subscribe","subscriptions":{}})", Level::kError, "must be an array"},
      {R"({"op":"subscribe","subscriptions":[5]})", Level::kError,
       "subscriptions[0] must be an object"},
      {R"({"op":"subscribe","subscriptions":[{"channelId":1}]})", Level::kError,
       "subscriptions[0].id must be an integer"},
      {R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", Level::kError,
       "subscriptions[0].id must be an integer in 0..4294967295"},
      {R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})", Level::kError,
       "id must be an integer in 0..4294967295"},
      {R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})", Level::kError,
       "id must be an integer"},
      {R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})", Level::kError,
       "id must be an integer"},
      {R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":-2}]})", Level::kError,
       "subscriptions[0].channelId must be a non-negative integer"},
      {R"({"op":"subscribe","subscriptions":[{"id":1}]})", Level::kError, "channelId"},
      {R"({"op":"unsubscribe"})", Level::kError, "\"subscriptionIds\" must be an array"},
      {R"({"op":"unsubscribe","subscriptionIds":[1,null]})", Level::kError,
       "subscriptionIds[1] must be an integer"},
  };
  for (const Bad& b : cases) {
    const ClientMessage m = parseClientMessage(b.text);
    EXPECT_EQ(m.kind, Kind::kRejected) << b.text;
    EXPECT_EQ(m.level, b.level) << b.text;
    EXPECT_NE(m.error.find(b.says), std::string::npos) << b.text << " -> " << m.error;
  }
}

TEST(FoxgloveProtocol, TooManyIdsInOneMessageAreRefused) {
  json subs = json::array();
  for (std::size_t i = 0; i <= kMaxIdsPerMessage; ++i)
    subs.push_back({{"id", i}, {"channelId", 1}});
  const ClientMessage m =
      parseClientMessage(json{{"op", "subscribe"}, {"subscriptions", subs}}.dump());
  EXPECT_EQ(m.kind, Kind::kRejected);
  EXPECT_NE(m.error.find("257 subscriptions in one message, at most 256"), std::string::npos)
      << m.error;
  json ids = json::array();
  for (std::size_t i = 0; i <= kMaxIdsPerMessage; ++i) ids.push_back(i);
  EXPECT_EQ(parseClientMessage(json{{"op", "unsubscribe"}, {"subscriptionIds", ids}}.dump()).kind,
            Kind::kRejected);
}

TEST(FoxgloveProtocol, SubscriptionsRefuseUnknownChannelsAndReusedIds) {
  Subscriptions subs(3);
  std::vector<std::size_t> changed;
  auto problems = subs.apply(
      parseClientMessage(
          R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":7,"channelId":2},
             {"id":8,"channelId":1},{"id":9,"channelId":99},{"id":10,"channelId":0},
             {"id":11,"channelId":3}]})"),
      changed);
  EXPECT_EQ(changed, (std::vector<std::size_t>{0, 2}));
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_EQ(problems[0], "subscribe: subscription id 7 is in use (channel 1)");
  EXPECT_EQ(problems[1], "subscribe: channel 1 is already subscribed as 7");
  EXPECT_EQ(problems[2], "subscribe: no channel 99 (channels 1..3)");
  EXPECT_EQ(problems[3], "subscribe: no channel 0 (channels 1..3)");
  EXPECT_EQ(subs.subscription(0), 7u);
  EXPECT_EQ(subs.subscription(1), std::nullopt);
  EXPECT_EQ(subs.subscription(2), 11u);
  EXPECT_EQ(subs.size(), 2u);

  changed.clear();
  problems =
      subs.apply(parseClientMessage(R"({"op":"unsubscribe","subscriptionIds":[7,7,42]})"), changed);
  EXPECT_EQ(changed, (std::vector<std::size_t>{0}));
  EXPECT_EQ(problems, (std::vector<std::string>{"unsubscribe: no subscription 7",
                                                "unsubscribe: no subscription 42"}));
  EXPECT_EQ(subs.subscription(0), std::nullopt);
  // After unsubscribing the id may be used again (the spec allows it).
  changed.clear();
  EXPECT_TRUE(subs.apply(parseClientMessage(
                             R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":2}]})"),
                         changed)
                  .empty());
  EXPECT_EQ(subs.subscription(1), 7u);
}

}  // namespace
}  // namespace irpos::dashboard::foxglove
