#include "ws_session.hpp"

#include "ws_accept.hpp"

namespace irpos::dashboard {

template <class Stream>
WsSession<Stream>::WsSession(Stream&& stream, ConnectionGuard guard)
    : ws_(std::move(stream)),
      state_(guard.shared()),
      guard_(std::move(guard)),
      poll_timer_(ws_.get_executor()) {}

template <class Stream>
WsSession<Stream>::~WsSession() {
  state_->removeWs(this);
  if (counted_) state_->metrics.ws_clients.fetch_sub(1);
}

template <class Stream>
void WsSession<Stream>::run(Request&& req) {
  prepareAccept(ws_, state_->options, [](websocket::response_type&) {});
  ws_.text(true);
  ws_.async_accept(req, beast::bind_front_handler(&WsSession::onAccept, shared_from_this()));
}

template <class Stream>
void WsSession<Stream>::onAccept(beast::error_code ec) {
  if (ec) return;
  open_ = true;
  counted_ = true;
  state_->metrics.ws_clients.fetch_add(1);
  state_->addWs(this, weak_from_this());
  current_ = std::make_shared<const std::string>(state_->hello_json);
  writeNext();
  queue(std::make_shared<const std::string>(statusJson(state_->figures())), false);
  doRead();
}

template <class Stream>
void WsSession<Stream>::doRead() {
  // Messages from the page are not used; reading keeps pings, pongs and close frames going.
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) {
      self->open_ = false;
      self->poll_timer_.cancel();
      return;
    }
    self->read_buffer_.clear();
    self->doRead();
  });
}

template <class Stream>
void WsSession<Stream>::send(std::shared_ptr<const std::string> message, bool is_fix) {
  asio::post(ws_.get_executor(), [self = shared_from_this(), m = std::move(message), is_fix] {
    self->queue(m, is_fix);
  });
}

template <class Stream>
void WsSession<Stream>::queue(std::shared_ptr<const std::string> message, bool is_fix) {
  if (!open_) return;
  // A newer status replaces an older one; a fix replaced unsent counts as decimated.
  if (pending_.put(is_fix ? kFixSlot : kStatusSlot, std::move(message)) && is_fix) {
    state_->metrics.ws_fixes_decimated.fetch_add(1);
  }
  maybeWrite();
}

template <class Stream>
void WsSession<Stream>::maybeWrite() {
  if (!open_ || writing_ || polling_ || pending_.empty()) return;
  const int fd = beast::get_lowest_layer(ws_).socket().native_handle();
  switch (gate_.checkOrPoll(fd, state_->options.ws_unacked_limit, state_->options.write_timeout,
                            poll_timer_, polling_,
                            [self = shared_from_this()] { self->maybeWrite(); })) {
    case SendGate::Verdict::kTimedOut:
      state_->metrics.clients_timed_out.fetch_add(1);
      return fail();
    case SendGate::Verdict::kWait:
      return;
    case SendGate::Verdict::kWrite:
      break;
  }
  current_ = pending_.take()->second;
  writeNext();
}

template <class Stream>
void WsSession<Stream>::writeNext() {
  writing_ = true;
  ws_.async_write(
      asio::buffer(*current_),
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onWrite(ec); });
}

template <class Stream>
void WsSession<Stream>::onWrite(beast::error_code ec) {
  writing_ = false;
  current_.reset();
  if (ec) {
    open_ = false;
    return;
  }
  state_->metrics.ws_messages_sent.fetch_add(1);
  maybeWrite();
}

template <class Stream>
void WsSession<Stream>::fail() {
  open_ = false;
  poll_timer_.cancel();
  beast::get_lowest_layer(ws_).close();
}

template class WsSession<PlainStream>;
template class WsSession<TlsStream>;

}  // namespace irpos::dashboard
