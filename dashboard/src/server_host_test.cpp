// DNS rebinding and cross-site WebSockets through real HTTP on 127.0.0.1: a foreign Host or
// Origin gets 403 before the token is even looked at; the dashboard's own names still work.
#include <gtest/gtest.h>

#include "test_server.hpp"

namespace irpos::dashboard::test {
namespace {

std::string request(const std::string& target, const std::string& headers) {
  return "GET " + target + " HTTP/1.1\r\n" + headers + "Connection: close\r\n\r\n";
}

std::string upgrade(const std::string& host, const std::string& origin) {
  return "GET /ws HTTP/1.1\r\nHost: " + host +
         "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
         (origin.empty() ? "" : "Origin: " + origin + "\r\n") + "\r\n";
}

// The status line's code of a response that may be a 101 (rawStatus reads a whole response).
int upgradeStatus(std::uint16_t port, const std::string& raw) {
  Connection c(port);
  if (c.write(raw)) return 0;
  const auto head = c.readUntil("\r\n");
  if (!head || head->size() < 12) return 0;
  return std::stoi(head->substr(9, 3));
}

TEST(DashboardHosts, ForeignHostIsRefusedOwnNamesServed) {
  Server server;
  const std::uint16_t port = server.port();
  const std::string p = std::to_string(port);
  std::string body;
  EXPECT_EQ(rawStatus(port, request("/api/status", "Host: evil.example\r\n"), &body), 403);
  EXPECT_NE(body.find("Host: 'evil.example' is not a name of this dashboard"), std::string::npos)
      << body;
  EXPECT_EQ(rawStatus(port, request("/", "Host: evil.example:" + p + "\r\n")), 403);
  EXPECT_EQ(rawStatus(port, request("/", "Host: 127.0.0.1:" + p + "\r\n")), 200);
  EXPECT_EQ(rawStatus(port, request("/api/status", "Host: localhost:" + p + "\r\n")), 200);
  EXPECT_EQ(rawStatus(port, request("/api/status", "Host: [::1]:" + p + "\r\n")), 200);
}

TEST(DashboardHosts, ConfiguredNamesAreServed) {
  DashboardOptions o;
  o.allowed_hosts = {"irpos-lab.local"};
  Server server(o);
  EXPECT_EQ(rawStatus(server.port(), request("/", "Host: irpos-lab.local\r\n")), 200);
  EXPECT_EQ(rawStatus(server.port(), request("/", "Host: other.local\r\n")), 403);
}

TEST(DashboardHosts, CrossOriginWebSocketUpgradeIsRefused) {
  Server server;
  const std::uint16_t port = server.port();
  const std::string self = "127.0.0.1:" + std::to_string(port);
  EXPECT_EQ(upgradeStatus(port, upgrade(self, "http://evil.example")), 403);
  EXPECT_EQ(upgradeStatus(port, upgrade(self, "null")), 403);
  EXPECT_EQ(upgradeStatus(port, upgrade("evil.example", "http://evil.example")), 403);
  EXPECT_EQ(upgradeStatus(port, upgrade(self, "http://" + self)), 101);  // same origin
  EXPECT_EQ(upgradeStatus(port, upgrade(self, "")), 101);                // not a browser: no Origin
  // A cross-site fetch of the API is refused the same way.
  EXPECT_EQ(rawStatus(port, request("/api/status",
                                    "Host: " + self + "\r\nOrigin: https://evil.example\r\n")),
            403);
}

TEST(DashboardHosts, ForeignHostIsRefusedEvenWithTheToken) {
  DashboardOptions o;
  o.token = "s3cret";
  Server server(o);
  EXPECT_EQ(
      rawStatus(server.port(),
                request("/api/status", "Host: evil.example\r\nAuthorization: Bearer s3cret\r\n")),
      403);
  EXPECT_EQ(
      rawStatus(server.port(),
                request("/api/status", "Host: 127.0.0.1\r\nAuthorization: Bearer s3cret\r\n")),
      200);
}

}  // namespace
}  // namespace irpos::dashboard::test
