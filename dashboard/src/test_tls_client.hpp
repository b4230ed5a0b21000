// Test side of HTTPS and WSS: a certificate from scripts/irpos-keystore create-tls-cert, and
// clients over TLS that verify it (the self-signed certificate is its own CA) with the same
// timeouts as test_client.hpp. No dashboard code.
#pragma once

#include <boost/asio/ssl.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <cstdlib>

#include "test_client.hpp"

namespace irpos::dashboard::test {

namespace ssl = asio::ssl;

// A fresh bench certificate (dashboard.crt, dashboard.key for localhost and 127.0.0.1) made by
// the keystore tool in a scratch folder.
class TlsFiles {
 public:
  TlsFiles() {
    dir_ = std::filesystem::temp_directory_path() /
           ("irpos_tls_" + std::to_string(getpid()) + "_" + std::to_string(counter()++));
    const std::string cmd =
        std::string(IRPOS_KEYSTORE_TOOL) + " create-tls-cert " + dir_.string() + " >/dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  ~TlsFiles() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string cert() const { return (dir_ / "dashboard.crt").string(); }
  std::string key() const { return (dir_ / "dashboard.key").string(); }
  std::filesystem::path dir() const { return dir_; }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::filesystem::path dir_;
};

// A client context that trusts only `ca_file` and checks the server's name (`host`).
inline ssl::context clientContext(const std::string& ca_file, const std::string& host) {
  ssl::context ctx(ssl::context::tls_client);
  ctx.load_verify_file(ca_file);
  ctx.set_verify_mode(ssl::verify_peer);
  ctx.set_verify_callback(ssl::host_name_verification(host));
  return ctx;
}

// One TLS connection to 127.0.0.1:port; handshake() first.
class TlsConnection {
 public:
  TlsConnection(std::uint16_t port, const std::string& ca_file,
                const std::string& host = "127.0.0.1")
      : ctx_(clientContext(ca_file, host)), stream_(ioc_, ctx_) {
    beast::get_lowest_layer(stream_).connect({asio::ip::make_address("127.0.0.1"), port});
  }
  beast::error_code handshake(std::chrono::milliseconds timeout = 5s) {
    return runFor(
        ioc_, timeout, [&](auto done) { stream_.async_handshake(ssl::stream_base::client, done); },
        beast::get_lowest_layer(stream_));
  }
  beast::error_code write(const std::string& raw, std::chrono::milliseconds timeout = 5s) {
    return runFor(
        ioc_, timeout,
        [&](auto done) {
          asio::async_write(stream_, asio::buffer(raw),
                            [done](beast::error_code ec, std::size_t) { done(ec); });
        },
        beast::get_lowest_layer(stream_));
  }
  beast::error_code read(Response& res, std::chrono::milliseconds timeout = 5s) {
    return runFor(
        ioc_, timeout,
        [&](auto done) {
          http::async_read(stream_, flat_, res,
                           [done](beast::error_code ec, std::size_t) { done(ec); });
        },
        beast::get_lowest_layer(stream_));
  }
  // Raw bytes up to and including `delim` (an MJPEG stream's parts).
  std::optional<std::string> readUntil(const std::string& delim,
                                       std::chrono::milliseconds timeout = 5s) {
    std::size_t n = 0;
    const auto ec = runFor(
        ioc_, timeout,
        [&](auto done) {
          asio::async_read_until(stream_, asio::dynamic_buffer(raw_), delim,
                                 [done, &n](beast::error_code e, std::size_t got) {
                                   n = got;
                                   done(e);
                                 });
        },
        beast::get_lowest_layer(stream_));
    if (ec) return std::nullopt;
    std::string out = raw_.substr(0, n);
    raw_.erase(0, n);
    return out;
  }
  asio::io_context& ioc() { return ioc_; }
  beast::ssl_stream<tcp::socket>& stream() { return stream_; }

 private:
  asio::io_context ioc_;
  ssl::context ctx_;
  beast::ssl_stream<tcp::socket> stream_;
  beast::flat_buffer flat_;
  std::string raw_;
};

// A request over TLS on a new connection: the response, or nullopt (handshake or read failed).
inline std::optional<Response> tlsRequest(std::uint16_t port, const std::string& ca_file,
                                          const std::string& raw) {
  TlsConnection c(port, ca_file);
  if (const auto ec = c.handshake()) {
    ADD_FAILURE() << "TLS handshake: " << ec.message();
    return std::nullopt;
  }
  if (c.write(raw)) return std::nullopt;
  Response res;
  if (const auto ec = c.read(res)) {
    ADD_FAILURE() << "reading the response: " << ec.message();
    return std::nullopt;
  }
  return res;
}

// A WebSocket client over TLS (wss://): TLS handshake, then the upgrade with `origin` (if any).
class WssReader {
 public:
  WssReader(std::uint16_t port, const std::string& ca_file, const std::string& origin = "")
      : ctx_(clientContext(ca_file, "127.0.0.1")), ws_(ioc_, ctx_) {
    auto& socket = beast::get_lowest_layer(ws_);
    socket.connect({asio::ip::make_address("127.0.0.1"), port});
    ec_ = runFor(
        ioc_, 5s,
        [&](auto done) { ws_.next_layer().async_handshake(ssl::stream_base::client, done); },
        socket);
    if (ec_) return;
    ws_.set_option(websocket::stream_base::decorator([origin](websocket::request_type& req) {
      if (!origin.empty()) req.set(http::field::origin, origin);
    }));
    ws_.text(true);
    const std::string host = "127.0.0.1:" + std::to_string(port);
    ec_ = runFor(
        ioc_, 5s, [&](auto done) { ws_.async_handshake(upgrade_, host, "/ws", done); }, socket);
  }
  beast::error_code handshakeError() const { return ec_; }
  int upgradeStatus() const { return upgrade_.result_int(); }
  std::optional<nlohmann::json> next(std::chrono::milliseconds timeout = 5s) {
    beast::flat_buffer buffer;
    const auto ec = runFor(
        ioc_, timeout,
        [&](auto done) {
          ws_.async_read(buffer, [done](beast::error_code e, std::size_t) { done(e); });
        },
        beast::get_lowest_layer(ws_));
    if (ec) return std::nullopt;
    return nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
  }

 private:
  asio::io_context ioc_;
  ssl::context ctx_;
  websocket::stream<beast::ssl_stream<tcp::socket>> ws_;
  websocket::response_type upgrade_;
  beast::error_code ec_;
};

}  // namespace irpos::dashboard::test
