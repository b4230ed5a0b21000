// Test side of the server and system tests: a Beast/Asio client with a timeout on every
// operation (async operations run on the client's own io_context for at most the timeout), a
// multipart reader for /stream.mjpg and a WebSocket client. No dashboard code: the system test
// uses it against irpos-service too.
#pragma once

// Boost 1.74 asio/awaitable.hpp uses std::exchange without including <utility> (GCC 12):
// it must come first.
// clang-format off
#include <utility>
// clang-format on

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

namespace irpos::dashboard::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

// Runs the async operation started by `start(done)` for at most `timeout`; cancels it after.
template <class Start>
beast::error_code runFor(asio::io_context& ioc, std::chrono::milliseconds timeout, Start start,
                         tcp::socket& socket) {
  beast::error_code result = asio::error::timed_out;
  bool done = false;
  start([&](beast::error_code ec) {
    result = ec;
    done = true;
  });
  ioc.restart();
  ioc.run_for(timeout);
  if (!done) {
    beast::error_code ignored;
    socket.cancel(ignored);
    ioc.restart();
    ioc.run();
    result = asio::error::timed_out;
  }
  return result;
}

using Response = http::response<http::string_body>;

// One TCP connection to the server.
class Connection {
 public:
  // `receive_buffer` > 0 sets SO_RCVBUF before connecting (a slow client's small window);
  // `from` is the local address to connect from (any of 127.0.0.0/8: another "client address").
  explicit Connection(std::uint16_t port, int receive_buffer = 0, const char* from = nullptr)
      : socket_(ioc_) {
    socket_.open(tcp::v4());
    if (receive_buffer > 0)
      socket_.set_option(asio::socket_base::receive_buffer_size(receive_buffer));
    if (from != nullptr) socket_.bind({asio::ip::make_address(from), 0});
    socket_.connect({asio::ip::make_address("127.0.0.1"), port});
  }
  tcp::socket& socket() { return socket_; }
  asio::io_context& ioc() { return ioc_; }

  beast::error_code write(const std::string& raw, std::chrono::milliseconds timeout = 5s) {
    return runFor(
        ioc_, timeout,
        [&](auto done) {
          asio::async_write(socket_, asio::buffer(raw),
                            [done](beast::error_code ec, std::size_t) { done(ec); });
        },
        socket_);
  }
  beast::error_code read(Response& res, std::chrono::milliseconds timeout = 5s) {
    return runFor(
        ioc_, timeout,
        [&](auto done) {
          http::async_read(socket_, flat_, res,
                           [done](beast::error_code ec, std::size_t) { done(ec); });
        },
        socket_);
  }
  // Raw bytes up to and including `delim`.
  std::optional<std::string> readUntil(const std::string& delim,
                                       std::chrono::milliseconds timeout = 5s) {
    std::size_t n = 0;
    const auto ec = runFor(
        ioc_, timeout,
        [&](auto done) {
          asio::async_read_until(socket_, asio::dynamic_buffer(raw_), delim,
                                 [done, &n](beast::error_code e, std::size_t got) {
                                   n = got;
                                   done(e);
                                 });
        },
        socket_);
    if (ec) return std::nullopt;
    std::string out = raw_.substr(0, n);
    raw_.erase(0, n);
    return out;
  }
  // Up to `max` raw bytes, whatever has come (at least one); nullopt on EOF, error or timeout.
  std::optional<std::string> readSome(std::size_t max, std::chrono::milliseconds timeout = 5s) {
    if (!raw_.empty()) {
      std::string out = raw_.substr(0, max);
      raw_.erase(0, out.size());
      return out;
    }
    std::string got(max, '\0');
    std::size_t n = 0;
    const auto ec = runFor(
        ioc_, timeout,
        [&](auto done) {
          socket_.async_read_some(asio::buffer(got),
                                  [done, &n](beast::error_code e, std::size_t k) {
                                    n = k;
                                    done(e);
                                  });
        },
        socket_);
    if (ec) return std::nullopt;
    got.resize(n);
    return got;
  }
  // True when the server closes the connection (EOF or reset) within `timeout`; bytes that
  // come first (the rest of a response) are read and dropped.
  bool closedWithin(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      if (left <= 0ms) return false;
      std::array<char, 4096> junk;
      const auto ec = runFor(
          ioc_, left,
          [&](auto done) {
            socket_.async_read_some(asio::buffer(junk),
                                    [done](beast::error_code e, std::size_t) { done(e); });
          },
          socket_);
      if (ec == asio::error::eof || ec == asio::error::connection_reset) return true;
      if (ec) return false;  // timed out (or another error)
    }
  }
  std::optional<std::string> readExactly(std::size_t count,
                                         std::chrono::milliseconds timeout = 5s) {
    if (raw_.size() < count) {
      const auto ec = runFor(
          ioc_, timeout,
          [&](auto done) {
            asio::async_read(socket_, asio::dynamic_buffer(raw_),
                             asio::transfer_exactly(count - raw_.size()),
                             [done](beast::error_code e, std::size_t) { done(e); });
          },
          socket_);
      if (ec) return std::nullopt;
    }
    std::string out = raw_.substr(0, count);
    raw_.erase(0, count);
    return out;
  }

 private:
  asio::io_context ioc_;
  tcp::socket socket_;
  beast::flat_buffer flat_;
  std::string raw_;
};

// GET `target` on a new connection; extra header lines end in "\r\n".
inline Response get(std::uint16_t port, const std::string& target, const std::string& extra = "",
                    const std::string& method = "GET") {
  Connection c(port);
  EXPECT_FALSE(
      c.write(method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra + "\r\n"));
  Response res;
  if (method == "HEAD") {
    http::response_parser<http::string_body> p;
    p.skip(true);
    beast::flat_buffer b;
    const auto ec = runFor(
        c.ioc(), 5s,
        [&](auto done) {
          http::async_read(c.socket(), b, p, [done](beast::error_code e, std::size_t) { done(e); });
        },
        c.socket());
    EXPECT_FALSE(ec) << ec.message();
    return p.release();
  }
  const auto ec = c.read(res);
  EXPECT_FALSE(ec) << target << ": " << ec.message();
  return res;
}

// Status code of a raw request, 0 if no response could be read.
inline int rawStatus(std::uint16_t port, const std::string& raw, std::string* body = nullptr) {
  Connection c(port);
  if (c.write(raw)) return 0;
  Response res;
  if (c.read(res)) return 0;
  if (body != nullptr) *body = res.body();
  return res.result_int();
}

// One part of a multipart/x-mixed-replace stream.
struct Part {
  std::map<std::string, std::string> headers;  // lower-case name -> value
  std::string body;
};

// /stream.mjpg: checks the response header, then reads parts.
class MjpegReader {
 public:
  MjpegReader(std::uint16_t port, const std::string& target, int receive_buffer = 0)
      : c_(port, receive_buffer) {
    EXPECT_FALSE(c_.write("GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  }
  Connection& connection() { return c_; }
  // The response header block, or nullopt.
  std::optional<std::string> header() { return c_.readUntil("\r\n\r\n"); }
  // The next part; nullopt (with a test failure) if it is malformed.
  std::optional<Part> part(std::chrono::milliseconds timeout = 5s) {
    const auto head = c_.readUntil("\r\n\r\n", timeout);
    if (!head) {
      ADD_FAILURE() << "no part within the timeout";
      return std::nullopt;
    }
    if (head->rfind("--irposframe\r\n", 0) != 0) {
      ADD_FAILURE() << "part does not start with the boundary: " << head->substr(0, 40);
      return std::nullopt;
    }
    Part p;
    std::size_t at = head->find("\r\n") + 2;
    while (at < head->size() - 2) {
      const auto end = head->find("\r\n", at);
      const std::string line = head->substr(at, end - at);
      const auto colon = line.find(':');
      std::string name = line.substr(0, colon);
      for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      p.headers[name] = line.substr(line.find_first_not_of(' ', colon + 1));
      at = end + 2;
    }
    const std::size_t length = std::stoul(p.headers.at("content-length"));
    auto body = c_.readExactly(length + 2, timeout);
    if (!body || body->substr(length) != "\r\n") {
      ADD_FAILURE() << "part body not Content-Length bytes followed by CRLF";
      return std::nullopt;
    }
    p.body = body->substr(0, length);
    return p;
  }

 private:
  Connection c_;
};

// A WebSocket client.
class WsReader {
 public:
  explicit WsReader(std::uint16_t port, const std::string& target = "/ws", int receive_buffer = 0)
      : c_(port, receive_buffer), ws_(std::move(c_.socket())) {
    ws_.text(true);
    ec_ = runFor(
        c_.ioc(), 5s, [&](auto done) { ws_.async_handshake("127.0.0.1", target, done); },
        ws_.next_layer());
  }
  beast::error_code handshakeError() const { return ec_; }
  // The next message as JSON; nullopt on timeout or error.
  std::optional<nlohmann::json> next(std::chrono::milliseconds timeout = 5s) {
    beast::flat_buffer buffer;
    const auto ec = runFor(
        c_.ioc(), timeout,
        [&](auto done) {
          ws_.async_read(buffer, [done](beast::error_code e, std::size_t) { done(e); });
        },
        ws_.next_layer());
    if (ec) return std::nullopt;
    return nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
  }
  // The next message of `type`, skipping others.
  std::optional<nlohmann::json> nextOf(const std::string& type,
                                       std::chrono::milliseconds timeout = 5s) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      auto m = next(timeout);
      if (!m) return std::nullopt;
      if ((*m)["type"] == type) return m;
    }
    return std::nullopt;
  }

 private:
  Connection c_;
  websocket::stream<tcp::socket> ws_;
  beast::error_code ec_;
};

// A Foxglove WebSocket client (subprotocol offered in the handshake): text messages as JSON,
// binary ones as bytes.
class FoxgloveReader {
 public:
  struct Message {
    bool text = false;
    nlohmann::json json;             // text: the parsed message
    std::vector<std::uint8_t> data;  // binary: the frame's bytes
  };

  explicit FoxgloveReader(std::uint16_t port, const std::string& target = "/foxglove",
                          const std::string& subprotocol = "foxglove.websocket.v1",
                          int receive_buffer = 0)
      : c_(port, receive_buffer), ws_(std::move(c_.socket())) {
    ws_.set_option(websocket::stream_base::decorator([subprotocol](websocket::request_type& req) {
      req.set(http::field::sec_websocket_protocol, subprotocol);
    }));
    ec_ = runFor(
        c_.ioc(), 5s, [&](auto done) { ws_.async_handshake(response_, "127.0.0.1", target, done); },
        ws_.next_layer());
  }
  beast::error_code handshakeError() const { return ec_; }
  std::string subprotocol() const {
    return std::string(response_[http::field::sec_websocket_protocol]);
  }
  beast::error_code send(const std::string& text, bool binary = false) {
    ws_.binary(binary);
    return runFor(
        c_.ioc(), 5s,
        [&](auto done) {
          ws_.async_write(asio::buffer(text),
                          [done](beast::error_code e, std::size_t) { done(e); });
        },
        ws_.next_layer());
  }
  // The next message; nullopt on timeout or error (error() then says which).
  std::optional<Message> next(std::chrono::milliseconds timeout = 5s) {
    beast::flat_buffer buffer;
    read_ec_ = runFor(
        c_.ioc(), timeout,
        [&](auto done) {
          ws_.async_read(buffer, [done](beast::error_code e, std::size_t) { done(e); });
        },
        ws_.next_layer());
    if (read_ec_) return std::nullopt;
    Message m;
    m.text = ws_.got_text();
    const std::string bytes = beast::buffers_to_string(buffer.data());
    if (m.text) {
      m.json = nlohmann::json::parse(bytes);
    } else {
      m.data.assign(bytes.begin(), bytes.end());
    }
    return m;
  }
  // The next text message with op `op`, skipping others.
  std::optional<nlohmann::json> nextOp(const std::string& op,
                                       std::chrono::milliseconds timeout = 5s) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      auto m = next(timeout);
      if (!m) return std::nullopt;
      if (m->text && m->json["op"] == op) return m->json;
    }
    return std::nullopt;
  }
  beast::error_code error() const { return read_ec_; }
  websocket::close_reason closeReason() const { return ws_.reason(); }

 private:
  Connection c_;
  websocket::stream<tcp::socket> ws_;
  websocket::response_type response_;
  beast::error_code ec_;
  beast::error_code read_ec_;
};

// A sample value from Prometheus text, -1 if absent.
inline double metric(const std::string& text, const std::string& series) {
  std::size_t at = 0;
  while ((at = text.find(series + " ", at)) != std::string::npos) {
    if (at == 0 || text[at - 1] == '\n') return std::stod(text.substr(at + series.size() + 1));
    at += series.size();
  }
  return -1;
}

// This process's resident set size, kilobytes.
inline long residentKb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

}  // namespace irpos::dashboard::test
