// GET /ws: hello on connect, then status (every status period) and fixes. One message is being
// written at a time; behind it wait at most one status and one fix, each replaced by a newer one
// (a fix replaced unsent counts as dropped): a slow client gets fewer fixes, never a queue.
// As /stream.mjpg does, the next message is written only while the socket's unacknowledged
// bytes (SIOCOUTQ) are at most ws_unacked_limit, so the kernel's send buffer (autotuned to
// megabytes) cannot hold a backlog either: what a slow link receives is the latest fix when it
// had room, at a bounded age. A socket that does not drain within the write timeout is closed.
// Idle timeout with pings (Beast's), so a client that stops answering is closed.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "net.hpp"
#include "responses.hpp"
#include "send_gate.hpp"

namespace irpos::dashboard {

template <class Stream>
class WsSession : public WsClient, public std::enable_shared_from_this<WsSession<Stream>> {
  using Clock = std::chrono::steady_clock;
  using std::enable_shared_from_this<WsSession<Stream>>::shared_from_this;
  using std::enable_shared_from_this<WsSession<Stream>>::weak_from_this;

 public:
  // `stream`: the HTTP session's connection (TLS: handshake done), WS or WSS.
  WsSession(Stream&& stream, ConnectionGuard guard);
  ~WsSession() override;

  // Accepts the upgrade request read by the HTTP session.
  void run(Request&& req);
  // Any thread: posts to the strand.
  void send(std::shared_ptr<const std::string> message, bool is_fix) override;

 private:
  void onAccept(beast::error_code ec);
  void doRead();
  void queue(std::shared_ptr<const std::string> message, bool is_fix);
  void maybeWrite();  // the next pending message if the socket has room, else a poll
  void writeNext();
  void onWrite(beast::error_code ec);
  void fail();  // closes the socket; every handler ends

  websocket::stream<Stream> ws_;
  beast::flat_buffer read_buffer_;
  std::shared_ptr<State> state_;
  ConnectionGuard guard_;
  asio::steady_timer poll_timer_;  // armed while waiting for the socket to drain
  bool open_ = false;              // accepted and not failed
  bool counted_ = false;           // in Metrics::ws_clients
  bool writing_ = false;
  bool polling_ = false;                        // poll_timer_ armed
  SendGate gate_;                               // SIOCOUTQ <= ws_unacked_limit, write timeout
  std::shared_ptr<const std::string> current_;  // being written
  // What waits: slot kStatusSlot the next status, kFixSlot the next fix.
  static constexpr std::size_t kStatusSlot = 0;
  static constexpr std::size_t kFixSlot = 1;
  LatestSlots<std::shared_ptr<const std::string>> pending_{2};
};

}  // namespace irpos::dashboard
