#include "irpos/app/frame_slot.hpp"

namespace irpos::app {

bool FrameSlot::put(Frame&& frame) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return false;
    if (frame_) ++dropped_;
    frame_ = std::move(frame);
    ++accepted_;
  }
  ready_.notify_one();
  return true;
}

bool FrameSlot::putWhenFree(Frame&& frame) {
  {
    std::unique_lock lock(mutex_);
    free_.wait(lock, [this] { return !frame_.has_value() || closed_; });
    if (closed_) return false;
    frame_ = std::move(frame);
    ++accepted_;
  }
  ready_.notify_one();
  return true;
}

std::optional<Frame> FrameSlot::take(std::chrono::nanoseconds timeout) {
  std::optional<Frame> f;
  {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [this] { return frame_.has_value() || closed_; });
    f = std::move(frame_);
    frame_.reset();  // a moved-from optional still holds a value
  }
  if (f) free_.notify_one();
  return f;
}

void FrameSlot::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
  free_.notify_all();
}

bool FrameSlot::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::uint64_t FrameSlot::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::uint64_t FrameSlot::accepted() const {
  std::lock_guard lock(mutex_);
  return accepted_;
}

}  // namespace irpos::app
