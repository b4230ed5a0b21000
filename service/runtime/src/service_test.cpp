#include "irpos/runtime/service.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "irpos/app/config.hpp"
#include "irpos/runtime/dds_sink.hpp"
#include "irpos/testing/sanitizers.hpp"
#include "irpos/vision/plausibility.hpp"

namespace irpos::runtime {
namespace {

class RecordingSink final : public FixSink {
 public:
  void publish(const ProcessedFrame& frame) override {
    std::lock_guard lock(mutex);
    sequences.insert(frame.fix.sequence);
    valid += frame.fix.valid() ? 1 : 0;
    ++fixes;
    last_stamp_ns = frame.system_stamp_ns;
    with_image += frame.image.empty() ? 0 : 1;
    with_truth += frame.truth != nullptr ? 1 : 0;
    blobs_seen += frame.blobs.size();
  }
  void publishStatus(const StatusReport& report) override {
    std::lock_guard lock(mutex);
    ++statuses;
    last_status = report;
  }
  std::mutex mutex;
  std::set<std::uint64_t> sequences;
  std::size_t fixes = 0, valid = 0, statuses = 0;
  std::size_t with_image = 0, with_truth = 0, blobs_seen = 0;
  std::int64_t last_stamp_ns = 0;
  StatusReport last_status;
};

app::SourceOptions fastOptions(bool loop) {
  app::SourceOptions o;
  o.loop = loop;
  o.realtime = false;
  return o;
}

// A live source whose frames are not the calibration's size: every fix is BAD_INPUT, and the log
// says why once, with both sizes (issue 17 finding 12), not never and not on every frame.
TEST(Service, FramesOfAnotherSizeThanTheCalibrationAreLoggedOnce) {
  std::ostringstream log;
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>(
      "test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log)));
  RecordingSink sink;
  vision::VisionConfig vision;
  vision.camera.width_px = 640;  // the simulator renders 752x480
  vision.camera.cx_px = 319.5;
  Service service{vision, app::openSource("sim:roll", fastOptions(false)), sink};
  service.run();
  spdlog::set_default_logger(previous);
  EXPECT_EQ(sink.valid, 0u);
  const std::string text = log.str();
  const std::string line =
      "the source's frames are 752x480 px, the calibration is for 640x480 px: every such frame "
      "is BAD_INPUT";
  const auto first = text.find(line);
  EXPECT_NE(first, std::string::npos) << text;
  EXPECT_EQ(text.find(line, first + 1), std::string::npos) << "logged more than once";
}

TEST(Service, EveryFrameIsPublishedOrCountedAsDropped) {
  RecordingSink sink;
  auto source = app::openSource("sim:roll", fastOptions(false));
  Service service{vision::VisionConfig{}, std::move(source), sink};
  service.run();  // returns when the finite source has ended
  const StatusReport s = service.status();
  EXPECT_EQ(s.source.state, app::SourceState::kEnded);
  EXPECT_EQ(s.stats.frames_in, 600u);
  EXPECT_EQ(sink.fixes + s.stats.dropped, 600u);
  EXPECT_EQ(sink.sequences.size(), sink.fixes);  // no frame twice
  EXPECT_TRUE(sink.sequences.count(599));        // the last frame is not lost
  // roll: every frame has a fix, but for the start of a new track after a gap. Frames are
  // dropped when the pipeline is busy (latest wins), and after a gap longer than loss_timeout_s a
  // pose that moved on is a new track, unpublished until confirm_frames confirm it: on a loaded
  // machine 1 frame in 3 runs of 40 (never when idle, where nothing is dropped).
  const vision::PlausibilityParams track{};
  std::size_t long_gaps = 0;
  std::uint64_t previous = 0;
  for (const std::uint64_t seq : sink.sequences) {
    if (seq != *sink.sequences.begin() &&
        static_cast<double>(seq - previous) / 60.0 > track.loss_timeout_s) {  // sim: 60 fps
      ++long_gaps;
    }
    previous = seq;
  }
  EXPECT_GE(sink.valid + static_cast<std::size_t>(track.confirm_frames - 1) * long_gaps, sink.fixes)
      << long_gaps << " gaps longer than loss_timeout_s in the processed frames";
  EXPECT_GE(sink.statuses, 1u);  // at least the final status
  EXPECT_EQ(sink.last_status.stats.frames_out, sink.fixes);
  // Sinks see the frame itself, its blobs (three LEDs at least) and the simulator's truth.
  EXPECT_EQ(sink.with_image, sink.fixes);
  EXPECT_EQ(sink.with_truth, sink.fixes);
  EXPECT_GE(sink.blobs_seen, 3 * sink.fixes);
}

// Runs until the service has published more than 10 fixes and 3 status messages (a condition,
// not a time: under a sanitizer on a loaded machine 0.5 s gave 2 fixes), then stops it. Stopping
// must take less than a second (times the sanitizer's slowdown): one frame interval of the source
// and one frame's vision.
TEST(Service, StopEndsAnEndlessSourceQuickly) {
  RecordingSink sink;
  app::SourceOptions options;  // real time, looping: never ends by itself
  auto source = app::openSource("sim:figure_eight", options);
  ServiceOptions so;
  so.status_period = std::chrono::milliseconds(100);
  Service service{vision::VisionConfig{}, std::move(source), sink, so};
  std::thread runner([&] { service.run(); });
  const auto started = std::chrono::steady_clock::now();
  const auto enough = [&] {
    std::lock_guard lock(sink.mutex);
    return sink.fixes > 10u && sink.statuses >= 3u;
  };
  // 60 fps: 0.2 s in an ordinary build; 60 s is for a starved, instrumented one.
  while (!enough() && std::chrono::steady_clock::now() - started < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool reached = enough();
  const auto t0 = std::chrono::steady_clock::now();
  service.stop();
  runner.join();
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("stop took %.3f s; %zu fixes, %zu status messages in %.3f s\n", stop_s, sink.fixes,
              sink.statuses, std::chrono::duration<double>(t0 - started).count());
  ASSERT_TRUE(reached) << "no 11 fixes and 3 status messages in 60 s";
  EXPECT_LT(stop_s, 1.0 * irpos::testing::kSlowdown);
  EXPECT_EQ(sink.valid, sink.fixes);
  EXPECT_GE(sink.statuses, 3u);
  // A live source's capture stamp, moved to the system clock: a fraction of a second ago.
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  EXPECT_GT(sink.last_stamp_ns, now - 5'000'000'000LL);
  EXPECT_LE(sink.last_stamp_ns, now);
}

// The attitude reaches the pipeline from another thread (as from DDS): an IMU saying the vehicle
// is upside down contradicts every pose of figure_eight, so no frame that had a current attitude
// gets a valid fix; without the feed every frame does (StopEndsAnEndlessSourceQuickly).
TEST(Service, AttitudeFromAnotherThreadReachesThePipeline) {
  RecordingSink sink;
  auto source = app::openSource("sim:figure_eight", app::SourceOptions{});  // real time
  AttitudeFeed feed(ImuMounting{}, "rt/test/imu");
  std::atomic<bool> done{false};
  std::thread imu([&] {
    dds::ImuSample s;
    s.world_from_body = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    while (!done) {
      s.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();  // ROS time
      feed.offer(s);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  while (!feed.latest()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ServiceOptions so;
  so.attitude = &feed;
  Service service{vision::VisionConfig{}, std::move(source), sink, so};
  std::thread runner([&] { service.run(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  service.stop();
  runner.join();
  done = true;
  imu.join();
  const StatusReport s = service.status();
  std::printf("%zu fixes, %zu valid; attitude: %llu samples, %llu frames\n", sink.fixes, sink.valid,
              static_cast<unsigned long long>(s.attitude.samples),
              static_cast<unsigned long long>(s.attitude.frames));
  EXPECT_GT(s.attitude.samples, 20u);
  EXPECT_EQ(s.attitude.rejected, 0u);
  EXPECT_GT(s.attitude.frames, sink.fixes / 2) << "most frames had a current attitude";
  EXPECT_LE(sink.valid + s.attitude.frames, sink.fixes)
      << "a frame with the upside-down attitude got a valid fix";
  const dds::ServiceStatus status = toServiceStatus(s, "test");  // what the status topic says
  EXPECT_EQ(status.attitude_samples, s.attitude.samples);
  EXPECT_EQ(status.attitude_rejected, 0u);
  EXPECT_EQ(status.attitude_frames, s.attitude.frames);
}

// Keeps every fix; `delay` per frame stands for a loaded host (the vision thread falls behind).
class SlowSink final : public FixSink {
 public:
  explicit SlowSink(std::chrono::milliseconds delay) : delay_(delay) {}
  void publish(const ProcessedFrame& frame) override {
    fixes.push_back(frame.fix);
    std::this_thread::sleep_for(delay_);
  }
  void publishStatus(const StatusReport&) override {}
  std::vector<vision::Fix> fixes;  // vision thread only

 private:
  std::chrono::milliseconds delay_;
};

// Issue 17, finding 13: a replay under load drops nothing and gives the fixes of an unloaded run.
// The golden recording is 60 fps; a sink taking 40 ms per frame is far behind its pace.
TEST(Service, ReplayUnderLoadDropsNothingAndGivesTheSameFixes) {
  app::ServiceConfig config;
  config.source = std::string("dir:") + IRPOS_TEST_DATA_DIR + "/golden";
  const vision::CameraModel camera = app::resolveCamera(config);
  const auto run = [&](std::chrono::milliseconds delay) {
    SlowSink sink(delay);
    Service service{app::toVisionConfig(config, camera),
                    app::openServiceSource(config.source, app::sourceOptions(config, camera)), sink,
                    serviceOptions(config)};
    service.run();
    EXPECT_EQ(service.status().stats.dropped, 0u) << "delay " << delay.count() << " ms";
    return sink.fixes;
  };
  const std::vector<vision::Fix> unloaded = run(std::chrono::milliseconds(0));
  const std::vector<vision::Fix> loaded = run(std::chrono::milliseconds(40));
  const auto frames = replay::ReplayReader::open(config.source.substr(4)).size();
  ASSERT_EQ(unloaded.size(), frames);
  ASSERT_EQ(loaded.size(), frames);
  for (std::size_t i = 0; i < frames; ++i) {
    EXPECT_EQ(loaded[i].sequence, unloaded[i].sequence) << i;
    EXPECT_EQ(loaded[i].status, unloaded[i].status) << i;
    EXPECT_EQ(loaded[i].position_m, unloaded[i].position_m) << i;  // bit for bit
  }
}

// A camera keeps latest-wins; so does a replay when drop_late_frames asks for real-time pacing.
TEST(Service, LiveSourcesAndDropLateFramesKeepLatestWins) {
  app::ServiceConfig config;
  config.source = std::string("dir:") + IRPOS_TEST_DATA_DIR + "/golden";
  EXPECT_FALSE(serviceOptions(config).drop_late_frames);
  config.source = "v4l2:/dev/video0";
  EXPECT_TRUE(serviceOptions(config).drop_late_frames);
  config.source = "sim:roll";
  EXPECT_FALSE(serviceOptions(config).drop_late_frames);
  config.drop_late_frames = true;
  EXPECT_TRUE(serviceOptions(config).drop_late_frames);
}

TEST(FanoutSink, HandsEveryCallToEverySinkInOrder) {
  RecordingSink first, second;
  FanoutSink fanout;
  fanout.add(first);
  fanout.add(second);
  Service service{vision::VisionConfig{}, app::openSource("sim:roll", fastOptions(false)), fanout};
  service.run();
  EXPECT_GT(first.fixes, 0u);
  EXPECT_EQ(first.fixes, second.fixes);
  EXPECT_EQ(first.sequences, second.sequences);
  EXPECT_EQ(first.statuses, second.statuses);
}

}  // namespace
}  // namespace irpos::runtime
