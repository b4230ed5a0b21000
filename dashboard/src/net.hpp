// Namespace aliases for the sessions, and the guard that counts a TCP connection.
#pragma once

// Boost 1.74 asio/awaitable.hpp uses std::exchange without including <utility> (GCC 12):
// it must come first.
// clang-format off
#include <utility>
// clang-format on

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <memory>
#include <type_traits>

#include "state.hpp"
#include "tls.hpp"

namespace irpos::dashboard {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
namespace ssl = asio::ssl;

// The sessions are templates over PlainStream and TlsStream (tls.hpp).
template <class Stream>
inline constexpr bool kIsTls = std::is_same_v<Stream, TlsStream>;

// One open connection: counted in Metrics::connections and entered in State::connections (the
// ConnectionTable) from accept to the last session holding it (moved from the HTTP session
// into a WebSocket or MJPEG session on upgrade).
class ConnectionGuard {
 public:
  ConnectionGuard(std::shared_ptr<State> state, ConnectionTable::Id id)
      : state_(std::move(state)), id_(id) {
    state_->metrics.connections.fetch_add(1);
  }
  ~ConnectionGuard() {
    if (!state_) return;
    state_->connections.remove(id_);
    state_->metrics.connections.fetch_sub(1);
  }
  ConnectionGuard(ConnectionGuard&&) noexcept = default;
  ConnectionGuard& operator=(ConnectionGuard&&) = delete;
  ConnectionGuard(const ConnectionGuard&) = delete;
  ConnectionGuard& operator=(const ConnectionGuard&) = delete;

  State& state() const { return *state_; }
  const std::shared_ptr<State>& shared() const { return state_; }
  ConnectionTable::Id id() const { return id_; }

 private:
  std::shared_ptr<State> state_;
  ConnectionTable::Id id_;
};

}  // namespace irpos::dashboard
