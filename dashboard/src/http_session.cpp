#include "http_session.hpp"

#include <sys/ioctl.h>

#include <algorithm>
#include <array>
#include <string>

#include "foxglove_session.hpp"
#include "host_check.hpp"
#include "irpos/dashboard/request_check.hpp"
#include "mjpeg_session.hpp"
#include "static_files.hpp"
#include "ws_session.hpp"

namespace irpos::dashboard {

template <class Stream>
HttpSession<Stream>::HttpSession(Stream&& stream, std::shared_ptr<State> state)
    : stream_(std::move(stream)),
      fd_(tcp().socket().native_handle()),
      state_(std::move(state)),
      snapshot_timer_(stream_.get_executor()) {}

template <class Stream>
HttpSession<Stream>::~HttpSession() {
  state_->hub.remove(this);
}

template <class Stream>
void HttpSession<Stream>::run() {
  beast::error_code ec;
  const auto peer = tcp().socket().remote_endpoint(ec);
  ConnectionTable::Evictions evict;
  const auto id = state_->connections.admit(ec ? std::string("?") : peer.address().to_string(),
                                            weak_from_this(), evict);
  guard_.emplace(state_, id);
  evictAll(evict);
  asio::dispatch(stream_.get_executor(), [self = shared_from_this()] {
    if (self->state_->tls) return self->detectTls();
    self->doRead();
  });
}

template <class Stream>
void HttpSession<Stream>::detectTls() {
  if constexpr (!kIsTls<Stream>) {
    const auto& o = state_->options;
    tcp().expires_after(std::min(o.header_timeout, o.idle_timeout));
    beast::async_detect_ssl(stream_, buffer_,
                            beast::bind_front_handler(&HttpSession::onDetect, shared_from_this()));
  }
}

template <class Stream>
void HttpSession<Stream>::onDetect(beast::error_code ec, bool tls) {
  if constexpr (!kIsTls<Stream>) {
    if (ec == beast::error::timeout) state_->metrics.clients_timed_out.fetch_add(1);
    if (ec) return close();
    if (!tls) return doRead();  // plain HTTP on the TLS port: redirectToHttps() answers it
    handed_over_ = true;
    std::make_shared<HttpSession<TlsStream>>(TlsStream(std::move(stream_), *state_->tls), state_)
        ->startTls(std::move(*guard_), std::move(buffer_));
  }
}

template <class Stream>
void HttpSession<Stream>::startTls(ConnectionGuard&& guard, beast::flat_buffer&& buffer) {
  if constexpr (kIsTls<Stream>) {
    guard_.emplace(std::move(guard));
    buffer_ = std::move(buffer);
    handshaking_ = true;
    state_->connections.rebind(guard_->id(), weak_from_this());
    // The handshake shares the header deadline of a new connection.
    const auto& o = state_->options;
    tcp().expires_after(std::min(o.header_timeout, o.idle_timeout));
    stream_.async_handshake(
        ssl::stream_base::server, buffer_.data(),
        beast::bind_front_handler(&HttpSession::onHandshake, shared_from_this()));
  }
}

template <class Stream>
void HttpSession<Stream>::onHandshake(beast::error_code ec, std::size_t used) {
  if constexpr (kIsTls<Stream>) {
    buffer_.consume(used);
    handshaking_ = false;
    if (ec == beast::error::timeout) state_->metrics.clients_timed_out.fetch_add(1);
    if (ec) {
      state_->metrics.tls_handshakes_failed.fetch_add(1);
      return tcp().close();  // nothing to say in TLS to a peer that did not finish it
    }
    doRead();
  }
}

template <class Stream>
void HttpSession<Stream>::redirectToHttps(const Request& req) {
  // Host first: never a redirect to a name this dashboard does not have (rebinding, phishing).
  const auto host = req[http::field::host];
  if (std::string why = hostProblem(
          state_->allowed_hosts, std::string_view(host.data(), host.size()),
          std::string_view(req[http::field::origin].data(), req[http::field::origin].size()));
      !why.empty()) {
    return refuse(req.version(), http::status::forbidden, why);
  }
  if (host.empty()) {
    return refuse(req.version(), http::status::bad_request,
                  "this dashboard serves HTTPS only (no Host header to redirect to)");
  }
  const std::string location =
      "https://" + std::string(host) + std::string(req.target().data(), req.target().size());
  if (!state_->options.tls_redirect_http) {
    return refuse(req.version(), http::status::bad_request,
                  "this dashboard serves HTTPS only: https://" + std::string(host) + "/");
  }
  auto res = errorResponse(req.version(), http::status::permanent_redirect,
                           "this dashboard serves HTTPS: " + location, true);
  res.set(http::field::location, bsv(location));
  send(std::move(res));
}

template <class Stream>
void HttpSession<Stream>::evictAll(ConnectionTable::Evictions& evict) {
  for (const auto& e : evict) e->evict();
  state_->metrics.clients_evicted.fetch_add(evict.size());
  evict.clear();
}

template <class Stream>
void HttpSession<Stream>::evict() {
  asio::post(stream_.get_executor(), [self = shared_from_this()] {
    if (self->handed_over_) return;
    self->tcp().close();  // cancels the read; its handler ends the session
  });
}

template <class Stream>
bool HttpSession<Stream>::hasUnreadBytes() const {
  // In its TLS handshake the client's request is on its way as surely as when its bytes wait
  // unread: the ClientHello was read, the rest needs our answer first (bounded by the header
  // deadline, as any pending connection).
  if (handshaking_.load(std::memory_order_relaxed)) return true;
  int bytes = 0;
  return ioctl(fd_, FIONREAD, &bytes) == 0 && bytes > 0;  // TLS: encrypted bytes count too
}

template <class Stream>
void HttpSession<Stream>::doRead() {
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(state_->options.header_limit));
  parser_->body_limit(state_->options.body_limit);
  // Before its first authorised request a connection has the short header deadline for the
  // whole request; a client between keep-alive requests has the idle timeout.
  const auto& o = state_->options;
  tcp().expires_after(client_ ? o.idle_timeout : std::min(o.header_timeout, o.idle_timeout));
  http::async_read(
      stream_, buffer_, *parser_,
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
}

template <class Stream>
void HttpSession<Stream>::onRead(beast::error_code ec) {
  if (ec == http::error::end_of_stream || ec == asio::error::connection_reset ||
      ec == asio::error::operation_aborted || ec == asio::error::bad_descriptor) {
    return close();
  }
  if (ec == beast::error::timeout) {
    state_->metrics.clients_timed_out.fetch_add(1);
    return close();
  }
  if (ec == http::error::header_limit) {
    return refuse(
        11, http::status::request_header_fields_too_large,
        "request header larger than " + std::to_string(state_->options.header_limit) + " bytes");
  }
  if (ec == http::error::body_limit) {
    return refuse(
        11, http::status::payload_too_large,
        "request body larger than " + std::to_string(state_->options.body_limit) + " bytes");
  }
  if (ec) return refuse(11, http::status::bad_request, "malformed request: " + ec.message());
  handle(parser_->release());
}

template <class Stream>
void HttpSession<Stream>::refuse(unsigned version, http::status status, std::string_view message) {
  state_->metrics.http_rejected.fetch_add(1);
  auto res = errorResponse(version, status, message, true);
  if (status == http::status::unauthorized) {
    res.set(http::field::www_authenticate, "Bearer realm=\"irpos\"");
  } else if (status == http::status::method_not_allowed) {
    res.set(http::field::allow, "GET, HEAD");
  } else if (status == http::status::service_unavailable) {
    res.set(http::field::retry_after, "5");
  }
  send(std::move(res));
}

template <class Stream>
void HttpSession<Stream>::handle(Request&& req) {
  state_->metrics.http_requests.fetch_add(1);
  if constexpr (!kIsTls<Stream>) {
    if (state_->tls) return redirectToHttps(req);
  }
  const Decision d =
      decide(req, {state_->options.token, state_->options.max_fps, &state_->allowed_hosts});
  if (d.route == Route::kError) return refuse(req.version(), d.status, d.message);
  ConnectionTable::Evictions evict;
  const bool slot = state_->connections.claim(guard_->id(), evict);
  evictAll(evict);
  if (!slot) {
    state_->metrics.clients_refused.fetch_add(1);
    return refuse(req.version(), http::status::service_unavailable, "too many clients");
  }
  client_ = true;
  switch (d.route) {
    case Route::kWebSocket:
      handed_over_ = true;
      std::make_shared<WsSession<Stream>>(std::move(stream_), std::move(*guard_))
          ->run(std::move(req));
      return;
    case Route::kFoxglove:
      handed_over_ = true;
      std::make_shared<FoxgloveSession<Stream>>(std::move(stream_), std::move(*guard_),
                                                d.subprotocol)
          ->run(std::move(req));
      return;
    case Route::kMjpeg:
      return startMjpeg(std::move(req), d.fps);
    case Route::kSnapshot:
      return startSnapshot(req);
    case Route::kStatus:
      return send(
          textResponse(req, http::status::ok, statusJson(state_->figures()), "application/json"));
    case Route::kMetrics:
      return send(textResponse(req, http::status::ok,
                               prometheusText(state_->metrics, state_->figures()),
                               "text/plain; version=0.0.4; charset=utf-8"));
    case Route::kStatic:
    case Route::kError:
      break;
  }
  serveStatic(req, d.path, d.auth == Auth::kQuery);
}

template <class Stream>
void HttpSession<Stream>::serveStatic(const Request& req, std::string_view path, bool set_cookie) {
  const auto found = state_->files.find(path);
  if (found.status == StaticFiles::Status::kBadPath) {
    return refuse(req.version(), http::status::bad_request, "path refused");
  }
  if (found.status == StaticFiles::Status::kNotFound) {
    return refuse(req.version(), http::status::not_found, "not found");
  }
  const auto mime = mimeType(found.file.filename().string());
  const auto prepare = [&](auto& res, std::uint64_t size) {
    res.set(http::field::server, "irpos-dashboard");
    res.set(http::field::content_type, bsv(mime));
    res.set(http::field::cache_control, "no-cache");
    res.set("X-Content-Type-Options", "nosniff");
    if (set_cookie)
      res.set(http::field::set_cookie, tokenCookie(state_->options.token, kIsTls<Stream>));
    res.content_length(size);
    res.keep_alive(req.keep_alive());
  };
  beast::error_code ec;
  http::file_body::value_type body;
  body.open(found.file.c_str(), beast::file_mode::scan, ec);
  if (ec) return refuse(req.version(), http::status::not_found, "not found");
  const std::uint64_t size = body.size();
  if (req.method() == http::verb::head) {
    http::response<http::empty_body> res{http::status::ok, req.version()};
    prepare(res, size);
    return send(std::move(res));
  }
  http::response<http::file_body> res{std::piecewise_construct, std::make_tuple(std::move(body)),
                                      std::make_tuple(http::status::ok, req.version())};
  prepare(res, size);
  send(std::move(res));
}

template <class Stream>
void HttpSession<Stream>::startMjpeg(Request&& req, double fps) {
  if (req.method() == http::verb::head) {
    return send(textResponse(req, http::status::ok, "", mjpegContentType()));
  }
  handed_over_ = true;
  std::make_shared<MjpegSession<Stream>>(std::move(stream_), std::move(*guard_), fps)->run();
}

template <class Stream>
void HttpSession<Stream>::startSnapshot(const Request& req) {
  snapshot_ = Snapshot{req.version(), req.keep_alive(), req.method() == http::verb::head,
                       state_->hub.latest(),
                       std::chrono::steady_clock::now() + state_->options.snapshot_wait};
  state_->hub.add(this, weak_from_this(), state_->hub.maxFps());
  tcp().expires_never();  // the timer below bounds the wait
  snapshot_timer_.expires_at(snapshot_->deadline);
  snapshot_timer_.async_wait(
      [self = shared_from_this()](beast::error_code) { self->onSnapshotTimer(); });
}

template <class Stream>
void HttpSession<Stream>::onJpeg() {
  asio::post(stream_.get_executor(), [self = shared_from_this()] {
    if (self->snapshot_) self->snapshot_timer_.cancel();
  });
}

template <class Stream>
void HttpSession<Stream>::onSnapshotTimer() {
  if (!snapshot_) return;
  const auto latest = state_->hub.latest();
  const bool timed_out = std::chrono::steady_clock::now() >= snapshot_->deadline;
  if (latest == snapshot_->before && !timed_out) {  // woken by an older notification: wait on
    snapshot_timer_.expires_at(snapshot_->deadline);
    snapshot_timer_.async_wait(
        [self = shared_from_this()](beast::error_code) { self->onSnapshotTimer(); });
    return;
  }
  const Snapshot s = *snapshot_;
  snapshot_.reset();
  state_->hub.remove(this);
  if (!latest) {
    state_->metrics.http_rejected.fetch_add(1);
    auto res = errorResponse(s.version, http::status::service_unavailable, "no frame yet", true);
    res.set(http::field::retry_after, "1");
    return send(std::move(res));
  }
  http::response<http::vector_body<unsigned char>> res{http::status::ok, s.version};
  res.set(http::field::server, "irpos-dashboard");
  res.set(http::field::content_type, "image/jpeg");
  res.set(http::field::cache_control, "no-store");
  res.set("X-Timestamp", timestampText(latest->stamp_ns));
  res.set("X-Frame-Seq", std::to_string(latest->seq));
  res.keep_alive(s.keep_alive);
  if (!s.head) res.body() = latest->bytes;
  res.content_length(latest->bytes.size());
  send(std::move(res));
}

template <class Stream>
template <class Body>
void HttpSession<Stream>::send(http::response<Body>&& res) {
  auto sp = std::make_shared<http::response<Body>>(std::move(res));
  res_ = sp;
  const bool close_after = sp->need_eof();
  tcp().expires_after(state_->options.write_timeout);
  http::async_write(stream_, *sp,
                    [self = shared_from_this(), close_after](beast::error_code ec, std::size_t) {
                      self->onWrite(close_after, ec);
                    });
}

template <class Stream>
void HttpSession<Stream>::onWrite(bool close_after, beast::error_code ec) {
  res_.reset();
  if (ec == beast::error::timeout) state_->metrics.clients_timed_out.fetch_add(1);
  if (ec || close_after) return close();
  state_->connections.release(guard_->id());  // an idle client until the next request
  doRead();
}

template <class Stream>
void HttpSession<Stream>::close() {
  // Lingering close: after our FIN, read and drop what the client still sends (e.g. the rest of
  // an over-long request) for a moment, so the kernel does not answer it with a reset that
  // could destroy the error response before the client has read it. TLS: close_notify first
  // (sent at once; the peer's own close_notify, or the timeout, ends the wait).
  tcp().expires_after(std::chrono::milliseconds(500));
  if constexpr (kIsTls<Stream>) {
    if (!tls_closing_) {
      tls_closing_ = true;
      stream_.async_shutdown([self = shared_from_this()](beast::error_code) { self->close(); });
      return;
    }
  }
  beast::error_code ec;
  tcp().socket().shutdown(tcp::socket::shutdown_send, ec);
  if (ec) return tcp().close();
  drain();
}

template <class Stream>
void HttpSession<Stream>::drain() {
  auto junk = std::make_shared<std::array<char, 4096>>();
  // The TCP layer: what comes now is junk (or a TLS alert), never decrypted.
  tcp().async_read_some(asio::buffer(*junk),
                        [self = shared_from_this(), junk](beast::error_code ec, std::size_t) {
                          if (ec) return self->tcp().close();
                          self->drain();
                        });
}

template class HttpSession<PlainStream>;
template class HttpSession<TlsStream>;

}  // namespace irpos::dashboard
