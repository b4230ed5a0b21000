// file: and v4l2: sources through cv::VideoCapture, converted to 8-bit mono.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "irpos/app/clock.hpp"
#include "sources_detail.hpp"

namespace irpos::app::detail {
namespace {

namespace fs = std::filesystem;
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

// file: and v4l2:. A file ends at its last frame; a camera that stops delivering is lost.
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

std::unique_ptr<FrameSource> openFile(const std::string& uri, const std::string& path,
                                      const SourceOptions& o) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw SourceError(uri + ": no such file '" + path + "'");
  // FFmpeg first: the catch-all also tries GStreamer and image sequences, which log noisily.
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) cap.open(path, cv::CAP_ANY);
  if (!cap.isOpened()) {
    throw SourceError(uri + ": '" + path + "' cannot be opened as a video (format or codec)");
  }
  return std::make_unique<CaptureSource>(uri, std::move(cap), false, o.realtime);
}

std::unique_ptr<FrameSource> openV4l2(const std::string& uri, const std::string& device,
                                      const SourceOptions& o) {
  std::error_code ec;
  if (!fs::exists(device, ec)) throw SourceError(uri + ": no such device '" + device + "'");
  cv::VideoCapture cap(device, cv::CAP_V4L2);
  if (!cap.isOpened()) {
    throw SourceError(uri + ": '" + device +
                      "' cannot be opened (busy, no permission, or not a capture device)");
  }
  // Raw frames (GREY or YUYV), converted to mono here, instead of a round trip through BGR.
  cap.set(cv::CAP_PROP_CONVERT_RGB, 0);
  // The V4L2 backend passes these through: auto exposure 1 = V4L2_EXPOSURE_MANUAL, exposure in
  // the UVC unit of 100 us.
  const auto set = [&](int prop, double value, const char* what) {
    if (!cap.set(prop, value)) spdlog::warn("{}: the camera refused {} = {}", uri, what, value);
  };
  set(cv::CAP_PROP_AUTO_EXPOSURE, 1, "manual exposure");
  set(cv::CAP_PROP_EXPOSURE, o.exposure_us / 100.0, "exposure (100 us units)");
  set(cv::CAP_PROP_GAIN, o.gain, "gain");
  return std::make_unique<CaptureSource>(uri, std::move(cap), true, o.realtime);
}

}  // namespace irpos::app::detail
