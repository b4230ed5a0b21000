// Internal to the sources: frame pacing, and the capture-based openers (capture_source.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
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

std::unique_ptr<FrameSource> openFile(const std::string& uri, const std::string& path,
                                      const SourceOptions& o);
std::unique_ptr<FrameSource> openV4l2(const std::string& uri, const std::string& device,
                                      const SourceOptions& o);

}  // namespace irpos::app::detail
