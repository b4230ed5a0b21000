// GET /ws: hello on connect, then status (every status period) and fixes. One message is being
// written at a time; behind it wait at most one status and one fix, each replaced by a newer one
// (a fix replaced unsent counts as decimated): a slow client gets fewer fixes, never a queue.
// Idle timeout with pings (Beast's), so a client that stops answering is closed.
#pragma once

#include <memory>
#include <string>

#include "net.hpp"
#include "responses.hpp"

namespace irpos::dashboard {

class WsSession : public WsClient, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, ConnectionGuard guard);
  ~WsSession() override;

  // Accepts the upgrade request read by the HTTP session.
  void run(Request&& req);
  // Any thread: posts to the strand.
  void send(std::shared_ptr<const std::string> message, bool is_fix) override;

 private:
  void onAccept(beast::error_code ec);
  void doRead();
  void queue(std::shared_ptr<const std::string> message, bool is_fix);
  void writeNext();
  void onWrite(beast::error_code ec);

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer read_buffer_;
  std::shared_ptr<State> state_;
  ConnectionGuard guard_;
  bool open_ = false;     // accepted and not failed
  bool counted_ = false;  // in Metrics::ws_clients
  bool writing_ = false;
  std::shared_ptr<const std::string> current_;         // being written
  std::shared_ptr<const std::string> pending_status_;  // next status, if any
  std::shared_ptr<const std::string> pending_fix_;     // next fix, if any
};

}  // namespace irpos::dashboard
