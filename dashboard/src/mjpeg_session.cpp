#include "mjpeg_session.hpp"

#include <algorithm>
#include <array>

#include "irpos/dashboard/request_check.hpp"
#include "messages.hpp"

namespace irpos::dashboard {

std::string mjpegContentType() {
  return std::string("multipart/x-mixed-replace;boundary=") + kMjpegBoundary;
}

template <class Stream>
MjpegSession<Stream>::MjpegSession(Stream&& stream, ConnectionGuard guard, double fps)
    : stream_(std::move(stream)),
      state_(guard.shared()),
      guard_(std::move(guard)),
      // Clamped again here: 1 / fps must fit the clock's duration (decide() clamps ?fps=).
      interval_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(1.0 / std::clamp(fps, kMinFps, 1000.0)))),
      pace_timer_(stream_.get_executor()) {
  state_->metrics.mjpeg_clients.fetch_add(1);
}

template <class Stream>
MjpegSession<Stream>::~MjpegSession() {
  state_->hub.remove(this);
  state_->metrics.mjpeg_clients.fetch_sub(1);
}

template <class Stream>
void MjpegSession<Stream>::run() {
  header_ = "HTTP/1.1 200 OK\r\nServer: irpos-dashboard\r\nContent-Type: " + mjpegContentType() +
            "\r\nCache-Control: no-store, no-cache, must-revalidate\r\nPragma: no-cache\r\n"
            "Connection: close\r\n\r\n";
  tcp().expires_after(state_->options.write_timeout);
  asio::async_write(stream_, asio::buffer(header_),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->onHeaderWritten(ec);
                    });
}

template <class Stream>
void MjpegSession<Stream>::onHeaderWritten(beast::error_code ec) {
  if (ec) return close();
  started_ = true;
  const double fps = 1.0 / std::chrono::duration<double>(interval_).count();
  state_->hub.add(this, weak_from_this(), fps);
  watchPeer();
  maybeSend();  // the latest JPEG right away, if there is one
}

template <class Stream>
void MjpegSession<Stream>::watchPeer() {
  // wait_read on the raw socket bypasses the stream's write timer. The client sends nothing on
  // a stream, so readability means it closed (or sent junk, which is read and dropped). Over
  // TLS the bytes read here are records never decrypted (a close_notify, say): nothing is read
  // through TLS on a stream, so dropping them does not disturb the writes.
  tcp().socket().async_wait(
      tcp::socket::wait_read, [self = shared_from_this()](beast::error_code ec) {
        if (ec || self->closed_) return self->close();
        std::array<char, 512> junk;
        beast::error_code read_ec;
        const std::size_t n = self->tcp().socket().read_some(asio::buffer(junk), read_ec);
        if (read_ec || n == 0) return self->close();
        self->watchPeer();
      });
}

template <class Stream>
void MjpegSession<Stream>::onJpeg() {
  asio::post(stream_.get_executor(), [self = shared_from_this()] { self->maybeSend(); });
}

template <class Stream>
void MjpegSession<Stream>::maybeSend() {
  if (closed_ || !started_ || writing_ || pacing_) return;
  auto jpeg = state_->hub.latest();
  if (!jpeg || jpeg == last_) return;  // nothing new: onJpeg will call again
  const auto now = Clock::now();
  if (now < next_due_) return retryAt(next_due_);
  switch (gate_.check(tcp().socket().native_handle(), 0, state_->options.write_timeout, now)) {
    case SendGate::Verdict::kTimedOut:
      state_->metrics.clients_timed_out.fetch_add(1);
      return close();
    case SendGate::Verdict::kWait:
      return retryAt(now + SendGate::kPoll);
    case SendGate::Verdict::kWrite:
      break;
  }
  next_due_ = now - next_due_ > interval_ ? now + interval_ : next_due_ + interval_;
  writePart(std::move(jpeg));
}

template <class Stream>
void MjpegSession<Stream>::retryAt(Clock::time_point when) {
  pacing_ = true;
  pace_timer_.expires_at(when);
  pace_timer_.async_wait([self = shared_from_this()](beast::error_code) {
    self->pacing_ = false;
    self->maybeSend();
  });
}

template <class Stream>
void MjpegSession<Stream>::writePart(std::shared_ptr<const Jpeg> jpeg) {
  writing_ = true;
  last_ = std::move(jpeg);
  header_ =
      std::string("--") + kMjpegBoundary +
      "\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(last_->bytes.size()) +
      "\r\nX-Timestamp: " + timestampText(last_->stamp_ns) + "\r\n\r\n";
  static constexpr char kCrlf[] = "\r\n";
  const std::array<asio::const_buffer, 3> buffers{asio::buffer(header_), asio::buffer(last_->bytes),
                                                  asio::buffer(kCrlf, 2)};
  tcp().expires_after(state_->options.write_timeout);
  asio::async_write(
      stream_, buffers,
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onPartWritten(ec); });
}

template <class Stream>
void MjpegSession<Stream>::onPartWritten(beast::error_code ec) {
  writing_ = false;
  if (ec) {
    if (ec == beast::error::timeout) state_->metrics.clients_timed_out.fetch_add(1);
    return close();
  }
  state_->metrics.mjpeg_parts_sent.fetch_add(1);
  maybeSend();
}

template <class Stream>
void MjpegSession<Stream>::close() {
  if (closed_) return;
  closed_ = true;
  state_->hub.remove(this);
  pace_timer_.cancel();
  beast::error_code ec;
  tcp().socket().shutdown(tcp::socket::shutdown_both, ec);
  tcp().close();
}

template class MjpegSession<PlainStream>;
template class MjpegSession<TlsStream>;

}  // namespace irpos::dashboard
