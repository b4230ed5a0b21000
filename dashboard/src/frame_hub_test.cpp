// The latest-frame hub between the vision thread, its encoder thread and the watchers' threads:
// what the MJPEG sessions rely on, without a server. scripts/sanitize.sh runs it under TSan
// (the hub's own small library, so that TSan does not need the whole Beast server built).
#include "frame_hub.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

namespace irpos::dashboard {
namespace {

// A watcher as a session is one: told on the encoder thread, it takes latest() on its own
// thread (here: the test's watcher thread polls the flag the encoder sets).
class CountingListener final : public FrameListener {
 public:
  void onJpeg() override { told.fetch_add(1, std::memory_order_relaxed); }
  std::atomic<int> told{0};
};

vision::Fix fixOf(std::uint64_t seq) {
  vision::Fix f;
  f.sequence = seq;
  f.status = vision::FixStatus::NoLeds;
  return f;
}

// One vision thread offering frames, four watchers joining and leaving and taking the latest
// JPEG: every watcher is told and gets a JPEG, each sees the sequence only rise, and once all have
// left nothing more is encoded.
TEST(FrameHub, WatchersJoinLeaveAndOnlySeeNewerFrames) {
  Metrics metrics;
  FrameHub hub(metrics, 60, 70);
  const cv::Mat image(48, 64, CV_8UC1, cv::Scalar(20));
  const std::vector<vision::Blob> blobs;
  std::atomic<bool> offering{true};
  std::thread vision_thread([&] {
    std::uint64_t seq = 0;
    while (offering.load()) {
      const vision::Fix fix = fixOf(seq++);
      const auto now = std::chrono::steady_clock::now().time_since_epoch();
      hub.offer({image, fix, blobs, 0, nullptr}, std::chrono::nanoseconds(now).count(), 60);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });

  constexpr int kWatchers = 4;
  std::vector<int> jpegs(kWatchers, 0);
  std::vector<bool> rising(kWatchers, true);
  std::vector<std::thread> watchers;
  for (int w = 0; w < kWatchers; ++w) {
    watchers.emplace_back([&, w] {
      for (int round = 0; round < 3; ++round) {
        auto listener = std::make_shared<CountingListener>();
        hub.add(listener.get(), listener, 30 + 10 * w);
        std::uint64_t last_seq = 0;
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(150);
        while (std::chrono::steady_clock::now() < until) {
          if (listener->told.load() > 0) {
            const auto jpeg = hub.latest();
            if (jpeg && !jpeg->bytes.empty()) {
              if (jpeg->seq < last_seq) rising[w] = false;
              last_seq = jpeg->seq;
              ++jpegs[w];
            }
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        hub.remove(listener.get());
      }
    });
  }
  for (auto& t : watchers) t.join();
  EXPECT_EQ(hub.watchers(), 0);
  // Give the encoder any frame copied before the last remove, then count: nothing after.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::uint64_t encoded = metrics.jpegs_encoded.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(metrics.jpegs_encoded.load(), encoded) << "frames encoded with no watcher";
  offering = false;
  vision_thread.join();
  hub.stop();
  for (int w = 0; w < kWatchers; ++w) {
    EXPECT_GT(jpegs[w], 0) << "watcher " << w;
    EXPECT_TRUE(rising[w]) << "watcher " << w << " saw an older frame after a newer one";
  }
  const auto last = hub.latest();
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->width, 64);
  EXPECT_EQ(last->height, 48);
  EXPECT_GT(encoded, 0u);
}

}  // namespace
}  // namespace irpos::dashboard
