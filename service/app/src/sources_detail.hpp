// Internal to the sources: frame pacing, the VideoCapture reader that file: and v4l2: share
// (capture_source.cpp), and the rows of the scheme table, one per source file.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>
#include <vector>

#include "irpos/app/source.hpp"

namespace irpos::app::detail {

// Sleeps to the next frame time. A consumer that falls behind is resynchronised instead of
// getting a burst of frames to catch up.
class Pacer {
 public:
  void wait(std::chrono::nanoseconds period) {
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      due_ = now;
      return;
    }
    due_ += period;
    if (due_ + period < now) due_ = now;
    std::this_thread::sleep_until(due_);
  }

 private:
  bool started_ = false;
  std::chrono::steady_clock::time_point due_;
};

inline std::chrono::nanoseconds framePeriod(double fps) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / fps));
}

// A cv::VideoCapture as a FrameSource, converted to 8-bit mono. A file (`live` false) ends at its
// last frame and is paced at its frame rate when `realtime`. A camera is read on a thread of its
// own (interrupt() ends a read that blocks); it is lost when a read fails or gives no frame
// within `stall_timeout` (0: waits for ever).
std::unique_ptr<FrameSource> captureSource(const std::string& uri, cv::VideoCapture capture,
                                           bool live, bool realtime,
                                           std::chrono::nanoseconds stall_timeout = {});

// The OpenCV backends a file: source tries, in order, from those OpenCV can open a name with
// (cv::videoio_registry::getStreamBackends()): FFmpeg first, then the others that read files
// (GStreamer, image sequences, MJPEG, ...), never a camera driver. V4L2 and gphoto2 take a
// file name as a device to look for: gphoto2 then autodetects USB cameras, loading its port
// plugins and enumerating the bus (and leaking what libusb hands it), for a file that is no
// camera at all. OpenCV's CAP_ANY would try them all.
std::vector<cv::VideoCaptureAPIs> fileBackends(const std::vector<cv::VideoCaptureAPIs>& stream);

// The table's rows, each defined in its own file (<name>_source.cpp).
SourceScheme simScheme();
SourceScheme dirScheme();
SourceScheme fileScheme();
SourceScheme v4l2Scheme();
SourceScheme gstScheme();

}  // namespace irpos::app::detail
