#include "frame_hub.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

namespace irpos::dashboard {

FrameHub::FrameHub(Metrics& metrics, double max_fps, int quality)
    : metrics_(metrics),
      max_fps_(max_fps),
      quality_(quality),
      encoder_([this] { encoderLoop(); }) {}

FrameHub::~FrameHub() {
  stop();
}

void FrameHub::stop() {
  {
    std::lock_guard lock(work_mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  if (encoder_.joinable()) encoder_.join();
}

void FrameHub::offer(const FrameView& frame, std::int64_t now_ns, double fps) {
  if (watchers_.load(std::memory_order_relaxed) == 0 || frame.image.empty()) return;
  const std::int64_t due = next_due_ns_.load(std::memory_order_relaxed);
  if (now_ns < due) return;
  // Phase-locked to the watcher's period, so frame-time jitter does not lower the rate; after a
  // pause, restart from now.
  const std::int64_t interval = interval_ns_.load(std::memory_order_relaxed);
  next_due_ns_.store(now_ns - due > interval ? now_ns + interval : due + interval,
                     std::memory_order_relaxed);
  {
    std::lock_guard lock(work_mutex_);
    if (stopping_) return;
    frame.image.copyTo(pending_.image);  // reuses the buffer when the size is unchanged
    pending_.blobs.assign(frame.blobs.begin(), frame.blobs.end());
    pending_.annotation = toAnnotation(frame.fix, fps);
    pending_.stamp_ns = frame.system_stamp_ns;
    has_pending_ = true;
  }
  metrics_.frames_copied.fetch_add(1, std::memory_order_relaxed);
  work_ready_.notify_one();
}

void FrameHub::add(FrameListener* key, std::weak_ptr<FrameListener> listener, double fps) {
  std::lock_guard lock(listeners_mutex_);
  listeners_[key] = {std::move(listener), std::clamp(fps, 0.1, max_fps_)};
  updateRate();
}

void FrameHub::remove(FrameListener* key) {
  std::lock_guard lock(listeners_mutex_);
  listeners_.erase(key);
  updateRate();
}

void FrameHub::updateRate() {
  double fastest = 0;
  for (const auto& [key, w] : listeners_) fastest = std::max(fastest, w.fps);
  if (fastest > 0) {
    const auto interval = static_cast<std::int64_t>(1e9 / fastest);
    // A new, faster watcher should not wait out the old, longer period.
    if (interval < interval_ns_.load()) next_due_ns_.store(0);
    interval_ns_.store(interval);
  }
  watchers_.store(static_cast<int>(listeners_.size()));
}

std::shared_ptr<const Jpeg> FrameHub::latest() const {
  std::lock_guard lock(listeners_mutex_);
  return latest_;
}

void FrameHub::encoderLoop() {
  Work work;
  cv::Mat annotated;
  std::vector<std::shared_ptr<FrameListener>> notify;
  const std::vector<int> params{cv::IMWRITE_JPEG_QUALITY, quality_};
  while (true) {
    {
      std::unique_lock lock(work_mutex_);
      work_ready_.wait(lock, [this] { return stopping_ || has_pending_; });
      if (stopping_) return;
      std::swap(work, pending_);
      has_pending_ = false;
    }
    auto jpeg = std::make_shared<Jpeg>();
    try {
      annotate(work.image, work.blobs, work.annotation, annotated);
      cv::imencode(".jpg", annotated, jpeg->bytes, params);
    } catch (const cv::Exception& e) {
      spdlog::warn("dashboard: cannot encode frame {}: {}", work.annotation.seq, e.what());
      continue;
    }
    jpeg->seq = work.annotation.seq;
    jpeg->stamp_ns = work.stamp_ns;
    jpeg->width = annotated.cols;
    jpeg->height = annotated.rows;
    metrics_.jpegs_encoded.fetch_add(1, std::memory_order_relaxed);
    {
      std::lock_guard lock(listeners_mutex_);
      latest_ = std::move(jpeg);
      for (const auto& [key, w] : listeners_) {
        if (auto l = w.listener.lock()) notify.push_back(std::move(l));
      }
    }
    for (const auto& l : notify) l->onJpeg();
    notify.clear();  // outside the lock: a session's last reference may go here
  }
}

}  // namespace irpos::dashboard
