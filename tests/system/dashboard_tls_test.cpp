// irpos-service's dashboard over HTTPS (dashboard.tls_cert / tls_key from a config file, the
// certificate from scripts/irpos-keystore create-tls-cert): the API and the WebSocket over TLS
// with the token, a plain request redirected; the token never in a log line, over TLS or
// plain HTTP, whatever the requests carried; a bad certificate or key: exit 2 naming it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "irpos/testing/child_process.hpp"
#include "irpos/testing/dds_reader.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "logged_service.hpp"
#include "test_tls_client.hpp"

namespace irpos::testing {
namespace {

using namespace irpos::dashboard::test;
namespace fs = std::filesystem;

constexpr const char* kToken = "Tk-9f3a7c1e5b2d";
constexpr const char* kWrongToken = "Wr-4d8e2a6c0f1b";

ChildProcess startWithConfig(const TempDir& dir, const fs::path& log, const std::string& yaml) {
  const std::string xml = writeFile(dir.path() / "loopback.xml", loopbackProfileXml());
  const std::string config = writeFile(dir.path() / "irpos.yaml", yaml);
  return startLogged(log, IRPOS_SERVICE_EXE,
                     {"--config", config, "--source", "sim:figure_eight", "--domain-id",
                      std::to_string(testDomain()), "--xml-profiles", xml, "--dashboard-port", "0",
                      "--log-level", "debug"});
}

std::string request(const std::string& target, const std::string& headers = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + headers +
         "Connection: close\r\n\r\n";
}

TEST(DashboardTlsService, ServesHttpsAndNeverLogsTheToken) {
  TempDir dir;
  const TlsFiles tls;
  const auto log = dir.path() / "service.log";
  ChildProcess service =
      startWithConfig(dir, log,
                      "dashboard:\n  token: " + std::string(kToken) +
                          "\n  tls_cert: " + tls.cert() + "\n  tls_key: " + tls.key() + "\n");
  const std::uint16_t port = waitForPort(log, 15s);
  ASSERT_NE(port, 0) << "no listening line in the log:\n" << readLog(log);
  EXPECT_NE(readLog(log).find("dashboard: listening on https://127.0.0.1:"), std::string::npos);

  const std::string token = kToken;
  const auto ok = tlsRequest(port, tls.cert(), request("/api/status?token=" + token));
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->result_int(), 200);
  EXPECT_EQ(nlohmann::json::parse(ok->body())["type"], "status");
  const auto bearer =
      tlsRequest(port, tls.cert(), request("/metrics", "Authorization: Bearer " + token + "\r\n"));
  ASSERT_TRUE(bearer);
  EXPECT_EQ(bearer->result_int(), 200);
  for (const std::string& bad :
       {request("/api/status?token=" + std::string(kWrongToken)),
        request("/api/status", "Authorization: Bearer " + std::string(kWrongToken) + "\r\n"),
        request("/api/status", "Cookie: irpos_token=" + std::string(kWrongToken) + "\r\n")}) {
    const auto refused = tlsRequest(port, tls.cert(), bad);
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->result_int(), 401);
  }
  // The page loaded with ?token= sets a Secure cookie; plain HTTP is redirected (token and all).
  const auto page = tlsRequest(port, tls.cert(), request("/?token=" + token));
  ASSERT_TRUE(page);
  EXPECT_NE(std::string((*page)[http::field::set_cookie]).find("; Secure"), std::string::npos);
  std::string body;
  EXPECT_EQ(rawStatus(port, request("/?token=" + token)), 308);

  WssReader ws(port, tls.cert());  // no token: the upgrade is refused
  EXPECT_EQ(ws.upgradeStatus(), 401);

  stopCleanly(service, log);
  const std::string text = readLog(log);
  EXPECT_EQ(text.find(kToken), std::string::npos) << "the token is in the log:\n" << text;
  EXPECT_EQ(text.find(kWrongToken), std::string::npos) << "a wrong token is in the log:\n" << text;
}

TEST(DashboardTlsService, PlainHttpNeverLogsTheToken) {
  TempDir dir;
  const auto log = dir.path() / "service.log";
  ChildProcess service =
      startWithConfig(dir, log, "dashboard:\n  token: " + std::string(kToken) + "\n");
  const std::uint16_t port = waitForPort(log, 15s);
  ASSERT_NE(port, 0) << readLog(log);
  EXPECT_EQ(rawStatus(port, request("/api/status?token=" + std::string(kToken))), 200);
  EXPECT_EQ(rawStatus(port, request("/api/status?token=" + std::string(kWrongToken))), 401);
  EXPECT_EQ(rawStatus(port, request("/x?token=" + std::string(kWrongToken) + "%00")), 401);
  stopCleanly(service, log);
  const std::string text = readLog(log);
  EXPECT_EQ(text.find(kToken), std::string::npos) << text;
  EXPECT_EQ(text.find(kWrongToken), std::string::npos) << text;
}

TEST(DashboardTlsService, BadCertificateOrKeyExitsTwoNamingIt) {
  TempDir dir;
  const TlsFiles tls;
  const TlsFiles other;
  const std::string garbage =
      writeFile(dir.path() / "garbage.key", "-----BEGIN PRIVATE KEY-----\n");
  const auto expect_exit2 = [&](const std::string& cert, const std::string& key,
                                const std::string& message) {
    const auto log = dir.path() / "bad.log";
    ChildProcess p =
        startWithConfig(dir, log, "dashboard:\n  tls_cert: " + cert + "\n  tls_key: " + key + "\n");
    const auto status = p.waitExit(20s);
    ASSERT_TRUE(status) << "still running\n" << readLog(log);
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 2) << readLog(log);
    EXPECT_NE(readLog(log).find(message), std::string::npos) << "wanted '" << message << "' in\n"
                                                             << readLog(log);
  };
  expect_exit2("/nonexistent/dashboard.crt", tls.key(),
               "config: dashboard.tls_cert: missing file /nonexistent/dashboard.crt");
  expect_exit2(tls.cert(), garbage,
               "config: dashboard.tls_key: cannot read private key " + garbage);
  expect_exit2(tls.cert(), other.key(),
               "config: dashboard.tls_key: private key " + other.key() +
                   " does not belong to certificate " + tls.cert());
}

}  // namespace
}  // namespace irpos::testing
