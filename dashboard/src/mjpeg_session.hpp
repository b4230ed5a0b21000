// GET /stream.mjpg: multipart/x-mixed-replace as mjpg-streamer and ustreamer send it. Each part:
//   --irposframe\r\nContent-Type: image/jpeg\r\nContent-Length: N\r\nX-Timestamp: S.US\r\n\r\n
//   <JPEG>\r\n
// The latest JPEG wins: at most one part is being written, and a JPEG that arrives meanwhile
// only marks "newer frame there"; parts are at most `fps` a second (phase-locked, so jitter
// does not lower the rate). A part is written only once the previous one has left the socket
// (the client acknowledged every byte: SIOCOUTQ is 0), so a client slower than the stream is
// sent the latest frame when it has taken the last one, not a backlog from the kernel's send
// buffer. A write not finished, or a socket not drained, within the write timeout closes the
// client (a client that stops reading costs one JPEG reference, never a queue).
// Over TLS (TlsStream) the same; SIOCOUTQ counts the encrypted bytes.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "frame_hub.hpp"
#include "net.hpp"
#include "send_gate.hpp"

namespace irpos::dashboard {

inline constexpr const char* kMjpegBoundary = "irposframe";
// "multipart/x-mixed-replace;boundary=irposframe"
std::string mjpegContentType();

template <class Stream>
class MjpegSession : public FrameListener,
                     public std::enable_shared_from_this<MjpegSession<Stream>> {
  using Clock = std::chrono::steady_clock;
  using std::enable_shared_from_this<MjpegSession<Stream>>::shared_from_this;
  using std::enable_shared_from_this<MjpegSession<Stream>>::weak_from_this;

 public:
  MjpegSession(Stream&& stream, ConnectionGuard guard, double fps);
  ~MjpegSession() override;

  // Writes the response header, then parts as JPEGs come.
  void run();
  void onJpeg() override;  // encoder thread: posts only

 private:
  void onHeaderWritten(beast::error_code ec);
  void watchPeer();  // notices the client closing while no part is due
  void maybeSend();  // on the strand: a part now, or a timer for when it is due
  void retryAt(Clock::time_point when);
  void writePart(std::shared_ptr<const Jpeg> jpeg);
  void onPartWritten(beast::error_code ec);
  void close();

  beast::tcp_stream& tcp() { return beast::get_lowest_layer(stream_); }

  Stream stream_;
  std::shared_ptr<State> state_;
  ConnectionGuard guard_;
  const Clock::duration interval_;
  asio::steady_timer pace_timer_;     // armed until the next part is due or the next drain check
  std::string header_;                // response header, then each part's header
  std::shared_ptr<const Jpeg> last_;  // the JPEG being (or last) written; kept for the write
  bool started_ = false;              // header written, parts may follow
  bool writing_ = false;
  bool pacing_ = false;  // pace_timer_ armed
  bool closed_ = false;
  Clock::time_point next_due_{};
  SendGate gate_;  // a part only once every byte of the last one is acknowledged (limit 0)
};

}  // namespace irpos::dashboard
