// The cv::VideoCapture reader that file: and v4l2: share, converted to 8-bit mono.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

class CaptureSource final : public FrameSource {
 public:
  CaptureSource(const std::string& uri, cv::VideoCapture capture, bool live, bool realtime)
      : FrameSource(uri), capture_(std::move(capture)), live_(live), realtime_(realtime) {
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    period_ = framePeriod(fps > 0 && fps < 1000 ? fps : 30.0);
    setState(SourceState::kStreaming);
  }

  std::optional<Frame> next() override {
    if (state() != SourceState::kStreaming) return std::nullopt;
    cv::Mat raw;
    if (!capture_.read(raw) || raw.empty()) {
      if (live_) {
        setState(SourceState::kLost, uri() + ": no frame from the camera (disconnected?)");
      } else {
        setState(SourceState::kEnded);
      }
      return std::nullopt;
    }
    const std::int64_t now = steadyNowNs();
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

 private:
  cv::VideoCapture capture_;
  bool live_;
  bool realtime_;
  nanoseconds period_{};
  Pacer pacer_;
  std::uint64_t sequence_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> captureSource(const std::string& uri, cv::VideoCapture capture,
                                           bool live, bool realtime) {
  return std::make_unique<CaptureSource>(uri, std::move(capture), live, realtime);
}

}  // namespace irpos::app::detail
