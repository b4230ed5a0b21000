// Internal to the sources: frame pacing, the VideoCapture reader that file: and v4l2: share
// (capture_source.cpp), and the rows of the scheme table, one per source file.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>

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
// last frame and is paced at its frame rate when `realtime`; a camera that stops delivering is
// lost.
std::unique_ptr<FrameSource> captureSource(const std::string& uri, cv::VideoCapture capture,
                                           bool live, bool realtime);

// The table's rows, each defined in its own file (<name>_source.cpp).
SourceScheme simScheme();
SourceScheme dirScheme();
SourceScheme fileScheme();
SourceScheme v4l2Scheme();

}  // namespace irpos::app::detail
