// HTTPS and WSS (issue #12) through real TLS on 127.0.0.1 with a certificate of the keystore
// tool, verified by the client: the API, the stream and the WebSocket over TLS; a plain request
// on the port redirected (or refused); foreign Host and cross-origin upgrades refused over TLS
// too; a bad certificate or key a named configuration error.
#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include "test_server.hpp"
#include "test_tls_client.hpp"
#include "tls.hpp"

namespace irpos::dashboard::test {
namespace {

std::string request(const std::string& target, const std::string& headers) {
  return "GET " + target + " HTTP/1.1\r\n" + headers + "Connection: close\r\n\r\n";
}

DashboardOptions tlsOptions(const TlsFiles& files) {
  DashboardOptions o;
  o.tls_cert = files.cert();
  o.tls_key = files.key();
  return o;
}

TEST(DashboardTls, ServesTheApiAndThePageOverHttps) {
  const TlsFiles files;
  Server server(tlsOptions(files));
  EXPECT_EQ(server.dashboard().url().rfind("https://127.0.0.1:", 0), 0) << server.dashboard().url();
  const auto res =
      tlsRequest(server.port(), files.cert(), request("/api/status", "Host: 127.0.0.1\r\n"));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->result_int(), 200);
  EXPECT_EQ(nlohmann::json::parse(res->body())["type"], "status");
  const auto page = tlsRequest(server.port(), files.cert(), request("/", "Host: localhost\r\n"));
  ASSERT_TRUE(page);
  EXPECT_EQ(page->result_int(), 200);
  EXPECT_NE(page->body().find("<title>irpos</title>"), std::string::npos);
}

TEST(DashboardTls, KeepAliveRequestsShareOneHandshake) {
  const TlsFiles files;
  Server server(tlsOptions(files));
  TlsConnection c(server.port(), files.cert());
  ASSERT_FALSE(c.handshake());
  for (int i = 0; i < 3; ++i) {
    ASSERT_FALSE(c.write("GET /metrics HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
    Response res;
    ASSERT_FALSE(c.read(res));
    EXPECT_EQ(res.result_int(), 200);
    EXPECT_EQ(metric(res.body(), "irpos_dashboard_tls_handshakes_failed_total"), 0);
  }
}

TEST(DashboardTls, StreamsMjpegPartsOverHttps) {
  const TlsFiles files;
  Server server(tlsOptions(files));
  server.startPublishing();
  TlsConnection c(server.port(), files.cert());
  ASSERT_FALSE(c.handshake());
  ASSERT_FALSE(c.write("GET /stream.mjpg HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  const auto head = c.readUntil("\r\n\r\n");
  ASSERT_TRUE(head);
  EXPECT_NE(head->find("multipart/x-mixed-replace;boundary=irposframe"), std::string::npos);
  for (int i = 0; i < 2; ++i) {
    const auto part = c.readUntil("\r\n\r\n");
    ASSERT_TRUE(part);
    EXPECT_EQ(part->find("Content-Type: image/jpeg"), part->find("--irposframe\r\n") + 14) << *part;
    // The JPEG itself: its end-of-image marker, then the CRLF before the next boundary.
    ASSERT_TRUE(c.readUntil("\xff\xd9\r\n"));
  }
}

TEST(DashboardTls, WebSocketOverTlsGetsHelloAndFixes) {
  const TlsFiles files;
  Server server(tlsOptions(files));
  server.startPublishing();
  WssReader ws(server.port(), files.cert(), "https://127.0.0.1:" + std::to_string(server.port()));
  ASSERT_FALSE(ws.handshakeError()) << ws.handshakeError().message();
  const auto hello = ws.next();
  ASSERT_TRUE(hello);
  EXPECT_EQ((*hello)["type"], "hello");
  for (int i = 0; i < 50; ++i) {
    const auto m = ws.next();
    ASSERT_TRUE(m);
    if ((*m)["type"] == "fix") return;
  }
  ADD_FAILURE() << "no fix over wss://";
}

TEST(DashboardTls, ForeignHostAndCrossOriginUpgradeAreRefusedOverTls) {
  const TlsFiles files;
  Server server(tlsOptions(files));
  const std::string self = "127.0.0.1:" + std::to_string(server.port());
  const auto foreign =
      tlsRequest(server.port(), files.cert(), request("/api/status", "Host: evil.example\r\n"));
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->result_int(), 403);
  WssReader cross(server.port(), files.cert(), "https://evil.example");
  EXPECT_TRUE(cross.handshakeError());
  EXPECT_EQ(cross.upgradeStatus(), 403);
  WssReader same(server.port(), files.cert(), "https://" + self);
  EXPECT_FALSE(same.handshakeError()) << same.handshakeError().message();
  EXPECT_EQ(same.upgradeStatus(), 101);
}

TEST(DashboardTls, TokenCookieIsSecureOverTls) {
  const TlsFiles files;
  DashboardOptions o = tlsOptions(files);
  o.token = "s3cret";
  Server server(o);
  const auto refused =
      tlsRequest(server.port(), files.cert(), request("/api/status", "Host: 127.0.0.1\r\n"));
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->result_int(), 401);
  const auto page =
      tlsRequest(server.port(), files.cert(), request("/?token=s3cret", "Host: 127.0.0.1\r\n"));
  ASSERT_TRUE(page);
  EXPECT_EQ(page->result_int(), 200);
  EXPECT_NE(std::string((*page)[http::field::set_cookie]).find("; Secure"), std::string::npos);
}

TEST(DashboardTls, PlainHttpIsRedirectedToHttps) {
  const TlsFiles files;
  Server server(tlsOptions(files));
  const std::string self = "127.0.0.1:" + std::to_string(server.port());
  Connection c(server.port());
  ASSERT_FALSE(c.write(request("/api/status?x=1", "Host: " + self + "\r\n")));
  Response res;
  ASSERT_FALSE(c.read(res));
  EXPECT_EQ(res.result_int(), 308);
  EXPECT_EQ(res[http::field::location], "https://" + self + "/api/status?x=1");
  EXPECT_TRUE(c.closedWithin(2s));
  // Never a redirect to a name that is not the dashboard's.
  EXPECT_EQ(rawStatus(server.port(), request("/", "Host: evil.example\r\n")), 403);
}

TEST(DashboardTls, PlainHttpIsRefusedWithoutRedirect) {
  const TlsFiles files;
  DashboardOptions o = tlsOptions(files);
  o.tls_redirect_http = false;
  Server server(o);
  std::string body;
  EXPECT_EQ(rawStatus(server.port(), request("/", "Host: 127.0.0.1\r\n"), &body), 400);
  EXPECT_NE(body.find("HTTPS only"), std::string::npos) << body;
}

// A TLS ClientHello as a client sends it first (OpenSSL on memory BIOs, no socket).
std::string clientHello() {
  SSL_CTX* ctx = SSL_CTX_new(TLS_client_method());
  SSL* ssl = SSL_new(ctx);
  BIO* out = BIO_new(BIO_s_mem());
  SSL_set_bio(ssl, BIO_new(BIO_s_mem()), out);
  SSL_set_connect_state(ssl);
  SSL_do_handshake(ssl);  // wants the server's answer; the ClientHello is in `out`
  char* data = nullptr;
  const long n = BIO_get_mem_data(out, &data);
  std::string hello(data, static_cast<std::size_t>(n));
  SSL_free(ssl);
  SSL_CTX_free(ctx);
  return hello;
}

// A connection in its TLS handshake has its request on the way, like one whose request bytes
// wait unread: connections that sent nothing are evicted before it when one address goes over
// its pending limit (with a handshake taking milliseconds, a page's or the load bench's burst
// of connections would otherwise lose its own handshakes to them).
TEST(DashboardTls, ConnectionInItsHandshakeIsEvictedAfterIdleOnes) {
  const TlsFiles files;
  DashboardOptions o = tlsOptions(files);
  o.max_pending_per_address = 3;
  Server server(o);
  Connection handshaking(server.port());
  ASSERT_FALSE(handshaking.write(clientHello()));
  ASSERT_TRUE(handshaking.readSome(16384));  // the ServerHello: the server waits for us now
  Connection idle1(server.port());
  std::this_thread::sleep_for(20ms);
  Connection idle2(server.port());
  std::this_thread::sleep_for(20ms);
  Connection idle3(server.port());  // the 4th pending connection of 127.0.0.1: one must go
  EXPECT_TRUE(idle1.closedWithin(2s)) << "the oldest idle connection was not evicted";
  EXPECT_FALSE(handshaking.closedWithin(300ms)) << "the handshaking connection was evicted";
}

TEST(DashboardTls, ClientThatDoesNotTrustTheCertificateFailsTheHandshake) {
  const TlsFiles files;
  const TlsFiles other;  // another self-signed certificate: not the server's
  Server server(tlsOptions(files));
  TlsConnection c(server.port(), other.cert());
  EXPECT_TRUE(c.handshake());
  // The server lives on: a trusting client is still served.
  const auto res =
      tlsRequest(server.port(), files.cert(), request("/api/status", "Host: 127.0.0.1\r\n"));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->result_int(), 200);
}

// --- configuration errors ---

struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};

// A self-signed certificate of `key_file`'s key valid from now + from_s to now + to_s.
void writeCertificate(const std::string& key_file, const std::string& out, long from_s, long to_s) {
  FILE* kf = std::fopen(key_file.c_str(), "r");
  ASSERT_NE(kf, nullptr);
  std::unique_ptr<EVP_PKEY, KeyFree> key(PEM_read_PrivateKey(kf, nullptr, nullptr, nullptr));
  std::fclose(kf);
  ASSERT_TRUE(key);
  std::unique_ptr<X509, X509Free> c(X509_new());
  X509_set_version(c.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(c.get()), 7);
  X509_gmtime_adj(X509_getm_notBefore(c.get()), from_s);
  X509_gmtime_adj(X509_getm_notAfter(c.get()), to_s);
  X509_set_pubkey(c.get(), key.get());
  X509_NAME* name = X509_get_subject_name(c.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("irpos dashboard"), -1, -1, 0);
  X509_set_issuer_name(c.get(), name);
  X509_sign(c.get(), key.get(), EVP_sha256());
  FILE* f = std::fopen(out.c_str(), "w");
  ASSERT_NE(f, nullptr);
  PEM_write_X509(f, c.get());
  std::fclose(f);
}

std::string problem(const std::string& cert, const std::string& key) {
  return tlsProblem(cert, key, std::chrono::system_clock::now());
}

TEST(DashboardTlsConfig, KeystoreCertificateIsValid) {
  const TlsFiles files;
  EXPECT_EQ(problem(files.cert(), files.key()), "");
}

TEST(DashboardTlsConfig, MissingFilesAreNamed) {
  const TlsFiles files;
  EXPECT_EQ(problem("/nonexistent/c.pem", files.key()),
            "dashboard.tls_cert: missing file /nonexistent/c.pem");
  EXPECT_EQ(problem(files.cert(), "/nonexistent/k.pem"),
            "dashboard.tls_key: missing file /nonexistent/k.pem");
  EXPECT_EQ(problem(files.cert(), "").rfind("dashboard.tls_key: empty", 0), 0);
  EXPECT_EQ(problem("", files.key()).rfind("dashboard.tls_cert: empty", 0), 0);
}

TEST(DashboardTlsConfig, UnreadableOrForeignKeyIsNamed) {
  const TlsFiles files;
  const TlsFiles other;
  const std::string garbage = (files.dir() / "garbage.key").string();
  std::ofstream(garbage) << "-----BEGIN PRIVATE KEY-----\nnot a key\n-----END PRIVATE KEY-----\n";
  EXPECT_EQ(problem(files.cert(), garbage), "dashboard.tls_key: cannot read private key " +
                                                garbage + " (not an unencrypted PEM private key)");
  EXPECT_EQ(problem(files.cert(), other.key()), "dashboard.tls_key: private key " + other.key() +
                                                    " does not belong to certificate " +
                                                    files.cert());
  EXPECT_EQ(problem(garbage, files.key()),
            "dashboard.tls_cert: " + garbage + " is not a PEM certificate");
}

TEST(DashboardTlsConfig, ExpiredAndNotYetValidCertificatesAreNamed) {
  const TlsFiles files;
  const std::string expired = (files.dir() / "expired.crt").string();
  writeCertificate(files.key(), expired, -30 * 86400, -86400);
  const std::string p = problem(expired, files.key());
  EXPECT_EQ(p.rfind("dashboard.tls_cert: certificate " + expired + " expired on ", 0), 0) << p;
  const std::string future = (files.dir() / "future.crt").string();
  writeCertificate(files.key(), future, 86400, 30 * 86400);
  const std::string f = problem(future, files.key());
  EXPECT_EQ(f.rfind("dashboard.tls_cert: certificate " + future + " is not valid before ", 0), 0)
      << f;
}

TEST(DashboardTlsConfig, DashboardRefusesToStartOnABadCertificate) {
  const TlsFiles files;
  DashboardOptions o = tlsOptions(files);
  o.tls_key = "/nonexistent/k.pem";
  o.port = 0;
  EXPECT_THROW(Dashboard(o, SceneInfo{}), DashboardConfigError);
}

}  // namespace
}  // namespace irpos::dashboard::test
