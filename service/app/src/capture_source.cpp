// The cv::VideoCapture reader that file:, v4l2: and gst: share, converted to 8-bit mono.
#include <spdlog/fmt/fmt.h>

#include <condition_variable>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "irpos/app/clock.hpp"
#include "sources_detail.hpp"

namespace irpos::app::detail {
namespace {

using std::chrono::nanoseconds;

// Mono 8-bit from whatever the capture gives; a copy, as VideoCapture reuses its buffer.
std::optional<cv::Mat> toGray(const cv::Mat& in) {
  cv::Mat out;
  if (in.type() == CV_8UC1) {
    out = in.clone();
  } else if (in.type() == CV_8UC2) {  // YUYV
    cv::cvtColor(in, out, cv::COLOR_YUV2GRAY_YUY2);
  } else if (in.type() == CV_8UC3) {
    cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
  } else if (in.type() == CV_8UC4) {
    cv::cvtColor(in, out, cv::COLOR_BGRA2GRAY);
  } else if (in.type() == CV_16UC1) {  // Y16: keep the top bits
    in.convertTo(out, CV_8U, 1.0 / 256);
  } else {
    return std::nullopt;
  }
  return out;
}

// What one read gave.
struct ReadResult {
  enum class Outcome {
    kFrame,        // `raw` holds an image
    kNoFrame,      // VideoCapture::read failed or gave an empty image (a file's end, a lost camera)
    kInterrupted,  // interrupt() came first
    kStalled,      // no answer within the stall timeout: the read still waits in the camera
  };
  Outcome outcome = Outcome::kNoFrame;
  cv::Mat raw;                // as read (the capture may reuse its buffer: copy before keeping)
  std::int64_t stamp_ns = 0;  // steady clock when the read returned, ns
};

ReadResult readFrom(cv::VideoCapture& capture) {
  ReadResult r;
  const bool ok = capture.read(r.raw) && !r.raw.empty();
  r.stamp_ns = steadyNowNs();
  r.outcome = ok ? ReadResult::Outcome::kFrame : ReadResult::Outcome::kNoFrame;
  return r;
}

// A camera's reads on a thread of their own, one read for each read() call, so that a read that
// blocks (an RTSP camera that stops sending without closing the stream, a hung USB camera)
// neither holds shutdown (interrupt() makes a waiting read() return at once) nor hides the loss
// (read() gives up after the stall timeout). The thread owns the capture through the shared
// state; a source destroyed while a read still blocks leaves the thread behind, detached, to end
// when that read returns (or with the process), so nothing it touches is freed under it.
class CameraReader {
 public:
  explicit CameraReader(cv::VideoCapture capture) : shared_(std::make_shared<Shared>()) {
    shared_->capture = std::move(capture);
    thread_ = std::thread([s = shared_] { loop(*s); });
  }
  ~CameraReader() {
    bool reading = false;
    {
      std::lock_guard lock(shared_->mutex);
      shared_->stopped = true;
      reading = shared_->reading;
    }
    shared_->cv.notify_all();
    if (reading) {
      thread_.detach();  // blocked in the camera: it ends when the read returns
    } else {
      thread_.join();  // waiting for work: it sees `stopped` and ends now
    }
  }
  CameraReader(const CameraReader&) = delete;
  CameraReader& operator=(const CameraReader&) = delete;

  // The next read's result, waiting at most `stall_timeout` (0: for ever) for it. After
  // kStalled the read goes on in the camera: make no further read() (the source is lost).
  ReadResult read(std::chrono::nanoseconds stall_timeout) {
    std::unique_lock lock(shared_->mutex);
    ReadResult r;
    r.outcome = ReadResult::Outcome::kInterrupted;
    if (shared_->stopped) return r;
    shared_->wanted = true;
    shared_->cv.notify_all();
    const auto answered = [this] { return shared_->done || shared_->stopped; };
    if (stall_timeout.count() <= 0) {
      shared_->cv.wait(lock, answered);
    } else if (!shared_->cv.wait_for(lock, stall_timeout, answered)) {
      r.outcome = ReadResult::Outcome::kStalled;
      return r;
    }
    if (!shared_->done) return r;
    shared_->done = false;
    return std::move(shared_->result);
  }
  // Any thread: a read() waiting now, and every later one, returns kInterrupted.
  void interrupt() {
    {
      std::lock_guard lock(shared_->mutex);
      shared_->stopped = true;
    }
    shared_->cv.notify_all();
  }

 private:
  struct Shared {
    std::mutex mutex;
    std::condition_variable cv;
    cv::VideoCapture capture;  // used by the reader thread only
    bool wanted = false;       // read() asks for a frame
    bool reading = false;      // the thread is inside capture.read()
    bool done = false;         // `result` holds a frame read() has not taken yet
    bool stopped = false;      // interrupted or destroyed
    ReadResult result;
  };

  static void loop(Shared& s) {
    std::unique_lock lock(s.mutex);
    while (true) {
      s.cv.wait(lock, [&s] { return s.wanted || s.stopped; });
      if (s.stopped) return;
      s.wanted = false;
      s.reading = true;
      lock.unlock();
      ReadResult r = readFrom(s.capture);
      lock.lock();
      s.reading = false;
      if (s.stopped) return;
      s.result = std::move(r);
      s.done = true;
      s.cv.notify_all();
    }
  }

  std::shared_ptr<Shared> shared_;
  std::thread thread_;
};

class CaptureSource final : public FrameSource {
 public:
  CaptureSource(const std::string& uri, cv::VideoCapture capture, bool live, bool realtime,
                std::chrono::nanoseconds stall_timeout)
      : FrameSource(uri), live_(live), realtime_(realtime), stall_timeout_(stall_timeout) {
    const double fps = capture.get(cv::CAP_PROP_FPS);
    period_ = framePeriod(fps > 0 && fps < 1000 ? fps : 30.0);
    // A camera's read may block for ever; a file's returns.
    if (live_) {
      reader_.emplace(std::move(capture));
    } else {
      capture_ = std::move(capture);
    }
    setState(SourceState::kStreaming);
  }

  std::optional<Frame> next() override {
    if (state() != SourceState::kStreaming) return std::nullopt;
    ReadResult read = reader_ ? reader_->read(stall_timeout_) : readFrom(capture_);
    switch (read.outcome) {
      case ReadResult::Outcome::kFrame:
        break;
      case ReadResult::Outcome::kNoFrame:
        if (live_) {
          setState(SourceState::kLost, uri() + ": no frame from the camera (disconnected?)");
        } else {
          setState(SourceState::kEnded);
        }
        return std::nullopt;
      case ReadResult::Outcome::kInterrupted:
        setState(SourceState::kLost, uri() + ": interrupted (shutting down)");
        return std::nullopt;
      case ReadResult::Outcome::kStalled:
        setState(SourceState::kLost,
                 fmt::format("{}: no frame from the camera for {:g} s (stalled; "
                             "camera_stall_timeout_s)",
                             uri(), std::chrono::duration<double>(stall_timeout_).count()));
        return std::nullopt;
    }
    cv::Mat& raw = read.raw;
    const std::int64_t now = read.stamp_ns;
    // A camera that only streams MJPEG gives the compressed buffer as one row without RGB
    // conversion.
    if (raw.rows == 1 && raw.type() == CV_8UC1) raw = cv::imdecode(raw, cv::IMREAD_GRAYSCALE);
    auto gray = raw.empty() ? std::nullopt : toGray(raw);
    if (!gray) {
      setState(SourceState::kLost, uri() + ": unsupported pixel format (OpenCV type " +
                                       std::to_string(raw.type()) + ")");
      return std::nullopt;
    }
    if (!live_ && realtime_) pacer_.wait(period_);
    Frame f;
    f.image = std::move(*gray);
    f.sequence = sequence_;
    f.stamp_ns = live_ ? now : static_cast<std::int64_t>(sequence_) * period_.count();
    f.discontinuity = sequence_ == 0;
    ++sequence_;
    updateStatus([](SourceStatus& s) { ++s.frames; });
    return f;
  }

  void interrupt() override {
    if (reader_) reader_->interrupt();
  }

 private:
  cv::VideoCapture capture_;            // a file's capture, read here
  std::optional<CameraReader> reader_;  // a camera's capture, read on its own thread
  bool live_;
  bool realtime_;
  std::chrono::nanoseconds stall_timeout_;  // a camera's read given up after this (0: never)
  nanoseconds period_{};
  Pacer pacer_;
  std::uint64_t sequence_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> captureSource(const std::string& uri, cv::VideoCapture capture,
                                           bool live, bool realtime,
                                           std::chrono::nanoseconds stall_timeout) {
  return std::make_unique<CaptureSource>(uri, std::move(capture), live, realtime, stall_timeout);
}

}  // namespace irpos::app::detail
