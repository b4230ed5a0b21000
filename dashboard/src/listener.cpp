#include "listener.hpp"

#include <spdlog/spdlog.h>

#include <array>

#include "http_session.hpp"

namespace irpos::dashboard {
namespace {

constexpr std::string_view kBusy =
    "HTTP/1.1 503 Service Unavailable\r\nServer: irpos-dashboard\r\nContent-Type: text/plain\r\n"
    "Content-Length: 17\r\nRetry-After: 5\r\nConnection: close\r\n\r\ntoo many clients\n";

// Reads and drops the unread request until EOF or the stream's timeout, then closes (a close
// with unread data would send a reset that can destroy the 503 before the client reads it).
void drain(std::shared_ptr<beast::tcp_stream> stream) {
  auto junk = std::make_shared<std::array<char, 4096>>();
  stream->async_read_some(asio::buffer(*junk), [stream, junk](beast::error_code ec, std::size_t) {
    if (ec) return stream->close();
    drain(stream);
  });
}

// Writes kBusy (bounded by a timeout) and closes.
void refuseConnection(tcp::socket socket, std::chrono::milliseconds timeout) {
  auto stream = std::make_shared<beast::tcp_stream>(std::move(socket));
  stream->expires_after(timeout);
  asio::async_write(*stream, asio::buffer(kBusy.data(), kBusy.size()),
                    [stream](beast::error_code write_ec, std::size_t) {
                      beast::error_code ec;
                      stream->socket().shutdown(tcp::socket::shutdown_send, ec);
                      if (write_ec || ec) return stream->close();
                      drain(stream);
                    });
}

}  // namespace

Listener::Listener(asio::io_context& ioc, tcp::endpoint endpoint, std::shared_ptr<State> state)
    : ioc_(ioc), acceptor_(asio::make_strand(ioc)), state_(std::move(state)) {
  const std::string where = endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
  beast::error_code ec;
  const auto check = [&](const char* what) {
    if (ec)
      throw DashboardError("dashboard: cannot " + std::string(what) + " " + where + ": " +
                           ec.message());
  };
  acceptor_.open(endpoint.protocol(), ec);
  check("open");
  acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  check("set SO_REUSEADDR on");
  acceptor_.bind(endpoint, ec);
  check("bind");
  acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  check("listen on");
}

tcp::endpoint Listener::endpoint() const {
  beast::error_code ec;
  return acceptor_.local_endpoint(ec);
}

void Listener::run() {
  doAccept();
}

void Listener::doAccept() {
  acceptor_.async_accept(asio::make_strand(ioc_),
                         beast::bind_front_handler(&Listener::onAccept, shared_from_this()));
}

void Listener::onAccept(beast::error_code ec, tcp::socket socket) {
  if (ec == asio::error::operation_aborted) return;  // closed
  if (ec) {
    spdlog::warn("dashboard: accept: {}", ec.message());
  } else if (state_->metrics.connections.load() >= state_->options.max_clients) {
    state_->metrics.clients_refused.fetch_add(1);
    refuseConnection(std::move(socket), state_->options.write_timeout);
  } else {
    socket.set_option(tcp::no_delay(true), ec);
    if (state_->options.socket_send_buffer > 0) {
      socket.set_option(asio::socket_base::send_buffer_size(state_->options.socket_send_buffer),
                        ec);
    }
    std::make_shared<HttpSession>(std::move(socket), ConnectionGuard(state_))->run();
  }
  doAccept();
}

}  // namespace irpos::dashboard
