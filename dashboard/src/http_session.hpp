// One HTTP/1.1 connection (after Beast's advanced_server): reads requests with header/body
// limits, a header deadline (before the first authorised request) and an idle timeout (between
// keep-alive requests), decides with decide() (request_check.hpp), answers the API, the
// snapshot and static files, and hands the connection over to a WebSocket or MJPEG session.
// Every error answer closes the connection. It is pending in the ConnectionTable until an
// authorised request claims a client slot. All handlers run on the connection's strand.
// With TLS configured the plain session first looks at the first bytes (Beast's detect_ssl): a
// TLS ClientHello hands the connection (and its slot in the table) to an HttpSession<TlsStream>,
// which does the handshake and then the same as here; plain HTTP gets the redirect (or 400).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>

#include "frame_hub.hpp"
#include "net.hpp"
#include "responses.hpp"

namespace irpos::dashboard {

template <class Stream>
class HttpSession : public FrameListener,
                    public Evictable,
                    public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  HttpSession(Stream&& stream, std::shared_ptr<State> state);
  ~HttpSession() override;

  // PlainStream: enters the connection table (evicting older pending connections if over a
  // limit), then reads (or, with TLS configured, detects TLS first).
  void run();
  // TlsStream: takes over an admitted connection whose first bytes (in `buffer`) are a TLS
  // ClientHello; handshakes, then reads.
  void startTls(ConnectionGuard&& guard, beast::flat_buffer&& buffer);
  // Closes the connection (any thread: posts to the strand), unless it was handed over.
  void evict() override;
  bool hasUnreadBytes() const override;
  // A new JPEG while a snapshot request waits (encoder thread: posts only).
  void onJpeg() override;

 private:
  using std::enable_shared_from_this<HttpSession<Stream>>::shared_from_this;
  using std::enable_shared_from_this<HttpSession<Stream>>::weak_from_this;

  void detectTls();  // PlainStream with TLS configured
  void onDetect(beast::error_code ec, bool tls);
  void onHandshake(beast::error_code ec, std::size_t used);
  // A plain request on the TLS port: Host checked, then 308 to https:// (or 400), close.
  void redirectToHttps(const Request& req);
  void doRead();
  void onRead(beast::error_code ec);
  void handle(Request&& req);
  void serveStatic(const Request& req, std::string_view path, bool set_cookie);
  void startSnapshot(const Request& req);
  void onSnapshotTimer();
  void startMjpeg(Request&& req, double fps);
  // An error answer (with WWW-Authenticate, Allow or Retry-After as its status wants), then close.
  void refuse(unsigned version, http::status status, std::string_view message);
  void evictAll(ConnectionTable::Evictions& evict);

  // Writes `res` (kept alive in res_), then reads the next request or closes.
  template <class Body>
  void send(http::response<Body>&& res);
  void onWrite(bool close, beast::error_code ec);
  void close();
  void drain();  // reads and drops until EOF or the linger timeout, then closes

  beast::tcp_stream& tcp() { return beast::get_lowest_layer(stream_); }

  Stream stream_;
  // The socket's descriptor, for hasUnreadBytes() from other threads (the table's lock): once
  // the session closed it the answer only orders evictions, so a stale number does no harm.
  const int fd_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<State> state_;
  std::optional<ConnectionGuard> guard_;  // handed on when the connection is upgraded
  bool client_ = false;                   // an authorised request was read: holds a client slot
  bool handed_over_ = false;              // the socket went to a TLS, WebSocket or MJPEG session
  bool tls_closing_ = false;  // TLS: close_notify sent (or tried), the TCP close follows
  // TLS handshake under way (hasUnreadBytes(), read by the table's callers on any thread).
  std::atomic<bool> handshaking_{false};
  std::shared_ptr<void> res_;  // the response being written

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
