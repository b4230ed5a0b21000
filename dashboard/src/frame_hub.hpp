// The latest annotated JPEG and the thread that makes it. The vision thread offers every frame;
// it is copied (into a recycled buffer) only while someone watches and the encoder is due, at
// most at the highest rate a watcher asked for. The encoder thread annotates and encodes it once
// for all watchers and tells each one (FrameListener::onJpeg), which then takes latest(). One
// frame pending, one in work: nothing queues.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

#include "annotator.hpp"
#include "irpos/dashboard/dashboard.hpp"
#include "metrics.hpp"

namespace irpos::dashboard {

// One encoded frame, shared read-only by every client sending it.
struct Jpeg {
  std::vector<unsigned char> bytes;  // the JPEG file
  std::uint64_t seq = 0;             // frame sequence number
  std::int64_t stamp_ns = 0;         // capture time, system clock, ns since the epoch
  int width = 0;                     // image size, pixels
  int height = 0;
};

// A watcher (MJPEG stream, snapshot request). onJpeg is called from the encoder thread: it must
// only post to the watcher's own strand.
class FrameListener {
 public:
  virtual ~FrameListener() = default;
  virtual void onJpeg() = 0;
};

class FrameHub {
 public:
  // `max_fps`: the highest rate any watcher may ask for; `quality`: JPEG quality 1..100.
  FrameHub(Metrics& metrics, double max_fps, int quality);
  ~FrameHub();
  FrameHub(const FrameHub&) = delete;
  FrameHub& operator=(const FrameHub&) = delete;

  // Joins the encoder; offer() does nothing afterwards.
  void stop();

  // Vision thread. `now_ns`: steady clock; `fps`: processed rate for the overlay.
  void offer(const FrameView& frame, std::int64_t now_ns, double fps);

  // A watcher wanting frames at `fps` (clamped to max_fps), keyed by its address; remove() it
  // before it dies (its destructor).
  void add(FrameListener* key, std::weak_ptr<FrameListener> listener, double fps);
  void remove(FrameListener* key);
  int watchers() const { return watchers_.load(std::memory_order_relaxed); }

  // The newest JPEG, or nullptr before the first.
  std::shared_ptr<const Jpeg> latest() const;

  double maxFps() const { return max_fps_; }

 private:
  // A frame handed from the vision thread to the encoder; swapped, so buffers are reused.
  struct Work {
    cv::Mat image;
    std::vector<vision::Blob> blobs;
    Annotation annotation;
    std::int64_t stamp_ns = 0;
  };
  struct Watcher {
    std::weak_ptr<FrameListener> listener;
    double fps = 0;
  };
  void encoderLoop();
  void updateRate();  // with listeners_mutex_ held

  Metrics& metrics_;
  const double max_fps_;
  const int quality_;

  std::atomic<int> watchers_{0};
  std::atomic<std::int64_t> interval_ns_{0};  // encoder period for the fastest watcher
  std::atomic<std::int64_t> next_due_ns_{0};  // steady clock time of the next copy (vision thread)

  std::mutex work_mutex_;
  std::condition_variable work_ready_;
  Work pending_;  // filled by offer()
  bool has_pending_ = false;
  bool stopping_ = false;

  mutable std::mutex listeners_mutex_;
  std::map<FrameListener*, Watcher> listeners_;
  std::shared_ptr<const Jpeg> latest_;

  std::thread encoder_;
};

}  // namespace irpos::dashboard
