#include "http_session.hpp"

#include <array>
#include <cmath>
#include <string>

#include "mjpeg_session.hpp"
#include "static_files.hpp"
#include "ws_session.hpp"

namespace irpos::dashboard {
namespace {

bool isApiPath(std::string_view p) {
  return p == "/stream.mjpg" || p == "/snapshot.jpg" || p == "/ws" || p == "/api/status" ||
         p == "/metrics";
}

}  // namespace

HttpSession::HttpSession(tcp::socket&& socket, ConnectionGuard guard)
    : stream_(std::move(socket)),
      state_(guard.shared()),
      guard_(std::move(guard)),
      snapshot_timer_(stream_.get_executor()) {}

HttpSession::~HttpSession() {
  state_->hub.remove(this);
}

void HttpSession::run() {
  asio::dispatch(stream_.get_executor(),
                 beast::bind_front_handler(&HttpSession::doRead, shared_from_this()));
}

void HttpSession::doRead() {
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(state_->options.header_limit));
  parser_->body_limit(state_->options.body_limit);
  stream_.expires_after(state_->options.idle_timeout);
  http::async_read(
      stream_, buffer_, *parser_,
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
}

void HttpSession::onRead(beast::error_code ec) {
  if (ec == http::error::end_of_stream || ec == asio::error::connection_reset ||
      ec == asio::error::operation_aborted) {
    return close();
  }
  if (ec == beast::error::timeout) {
    state_->metrics.clients_timed_out.fetch_add(1);
    return close();
  }
  if (ec == http::error::header_limit) {
    return refuse(
        11, http::status::request_header_fields_too_large,
        "request header larger than " + std::to_string(state_->options.header_limit) + " bytes",
        true);
  }
  if (ec == http::error::body_limit) {
    return refuse(
        11, http::status::payload_too_large,
        "request body larger than " + std::to_string(state_->options.body_limit) + " bytes", true);
  }
  if (ec) return refuse(11, http::status::bad_request, "malformed request: " + ec.message(), true);
  handle(parser_->release());
}

void HttpSession::refuse(unsigned version, http::status status, std::string_view message,
                         bool close_after) {
  state_->metrics.http_rejected.fetch_add(1);
  send(errorResponse(version, status, message, close_after));
}

void HttpSession::handle(Request&& req) {
  state_->metrics.http_requests.fetch_add(1);
  if (req.version() != 10 && req.version() != 11) {
    return refuse(11, http::status::bad_request, "HTTP/1.0 or HTTP/1.1 only", true);
  }
  const std::string_view target(req.target().data(), req.target().size());
  const Target t = splitTarget(target);
  const Auth auth = checkToken(req, t.query, state_->options.token);
  if (auth == Auth::kRefused) {
    auto res = errorResponse(req.version(), http::status::unauthorized,
                             "access token needed: ?token= or Authorization: Bearer", false);
    res.set(http::field::www_authenticate, "Bearer realm=\"irpos\"");
    state_->metrics.http_rejected.fetch_add(1);
    return send(std::move(res));
  }
  const bool get = req.method() == http::verb::get;
  const bool head = req.method() == http::verb::head;
  if (!get && !head) {
    if (isApiPath(t.path) || sanitizePath(t.path)) {
      auto res = errorResponse(req.version(), http::status::method_not_allowed,
                               "method not allowed: " + std::string(req.method_string().data(),
                                                                    req.method_string().size()),
                               false);
      res.set(http::field::allow, "GET, HEAD");
      state_->metrics.http_rejected.fetch_add(1);
      return send(std::move(res));
    }
  }
  if (t.path == "/ws") {
    if (get && websocket::is_upgrade(req)) {
      std::make_shared<WsSession>(stream_.release_socket(), std::move(*guard_))
          ->run(std::move(req));
      return;
    }
    return refuse(req.version(), http::status::upgrade_required, "/ws is a WebSocket", false);
  }
  if (t.path == "/stream.mjpg") return startMjpeg(std::move(req), t.query);
  if (t.path == "/snapshot.jpg") return startSnapshot(req);
  if (t.path == "/api/status") {
    return send(
        textResponse(req, http::status::ok, statusJson(state_->figures()), "application/json"));
  }
  if (t.path == "/metrics") {
    return send(textResponse(req, http::status::ok,
                             prometheusText(state_->metrics, state_->figures()),
                             "text/plain; version=0.0.4; charset=utf-8"));
  }
  serveStatic(req, t.path, auth == Auth::kQuery);
}

void HttpSession::serveStatic(const Request& req, std::string_view path, bool set_cookie) {
  const auto found = state_->files.find(path);
  if (found.status == StaticFiles::Status::kBadPath) {
    return refuse(req.version(), http::status::bad_request, "path refused", false);
  }
  if (found.status == StaticFiles::Status::kNotFound) {
    return refuse(req.version(), http::status::not_found, "not found", false);
  }
  const auto mime = mimeType(found.file.filename().string());
  const auto prepare = [&](auto& res, std::uint64_t size) {
    res.set(http::field::server, "irpos-dashboard");
    res.set(http::field::content_type, bsv(mime));
    res.set(http::field::cache_control, "no-cache");
    res.set("X-Content-Type-Options", "nosniff");
    if (set_cookie) res.set(http::field::set_cookie, tokenCookie(state_->options.token));
    res.content_length(size);
    res.keep_alive(req.keep_alive());
  };
  beast::error_code ec;
  http::file_body::value_type body;
  body.open(found.file.c_str(), beast::file_mode::scan, ec);
  if (ec) return refuse(req.version(), http::status::not_found, "not found", false);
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

void HttpSession::startMjpeg(Request&& req, std::string_view query) {
  double fps = state_->options.max_fps;
  if (const auto q = queryParam(query, "fps")) {
    try {
      std::size_t used = 0;
      fps = std::stod(*q, &used);
      if (used != q->size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      fps = std::nan("");
    }
    if (!(fps > 0) || !std::isfinite(fps)) {
      return refuse(req.version(), http::status::bad_request,
                    "fps: '" + *q + "' must be a number > 0", false);
    }
  }
  if (req.method() == http::verb::head) {
    return send(textResponse(req, http::status::ok, "", MjpegSession::contentType()));
  }
  std::make_shared<MjpegSession>(std::move(stream_), std::move(*guard_),
                                 std::min(fps, state_->options.max_fps))
      ->run();
}

void HttpSession::startSnapshot(const Request& req) {
  snapshot_ = Snapshot{req.version(), req.keep_alive(), req.method() == http::verb::head,
                       state_->hub.latest(),
                       std::chrono::steady_clock::now() + state_->options.snapshot_wait};
  state_->hub.add(this, weak_from_this(), state_->hub.maxFps());
  stream_.expires_never();  // the timer below bounds the wait
  snapshot_timer_.expires_at(snapshot_->deadline);
  snapshot_timer_.async_wait(
      [self = shared_from_this()](beast::error_code) { self->onSnapshotTimer(); });
}

void HttpSession::onJpeg() {
  asio::post(stream_.get_executor(), [self = shared_from_this()] {
    if (self->snapshot_) self->snapshot_timer_.cancel();
  });
}

void HttpSession::onSnapshotTimer() {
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
    auto res =
        errorResponse(s.version, http::status::service_unavailable, "no frame yet", !s.keep_alive);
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

template <class Body>
void HttpSession::send(http::response<Body>&& res) {
  auto sp = std::make_shared<http::response<Body>>(std::move(res));
  res_ = sp;
  const bool close_after = sp->need_eof();
  stream_.expires_after(state_->options.write_timeout);
  http::async_write(stream_, *sp,
                    [self = shared_from_this(), close_after](beast::error_code ec, std::size_t) {
                      self->onWrite(close_after, ec);
                    });
}

void HttpSession::onWrite(bool close_after, beast::error_code ec) {
  res_.reset();
  if (ec == beast::error::timeout) state_->metrics.clients_timed_out.fetch_add(1);
  if (ec || close_after) return close();
  doRead();
}

void HttpSession::close() {
  // Lingering close: after our FIN, read and drop what the client still sends (e.g. the rest of
  // an over-long request) for a moment, so the kernel does not answer it with a reset that
  // could destroy the error response before the client has read it.
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  if (ec) return stream_.close();
  stream_.expires_after(std::chrono::milliseconds(500));
  drain();
}

void HttpSession::drain() {
  auto junk = std::make_shared<std::array<char, 4096>>();
  stream_.async_read_some(asio::buffer(*junk),
                          [self = shared_from_this(), junk](beast::error_code ec, std::size_t) {
                            if (ec) return self->stream_.close();
                            self->drain();
                          });
}

}  // namespace irpos::dashboard
