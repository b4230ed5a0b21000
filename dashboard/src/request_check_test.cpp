// decide() and its parts, on parsed requests (no server): the checks a fuzzer also drives.
#include "irpos/dashboard/request_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace irpos::dashboard {
namespace {

namespace http = boost::beast::http;

Request parse(const std::string& raw) {
  http::request_parser<http::string_body> p;
  boost::beast::error_code ec;
  p.eager(true);
  p.put(boost::asio::buffer(raw), ec);
  EXPECT_FALSE(ec) << raw << ": " << ec.message();
  return p.release();
}

Request get(const std::string& target, const std::string& extra = "") {
  return parse("GET " + target + " HTTP/1.1\r\nHost: x\r\n" + extra + "\r\n");
}

TEST(RequestCheck, RoutesAndTheirErrors) {
  const RequestPolicy open{"", 15};
  EXPECT_EQ(decide(get("/"), open).route, Route::kStatic);
  EXPECT_EQ(decide(get("/api/status"), open).route, Route::kStatus);
  EXPECT_EQ(decide(get("/metrics"), open).route, Route::kMetrics);
  EXPECT_EQ(decide(get("/snapshot.jpg"), open).route, Route::kSnapshot);
  EXPECT_EQ(decide(get("/ws"), open).status, http::status::upgrade_required);
  const auto post = parse("POST /api/status HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n");
  EXPECT_EQ(decide(post, open).status, http::status::method_not_allowed);
  const auto bad = parse("DELETE /%2e%2e/x HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(decide(bad, open).status, http::status::bad_request);
  const RequestPolicy guarded{"secret", 15};
  EXPECT_EQ(decide(get("/"), guarded).status, http::status::unauthorized);
  EXPECT_EQ(decide(get("/?token=secret"), guarded).auth, Auth::kQuery);
  EXPECT_EQ(decide(get("/", "Authorization: Bearer secret\r\n"), guarded).route, Route::kStatic);
}

TEST(RequestCheck, FoxgloveNeedsAnUpgradeOfferingItsSubprotocol) {
  const RequestPolicy open{"", 15};
  const std::string upgrade =
      "Connection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n";
  EXPECT_EQ(decide(get("/foxglove"), open).status, http::status::upgrade_required);
  const Decision none = decide(get("/foxglove", upgrade), open);
  EXPECT_EQ(none.status, http::status::bad_request);
  EXPECT_NE(none.message.find("foxglove.websocket.v1"), std::string::npos) << none.message;
  const Decision other =
      decide(get("/foxglove", upgrade + "Sec-WebSocket-Protocol: mqtt\r\n"), open);
  EXPECT_EQ(other.status, http::status::bad_request);
  EXPECT_NE(other.message.find("'mqtt'"), std::string::npos) << other.message;
  const Decision v1 = decide(
      get("/foxglove", upgrade + "Sec-WebSocket-Protocol: x, foxglove.websocket.v1\r\n"), open);
  EXPECT_EQ(v1.route, Route::kFoxglove);
  EXPECT_EQ(v1.subprotocol, "foxglove.websocket.v1");
  // Newer clients offer foxglove.sdk.v1 first; v1 is what this server is written to.
  const Decision sdk =
      decide(get("/foxglove", upgrade + "Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n"), open);
  EXPECT_EQ(sdk.route, Route::kFoxglove);
  EXPECT_EQ(sdk.subprotocol, "foxglove.sdk.v1");
  EXPECT_EQ(decide(get("/foxglove", upgrade + "Sec-WebSocket-Protocol: foxglove.sdk.v1, "
                                              "foxglove.websocket.v1\r\n"),
                   open)
                .subprotocol,
            "foxglove.websocket.v1");
  // The token rule of /ws: ?token= (what Foxglove's URL can carry) or the header.
  const RequestPolicy guarded{"secret", 15};
  const std::string fox = upgrade + "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n";
  EXPECT_EQ(decide(get("/foxglove", fox), guarded).status, http::status::unauthorized);
  EXPECT_EQ(decide(get("/foxglove?token=secret", fox), guarded).route, Route::kFoxglove);
}

TEST(RequestCheck, TransferEncodingOtherThanChunkedIsRefused) {
  const RequestPolicy open{"", 15};
  EXPECT_EQ(decide(get("/", "Transfer-Encoding: gzip\r\n"), open).status,
            http::status::bad_request);
  EXPECT_EQ(decide(get("/", "Transfer-Encoding: chunked, gzip\r\n"), open).status,
            http::status::bad_request);
  EXPECT_EQ(
      decide(parse("GET / HTTP/1.1\r\nTransfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n"), open)
          .status,
      http::status::not_implemented);
  EXPECT_EQ(
      decide(parse("GET / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"), open).route,
      Route::kStatic);
}

TEST(RequestCheck, WebSocketKey) {
  EXPECT_TRUE(isWebSocketKey("dGhlIHNhbXBsZSBub25jZQ=="));
  EXPECT_TRUE(isWebSocketKey("AAAAAAAAAAAAAAAAAAAAAA=="));
  for (const char* bad :
       {"", "abc", "dGhlIHNhbXBsZSBub25jZQ", "dGhlIHNhbXBsZSBub25jZR==",
        "dGhlIHNhbXBsZSBub25jZQ===", "dGhlIHNhbXBsZSBub25j*Q==", "dGhlIHNhbXBsZSBub25jZQ=A"}) {
    EXPECT_FALSE(isWebSocketKey(bad)) << bad;
  }
}

TEST(RequestCheck, FpsIsParsedStrictlyAndClamped) {
  EXPECT_EQ(parseFps("5", 15), 5.0);
  EXPECT_EQ(parseFps("2.5", 15), 2.5);
  EXPECT_EQ(parseFps("1e300", 15), 15.0);
  EXPECT_EQ(parseFps("1e-300", 15), kMinFps);
  EXPECT_EQ(parseFps("0.01", 15), kMinFps);
  for (const char* bad : {"", "0", "-1", "nan", "inf", "-inf", "infinity", "1e400", "1e-400",
                          "0x10", " 5", "5 ", "5fps", "1e", "--1"}) {
    EXPECT_FALSE(parseFps(bad, 15)) << bad;
  }
  const auto d = decide(get("/stream.mjpg?fps=1e-300"), {"", 15});
  EXPECT_EQ(d.route, Route::kMjpeg);
  EXPECT_EQ(d.fps, kMinFps);
  EXPECT_EQ(decide(get("/stream.mjpg"), {"", 15}).fps, 15.0);
  EXPECT_EQ(decide(get("/stream.mjpg?fps=nan"), {"", 15}).status, http::status::bad_request);
}

}  // namespace
}  // namespace irpos::dashboard
