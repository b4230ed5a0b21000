// GET /foxglove: the Foxglove WebSocket protocol (foxglove_protocol.hpp) over the dashboard's
// connection, after the same Host/Origin, token and TLS checks as /ws. On connect: serverInfo,
// then one advertise of every channel of the table (irpos/channels). The client subscribes and
// unsubscribes; each subscribed channel's messages go out as binary Message Data frames.
//
// Bounded like /ws (send_gate.hpp): one message is being written at a time; behind it wait the
// control messages (serverInfo, advertise, status answers; at most kMaxControl, a client that
// lets more pile up is closed) and at most one message per subscribed channel, replaced by a
// newer one (counted as dropped), taken round-robin; the next is written only while the socket
// holds at most ws_unacked_limit unacknowledged bytes. So a slow client gets the latest message
// of each channel, never a backlog. The image channel watches the frame hub only while
// subscribed: the JPEG is encoded only while someone (MJPEG or Foxglove) wants it.
//
// Hostile input gets a status answer naming what is wrong (malformed JSON, unknown op, unknown
// channel, subscription id in use, binary frames) and the connection stays; a message larger than
// ws_message_limit is closed by Beast with close code 1009 (too big).
#pragma once

#include <chrono>
#include <deque>
#include <memory>
#include <string>

#include "frame_hub.hpp"
#include "irpos/dashboard/foxglove_protocol.hpp"
#include "net.hpp"
#include "responses.hpp"
#include "send_gate.hpp"

namespace irpos::dashboard {

template <class Stream>
class FoxgloveSession : public FoxgloveClient,
                        public FrameListener,
                        public std::enable_shared_from_this<FoxgloveSession<Stream>> {
  using std::enable_shared_from_this<FoxgloveSession<Stream>>::shared_from_this;
  using std::enable_shared_from_this<FoxgloveSession<Stream>>::weak_from_this;

 public:
  // Control messages that may wait at once; more: the client is not reading, it is closed.
  static constexpr std::size_t kMaxControl = 64;

  // `subprotocol`: the one decide() chose (static text).
  FoxgloveSession(Stream&& stream, ConnectionGuard guard, std::string_view subprotocol);
  ~FoxgloveSession() override;

  void run(Request&& req);
  // Any thread: posts to the strand.
  void sendData(std::size_t channel, std::shared_ptr<const channels::Bytes> payload,
                std::int64_t stamp_ns) override;
  void onJpeg() override;  // encoder thread: posts only

 private:
  struct Data {
    std::shared_ptr<const channels::Bytes> payload;  // the message, shared by every client
    std::int64_t stamp_ns = 0;                       // its timestamp, ns since the epoch
  };

  void onAccept(beast::error_code ec);
  void doRead();
  void onRead(beast::error_code ec);
  void handleText(std::string_view text);
  void apply(const foxglove::ClientMessage& message);
  void queueControl(std::string text);
  void queueData(std::size_t channel, Data data);
  void takeJpeg();
  void watchFrames(bool on);
  void maybeWrite();
  void onWrite(beast::error_code ec);
  void fail();

  websocket::stream<Stream> ws_;
  beast::flat_buffer read_buffer_;
  std::shared_ptr<State> state_;
  ConnectionGuard guard_;
  const std::string_view subprotocol_;
  asio::steady_timer poll_timer_;  // armed while waiting for the socket to drain
  bool open_ = false;              // accepted and not failed
  bool counted_ = false;           // in Metrics::foxglove_clients
  bool writing_ = false;
  bool polling_ = false;             // poll_timer_ armed
  bool watching_frames_ = false;     // in the frame hub (an image channel is subscribed)
  SendGate gate_;                    // SIOCOUTQ <= ws_unacked_limit, write timeout
  std::deque<std::string> control_;  // text messages waiting, in order
  LatestSlots<Data> pending_;        // per channel: the newest message not sent yet
  foxglove::Subscriptions subscriptions_;
  std::shared_ptr<const Jpeg> last_jpeg_;  // the JPEG last queued (not queued twice)
  // Being written: a text message, or a data frame (header + payload).
  std::string current_text_;
  Data current_data_;
  foxglove::DataHeader current_header_{};
};

}  // namespace irpos::dashboard
