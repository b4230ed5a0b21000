// One HTTP/1.1 connection (after Beast's advanced_server): reads requests with header/body
// limits and an idle timeout, answers the API, the snapshot and static files, and hands the
// connection over to a WebSocket or MJPEG session. All handlers run on the connection's strand.
#pragma once

#include <chrono>
#include <memory>
#include <optional>

#include "frame_hub.hpp"
#include "net.hpp"
#include "responses.hpp"

namespace irpos::dashboard {

class HttpSession : public FrameListener, public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, ConnectionGuard guard);
  ~HttpSession() override;

  void run();
  // A new JPEG while a snapshot request waits (encoder thread: posts only).
  void onJpeg() override;

 private:
  void doRead();
  void onRead(beast::error_code ec);
  void handle(Request&& req);
  void serveStatic(const Request& req, std::string_view path, bool set_cookie);
  void startSnapshot(const Request& req);
  void onSnapshotTimer();
  void startMjpeg(Request&& req, std::string_view query);
  void refuse(unsigned version, http::status status, std::string_view message, bool close);

  // Writes `res` (kept alive in res_), then reads the next request or closes.
  template <class Body>
  void send(http::response<Body>&& res);
  void onWrite(bool close, beast::error_code ec);
  void close();
  void drain();  // reads and drops until EOF or the linger timeout, then closes

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<State> state_;
  std::optional<ConnectionGuard> guard_;  // handed on when the connection is upgraded
  std::shared_ptr<void> res_;             // the response being written

  // A /snapshot.jpg request waiting for a JPEG newer than `snapshot_before_`.
  struct Snapshot {
    unsigned version = 11;
    bool keep_alive = true;
    bool head = false;
    std::shared_ptr<const Jpeg> before;  // latest() when the request came
    std::chrono::steady_clock::time_point deadline;
  };
  std::optional<Snapshot> snapshot_;
  asio::steady_timer snapshot_timer_;
};

}  // namespace irpos::dashboard
