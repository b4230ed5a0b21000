// Connections as a hostile client holds them (issue 17): idle and trickling connections,
// reconnecting floods, error answers that must close, protocol laxness.
#include <gtest/gtest.h>

#include "hostile_client.hpp"
#include "test_server.hpp"

namespace irpos::dashboard::test {
namespace {

std::string request(const std::string& method, const std::string& target,
                    const std::string& extra = "") {
  return method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra + "\r\n";
}

const std::string kBearer = "Authorization: Bearer secret\r\n";

DashboardOptions withToken() {
  DashboardOptions o;
  o.token = "secret";
  return o;
}

// As many idle connections as there are client slots (and more from other addresses) do not
// lock out a client that sends its request: they never had a slot.
TEST(DashboardHostile, IdleConnectionsDoNotLockOutClients) {
  Server server(withToken());
  std::vector<std::unique_ptr<IdleSocket>> idle;
  for (const char* from : {"127.0.0.1", "127.0.0.2", "127.0.0.3"}) {
    for (int i = 0; i < 16; ++i) {
      idle.push_back(std::make_unique<IdleSocket>(server.port(), from));
      ASSERT_TRUE(idle.back()->connected());
    }
  }
  std::this_thread::sleep_for(300ms);  // all accepted
  EXPECT_EQ(get(server.port(), "/api/status", kBearer).result_int(), 200);
  EXPECT_EQ(rawStatus(server.port(), request("GET", "/api/status")), 401);
  WsReader ws(server.port(), "/ws?token=secret");
  EXPECT_FALSE(ws.handshakeError());
}

// A client trickling its request head a byte at a time is closed at the header deadline
// (5 s for the whole head), not kept until the 30 s idle timeout.
TEST(DashboardHostile, TricklingClientIsClosedAtTheHeaderDeadline) {
  Server server;
  Connection slow(server.port());
  const auto start = std::chrono::steady_clock::now();
  ASSERT_FALSE(slow.write("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: "));
  bool closed = false;
  while (!closed && std::chrono::steady_clock::now() - start < 9s) {
    closed = slow.write("a", 1s) || slow.closedWithin(500ms);
  }
  const double after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(closed) << "still open after " << after_s << " s";
  EXPECT_GT(after_s, 4.0);
  EXPECT_LT(after_s, 7.5);
  EXPECT_GE(
      metric(get(server.port(), "/metrics").body(), "irpos_dashboard_clients_timed_out_total"), 1);
}

// Idle connections re-opened as soon as the server closes them, from the client's own address
// and from another: every request of a real client is still answered.
TEST(DashboardHostile, ReconnectingIdleConnectionsDoNotLockOutClients) {
  Server server(withToken());
  std::atomic<bool> attacking{true};
  std::atomic<int> reconnects{0};
  std::thread attacker([&] {
    std::vector<std::unique_ptr<IdleSocket>> held;
    for (const char* from : {"127.0.0.1", "127.0.0.2"}) {
      for (int i = 0; i < 16; ++i)
        held.push_back(std::make_unique<IdleSocket>(server.port(), from));
    }
    while (attacking) {
      for (std::size_t i = 0; i < held.size(); ++i) {
        if (!held[i]->closedByServer()) continue;
        held[i] = std::make_unique<IdleSocket>(server.port(), i < 16 ? "127.0.0.1" : "127.0.0.2");
        ++reconnects;
      }
      std::this_thread::sleep_for(5ms);
    }
  });
  std::this_thread::sleep_for(300ms);
  int answered = 0;
  for (int i = 0; i < 30; ++i) {
    const int status = rawStatus(server.port(), request("GET", "/api/status", kBearer));
    EXPECT_EQ(status, 200) << "request " << i;
    answered += status == 200;
    std::this_thread::sleep_for(50ms);
  }
  attacking = false;
  attacker.join();
  std::printf("%d of 30 answered while the idle connections were re-opened %d times\n", answered,
              reconnects.load());
}

// Every error answer says "Connection: close" and closes, with or without the client asking.
TEST(DashboardHostile, ErrorAnswersCloseTheConnection) {
  Server plain;
  Server guarded(withToken());
  struct Case {
    std::uint16_t port;
    std::string raw;
    int status;
  };
  const std::vector<Case> cases{
      {plain.port(), request("GET", "/no/such/page"), 404},
      {plain.port(), request("GET", "/no/such/page", "Connection: close\r\n"), 404},
      {plain.port(), request("DELETE", "/index.html"), 405},
      {plain.port(), request("GET", "/stream.mjpg?fps=abc"), 400},
      {plain.port(), request("GET", "/%2e%2e/x"), 400},
      {plain.port(), request("GET", "/ws"), 426},
      {guarded.port(), request("GET", "/api/status"), 401},
      {guarded.port(), request("GET", "/api/status", "Connection: close\r\n"), 401},
  };
  for (const auto& c : cases) {
    Connection conn(c.port);
    ASSERT_FALSE(conn.write(c.raw));
    Response res;
    ASSERT_FALSE(conn.read(res)) << c.raw;
    EXPECT_EQ(res.result_int(), c.status) << c.raw;
    EXPECT_EQ(res[http::field::connection], "close") << c.raw;
    EXPECT_TRUE(conn.closedWithin(1s)) << c.raw << " left the connection open";
  }
  // A good answer keeps the connection unless asked to close.
  Connection keep(plain.port());
  ASSERT_FALSE(keep.write(request("GET", "/")));
  Response res;
  ASSERT_FALSE(keep.read(res));
  EXPECT_EQ(res.result_int(), 200);
  EXPECT_FALSE(keep.closedWithin(300ms));
}

TEST(DashboardHostile, TransferCodingsOtherThanChunkedAreRefused) {
  Server server;
  EXPECT_EQ(rawStatus(server.port(), request("GET", "/", "Transfer-Encoding: gzip\r\n")), 400);
  EXPECT_EQ(rawStatus(server.port(), request("POST", "/", "Transfer-Encoding: gzip\r\n")), 400);
  EXPECT_EQ(rawStatus(server.port(),
                      request("GET", "/", "Transfer-Encoding: gzip, chunked\r\n") + "0\r\n\r\n"),
            501);
  // Plain chunked is HTTP/1.1 and reaches the routing (a body on GET / is ignored).
  EXPECT_EQ(
      rawStatus(server.port(), request("GET", "/", "Transfer-Encoding: chunked\r\n") + "0\r\n\r\n"),
      200);
}

TEST(DashboardHostile, WebSocketKeyMustBeABase64Nonce) {
  Server server;
  for (const std::string key : {"", "abc", "dGhlIHNhbXBsZSBub25jZQ", "dGhlIHNhbXBsZSBub25jZR==",
                                "!GhlIHNhbXBsZSBub25jZQ==", "dGhlIHNhbXBsZSBub25jZQ==="}) {
    EXPECT_EQ(rawStatus(server.port(), wsUpgrade(key)), 400) << "key '" << key << "'";
  }
  EXPECT_EQ(rawStatus(server.port(), wsUpgrade()), 101);
}

TEST(DashboardHostile, FpsThatIsNotAFiniteNumberIsRefused) {
  Server server;
  for (const std::string fps : {"nan", "NaN", "inf", "-inf", "infinity", "-1", "0", "1e400", "0x10",
                                "%205", "5%20", "", "1e-400"}) {
    EXPECT_EQ(rawStatus(server.port(), request("GET", "/stream.mjpg?fps=" + fps)), 400)
        << "fps '" << fps << "'";
  }
}

// ?fps= far outside the range is clamped into it: huge to max_fps, tiny to the minimum
// (0.1 frames/s), with no overflow on the way (1 / 1e-300 s does not fit a clock duration).
TEST(DashboardHostile, FpsFarOutOfRangeIsClamped) {
  DashboardOptions o;
  o.max_fps = 20;
  Server server(o, 5ms);
  server.startPublishing();
  {
    MjpegReader huge(server.port(), "/stream.mjpg?fps=1e300");
    ASSERT_TRUE(huge.header());
    ASSERT_TRUE(huge.part());
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(huge.part());
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_GT(s, 0.4) << "10 parts faster than max_fps 20";
  }
  MjpegReader tiny(server.port(), "/stream.mjpg?fps=1e-300");
  ASSERT_TRUE(tiny.header());
  ASSERT_TRUE(tiny.part());  // the latest frame at once
  EXPECT_FALSE(tiny.connection().readUntil("--irposframe", 2s))
      << "a second part within 2 s at fps=1e-300";
}

}  // namespace
}  // namespace irpos::dashboard::test
