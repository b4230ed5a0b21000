#include "ws_session.hpp"

namespace irpos::dashboard {

WsSession::WsSession(tcp::socket&& socket, ConnectionGuard guard)
    : ws_(std::move(socket)), state_(guard.shared()), guard_(std::move(guard)) {}

WsSession::~WsSession() {
  state_->removeWs(this);
  if (counted_) state_->metrics.ws_clients.fetch_sub(1);
}

void WsSession::run(Request&& req) {
  beast::get_lowest_layer(ws_).expires_never();  // the websocket timeouts take over
  websocket::stream_base::timeout timeouts{};
  timeouts.handshake_timeout = state_->options.write_timeout;
  timeouts.idle_timeout = state_->options.idle_timeout;
  timeouts.keep_alive_pings = true;
  ws_.set_option(timeouts);
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::server, "irpos-dashboard"); }));
  ws_.read_message_max(state_->options.ws_message_limit);
  ws_.text(true);
  ws_.async_accept(req, beast::bind_front_handler(&WsSession::onAccept, shared_from_this()));
}

void WsSession::onAccept(beast::error_code ec) {
  if (ec) return;
  open_ = true;
  counted_ = true;
  state_->metrics.ws_clients.fetch_add(1);
  state_->addWs(this, weak_from_this());
  queue(std::make_shared<const std::string>(state_->hello_json), false);
  queue(std::make_shared<const std::string>(statusJson(state_->figures())), false);
  doRead();
}

void WsSession::doRead() {
  // Messages from the page are not used; reading keeps pings, pongs and close frames going.
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) {
      self->open_ = false;
      return;
    }
    self->read_buffer_.clear();
    self->doRead();
  });
}

void WsSession::send(std::shared_ptr<const std::string> message, bool is_fix) {
  asio::post(ws_.get_executor(), [self = shared_from_this(), m = std::move(message), is_fix] {
    self->queue(m, is_fix);
  });
}

void WsSession::queue(std::shared_ptr<const std::string> message, bool is_fix) {
  if (!open_) return;
  if (!writing_) {
    current_ = std::move(message);
    return writeNext();
  }
  if (is_fix) {
    if (pending_fix_) state_->metrics.ws_fixes_decimated.fetch_add(1);
    pending_fix_ = std::move(message);
  } else {
    pending_status_ = std::move(message);  // a newer status replaces an older one
  }
}

void WsSession::writeNext() {
  writing_ = true;
  ws_.async_write(
      asio::buffer(*current_),
      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onWrite(ec); });
}

void WsSession::onWrite(beast::error_code ec) {
  writing_ = false;
  current_.reset();
  if (ec) {
    open_ = false;
    return;
  }
  state_->metrics.ws_messages_sent.fetch_add(1);
  if (pending_status_) {
    current_ = std::move(pending_status_);
  } else if (pending_fix_) {
    current_ = std::move(pending_fix_);
  } else {
    return;
  }
  writeNext();
}

}  // namespace irpos::dashboard
