#include "foxglove_session.hpp"

#include <array>

#include "ws_accept.hpp"

namespace irpos::dashboard {

template <class Stream>
FoxgloveSession<Stream>::FoxgloveSession(Stream&& stream, ConnectionGuard guard,
                                         std::string_view subprotocol)
    : ws_(std::move(stream)),
      state_(guard.shared()),
      guard_(std::move(guard)),
      subprotocol_(subprotocol),
      poll_timer_(ws_.get_executor()),
      pending_(channels::channels().size()),
      subscriptions_(channels::channels().size()) {}

template <class Stream>
FoxgloveSession<Stream>::~FoxgloveSession() {
  state_->hub.remove(this);
  state_->removeFoxglove(this);
  for (std::size_t i = 0; i < channels::channels().size(); ++i) {
    if (subscriptions_.subscription(i)) state_->countSubscriber(i, -1);
  }
  if (counted_) state_->metrics.foxglove_clients.fetch_sub(1);
}

template <class Stream>
void FoxgloveSession<Stream>::run(Request&& req) {
  prepareAccept(ws_, state_->options, [protocol = subprotocol_](websocket::response_type& res) {
    res.set(http::field::sec_websocket_protocol,
            beast::string_view(protocol.data(), protocol.size()));
  });
  ws_.async_accept(req, beast::bind_front_handler(&FoxgloveSession::onAccept, shared_from_this()));
}

template <class Stream>
void FoxgloveSession<Stream>::onAccept(beast::error_code ec) {
  if (ec) return;
  open_ = true;
  counted_ = true;
  state_->metrics.foxglove_clients.fetch_add(1);
  state_->addFoxglove(this, weak_from_this());
  queueControl(state_->foxglove_server_info);
  queueControl(state_->foxglove_advertise);
  doRead();
}

template <class Stream>
void FoxgloveSession<Stream>::doRead() {
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->onRead(ec);
  });
}

template <class Stream>
void FoxgloveSession<Stream>::onRead(beast::error_code ec) {
  if (ec) {
    // Closed, timed out, or too big (Beast has sent close code 1009 then): the session ends.
    open_ = false;
    poll_timer_.cancel();
    return;
  }
  if (ws_.got_text()) {
    const auto data = read_buffer_.cdata();
    handleText({static_cast<const char*>(data.data()), data.size()});
  } else {
    state_->metrics.foxglove_requests_rejected.fetch_add(1);
    queueControl(foxglove::statusJson(foxglove::Level::kError,
                                      "binary messages are not accepted: this server offers no "
                                      "clientPublish or services"));
  }
  read_buffer_.clear();
  doRead();
}

template <class Stream>
void FoxgloveSession<Stream>::handleText(std::string_view text) {
  const foxglove::ClientMessage m = foxglove::parseClientMessage(text);
  if (m.kind == foxglove::ClientMessage::Kind::kRejected) {
    state_->metrics.foxglove_requests_rejected.fetch_add(1);
    return queueControl(foxglove::statusJson(m.level, m.error));
  }
  apply(m);
}

template <class Stream>
void FoxgloveSession<Stream>::apply(const foxglove::ClientMessage& message) {
  std::vector<std::size_t> changed;
  const std::vector<std::string> problems = subscriptions_.apply(message, changed);
  const auto table = channels::channels();
  bool image_changed = false;
  for (std::size_t i : changed) {
    const bool on = subscriptions_.subscription(i).has_value();
    state_->countSubscriber(i, on ? 1 : -1);
    if (!on) pending_.clear(i);
    if (table[i].input == channels::Input::kImage) image_changed = true;
    // A latched channel's message goes out at once.
    if (on) {
      if (auto latched = state_->latched(i)) queueData(i, {latched->payload, latched->stamp_ns});
    }
  }
  if (image_changed) {
    bool any = false;
    for (std::size_t i = 0; i < table.size(); ++i) {
      any = any || (table[i].input == channels::Input::kImage &&
                    subscriptions_.subscription(i).has_value());
    }
    watchFrames(any);
  }
  if (!problems.empty()) state_->metrics.foxglove_requests_rejected.fetch_add(1);
  for (const std::string& p : problems) {
    queueControl(foxglove::statusJson(foxglove::Level::kError, p));
  }
}

template <class Stream>
void FoxgloveSession<Stream>::watchFrames(bool on) {
  if (on == watching_frames_) return;
  watching_frames_ = on;
  if (on) {
    state_->hub.add(this, std::weak_ptr<FrameListener>(weak_from_this()), state_->hub.maxFps());
    takeJpeg();  // the latest frame right away, if there is one
  } else {
    state_->hub.remove(this);
    last_jpeg_.reset();
  }
}

template <class Stream>
void FoxgloveSession<Stream>::sendData(std::size_t channel,
                                       std::shared_ptr<const channels::Bytes> payload,
                                       std::int64_t stamp_ns) {
  asio::post(ws_.get_executor(),
             [self = shared_from_this(), channel, p = std::move(payload), stamp_ns]() mutable {
               self->queueData(channel, {std::move(p), stamp_ns});
             });
}

template <class Stream>
void FoxgloveSession<Stream>::onJpeg() {
  asio::post(ws_.get_executor(), [self = shared_from_this()] { self->takeJpeg(); });
}

template <class Stream>
void FoxgloveSession<Stream>::takeJpeg() {
  if (!open_ || !watching_frames_) return;
  auto jpeg = state_->hub.latest();
  if (!jpeg || jpeg == last_jpeg_) return;
  const auto table = channels::channels();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].input != channels::Input::kImage || !subscriptions_.subscription(i)) continue;
    if (auto payload = state_->imageMessage(i, jpeg)) queueData(i, {payload, jpeg->stamp_ns});
  }
  last_jpeg_ = std::move(jpeg);
}

template <class Stream>
void FoxgloveSession<Stream>::queueControl(std::string text) {
  if (!open_) return;
  if (control_.size() >= kMaxControl) {
    // Answers pile up: the client sends and does not read. Nothing it could be told reaches it.
    state_->metrics.clients_timed_out.fetch_add(1);
    return fail();
  }
  control_.push_back(std::move(text));
  maybeWrite();
}

template <class Stream>
void FoxgloveSession<Stream>::queueData(std::size_t channel, Data data) {
  if (!open_ || !subscriptions_.subscription(channel)) return;
  if (pending_.put(channel, std::move(data))) {
    state_->metrics.foxglove_messages_dropped.fetch_add(1);
  }
  maybeWrite();
}

template <class Stream>
void FoxgloveSession<Stream>::maybeWrite() {
  if (!open_ || writing_ || polling_ || (control_.empty() && pending_.empty())) return;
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
  writing_ = true;
  auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onWrite(ec); };
  if (!control_.empty()) {
    current_text_ = std::move(control_.front());
    control_.pop_front();
    ws_.text(true);
    ws_.async_write(asio::buffer(current_text_), std::move(done));
    return;
  }
  auto [channel, data] = *pending_.take();
  current_data_ = std::move(data);
  current_header_ = foxglove::messageDataHeader(*subscriptions_.subscription(channel),
                                                static_cast<std::uint64_t>(current_data_.stamp_ns));
  const std::array<asio::const_buffer, 2> buffers{asio::buffer(current_header_),
                                                  asio::buffer(*current_data_.payload)};
  ws_.binary(true);
  ws_.async_write(buffers, std::move(done));
}

template <class Stream>
void FoxgloveSession<Stream>::onWrite(beast::error_code ec) {
  writing_ = false;
  current_text_.clear();
  current_data_ = {};
  if (ec) {
    open_ = false;
    return;
  }
  state_->metrics.foxglove_messages_sent.fetch_add(1);
  maybeWrite();
}

template <class Stream>
void FoxgloveSession<Stream>::fail() {
  open_ = false;
  poll_timer_.cancel();
  beast::get_lowest_layer(ws_).close();
}

template class FoxgloveSession<PlainStream>;
template class FoxgloveSession<TlsStream>;

}  // namespace irpos::dashboard
