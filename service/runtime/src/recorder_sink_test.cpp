#include "irpos/runtime/recorder_sink.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "irpos/replay/fixes.hpp"
#include "irpos/replay/replay.hpp"
#include "irpos/runtime/dds_sink.hpp"
#include "irpos/testing/temp_dir.hpp"

namespace irpos::runtime {
namespace {

namespace fs = std::filesystem;

// Keeps every fix the service published, in order.
class FixCollector final : public FixSink {
 public:
  void publish(const ProcessedFrame& frame) override {
    std::lock_guard lock(mutex);
    fixes.push_back(frame.fix);
    published.notify_all();
  }
  void publishStatus(const StatusReport&) override {}
  // Waits until `n` fixes are in.
  void waitFor(std::size_t n) {
    std::unique_lock lock(mutex);
    published.wait(lock, [&] { return fixes.size() >= n; });
  }
  std::mutex mutex;
  std::condition_variable published;
  std::vector<vision::Fix> fixes;
};

// The first `n` frames of another source, each handed out only after the previous one was
// published: unpaced, yet the latest-frame slot never drops one (the test needs many frames).
class LockstepFrames final : public app::FrameSource {
 public:
  LockstepFrames(std::unique_ptr<app::FrameSource> inner, std::size_t n, FixCollector& sink)
      : FrameSource(inner->uri()), inner_(std::move(inner)), n_(n), sink_(sink) {
    setState(app::SourceState::kStreaming);
  }
  std::optional<app::Frame> next() override {
    if (given_ == n_) {
      setState(app::SourceState::kEnded);
      return std::nullopt;
    }
    sink_.waitFor(given_);
    ++given_;
    return inner_->next();
  }

 private:
  std::unique_ptr<app::FrameSource> inner_;
  std::size_t n_;
  FixCollector& sink_;
  std::size_t given_ = 0;
};

using ::irpos::testing::TempDir;

app::SourceOptions unpaced() {
  app::SourceOptions o;
  o.realtime = false;
  o.loop = false;
  return o;
}

// Records `frames` frames of a scenario through the service, then replays the folder the way
// the service does (dir: source, reset at discontinuities, a fresh pipeline with the recorded
// calibration) and compares every fix bit for bit with what the service published and with
// fixes.csv.
void recordAndReplay(const std::string& scenario, std::size_t frames) {
  const TempDir tmp;
  const std::string dir = tmp / "rec";  // the recorder makes the folder
  const vision::VisionConfig config;    // the service's defaults; camera: the reference camera
  FixCollector published;
  RecorderOptions ro;
  ro.queue_frames = frames;  // no drops here: this test is about fidelity
  RecorderSink recorder(
      dir, [&] { return openReplayRecording(dir, config.camera); }, ro);
  {
    FanoutSink fanout;
    fanout.add(published);
    fanout.add(recorder);
    Service service{
        config,
        std::make_unique<LockstepFrames>(app::openSource(scenario, unpaced()), frames, published),
        fanout};
    service.run();
  }
  recorder.close();
  const RecorderStats rs = recorder.stats();
  ASSERT_FALSE(rs.failed) << rs.error;
  ASSERT_EQ(rs.dropped, 0U);
  ASSERT_EQ(rs.recorded, published.fixes.size());
  ASSERT_EQ(published.fixes.size(), frames);

  const auto recorded = replay::readFixes(dir);
  ASSERT_TRUE(recorded.has_value());
  ASSERT_EQ(recorded->size(), published.fixes.size());
  const auto reader = replay::ReplayReader::open(dir);
  const auto camera = reader.calibration();
  ASSERT_TRUE(camera.has_value());
  EXPECT_EQ(camera->fx_px, config.camera.fx_px);
  EXPECT_EQ(camera->distortion, config.camera.distortion);

  vision::VisionConfig replay_config = config;
  replay_config.camera = *camera;
  vision::Pipeline pipeline(replay_config);
  auto source = app::openSource("dir:" + dir, unpaced());
  std::size_t i = 0, valid = 0, resets = 0;
  while (auto frame = source->next()) {
    ASSERT_LT(i, published.fixes.size());
    if (frame->discontinuity) {
      pipeline.reset();
      ++resets;
    }
    const vision::Fix fix = pipeline.process(frame->image, {frame->sequence, frame->stamp_ns});
    EXPECT_EQ(replay::fixDifference(fix, published.fixes[i]), std::nullopt) << "frame " << i;
    EXPECT_EQ(replay::fixDifference(fix, (*recorded)[i].fix), std::nullopt) << "frame " << i;
    valid += fix.valid() ? 1 : 0;
    ++i;
  }
  EXPECT_EQ(i, published.fixes.size());
  std::printf("%s: %zu frames recorded and replayed bit-identically, %zu valid, %zu resets\n",
              scenario.c_str(), i, valid, resets);
  EXPECT_GT(valid, i / 2);
}

TEST(RecorderSink, ReplayOfARecordingGivesBitIdenticalFixes) {
  recordAndReplay("sim:figure_eight", 60);  // continuous: tracking carries over
}

TEST(RecorderSink, ReplayKeepsTheRecordedSceneBreaks) {
  // Independent snapshots: a reset at every frame. (Not distance_sweep: its first frames, 1 m at
  // up to 45 deg off axis, are mostly merged pairs that give no fix.)
  recordAndReplay("sim:distractors", 24);
}

// Fails from the `fail_at`th frame on with a disk-full message; optionally slow.
class FakeWriter final : public RecordingWriter {
 public:
  FakeWriter(std::size_t fail_at, std::chrono::milliseconds delay)
      : fail_at_(fail_at), delay_(delay) {}
  void write(const RecordedFrame&) override {
    std::this_thread::sleep_for(delay_);
    if (++writes_ >= fail_at_) {
      throw replay::ReplayError("cannot write '/rec/frame_000003.png': No space left on device");
    }
  }

 private:
  std::size_t fail_at_;
  std::chrono::milliseconds delay_;
  std::size_t writes_ = 0;
};

// A stalled disk: wait() blocks until open().
class Gate {
 public:
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    opened_.notify_all();
  }
  void wait() {
    std::unique_lock lock(mutex_);
    opened_.wait(lock, [&] { return open_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable opened_;
  bool open_ = false;
};

// A writer whose every write waits for `gate`.
class GatedWriter final : public RecordingWriter {
 public:
  explicit GatedWriter(std::shared_ptr<Gate> gate) : gate_(std::move(gate)) {}
  void write(const RecordedFrame&) override { gate_->wait(); }

 private:
  std::shared_ptr<Gate> gate_;
};

// Publishes `n` frames straight into the sink, as the vision thread would.
void feed(FixSink& sink, std::size_t n) {
  const cv::Mat image(48, 64, CV_8UC1, cv::Scalar(9));
  const std::vector<vision::Blob> blobs;
  for (std::size_t i = 0; i < n; ++i) {
    vision::Fix fix;
    fix.sequence = i;
    sink.publish({image, fix, blobs, 0, nullptr, i == 0});
  }
}

TEST(RecorderSink, DiskFullStopsTheRecordingAndSaysWhy) {
  RecorderSink sink("/rec",
                    [] { return std::make_unique<FakeWriter>(3, std::chrono::milliseconds(0)); });
  feed(sink, 2);
  sink.waitIdle();
  EXPECT_EQ(sink.stats().recorded, 2U);
  feed(sink, 1);  // the third write fails
  sink.waitIdle();
  feed(sink, 5);  // after the failure: counted, not queued
  sink.close();
  const RecorderStats s = sink.stats();
  EXPECT_TRUE(s.failed);
  EXPECT_NE(s.error.find("frame_000003.png': No space left on device"), std::string::npos);
  EXPECT_EQ(s.recorded, 2U);
  EXPECT_EQ(s.unrecorded, 6U);
}

TEST(RecorderSink, SlowDiskDropsFramesInsteadOfWaiting) {
  RecorderOptions o;
  o.queue_frames = 4;
  RecorderSink sink(
      "/slow", [] { return std::make_unique<FakeWriter>(1000, std::chrono::milliseconds(20)); }, o);
  feed(sink, 50);  // far faster than 20 ms a frame
  sink.publishStatus({});
  sink.close();  // writes what is queued
  const RecorderStats s = sink.stats();
  EXPECT_FALSE(s.failed);
  EXPECT_GT(s.dropped, 0U);
  EXPECT_GE(s.recorded, 4U);
  EXPECT_EQ(s.recorded + s.dropped, 50U);
}

// Issue 17, finding 13: the recorder's drops reach the status report, so irpos/status (and the
// dashboard's /metrics, which reads the same report) carry them, not only the log.
// The disk is stalled (every write waits for `disk`) until the service has run its 30 frames,
// so the queue of 4 fills and the rest is dropped whatever the speed of the vision thread (a
// 20 ms write was outrun by nothing under TSan: no drop).
TEST(RecorderSink, DropsShowInTheStatusReportAndTheStatusTopic) {
  RecorderOptions o;
  o.queue_frames = 4;
  auto disk = std::make_shared<Gate>();
  RecorderSink recorder(
      "/slow", [disk] { return std::make_unique<GatedWriter>(disk); }, o);
  struct Release {  // the recorder's destructor waits for the writes: never leave it stalled
    std::shared_ptr<Gate> gate;
    ~Release() { gate->open(); }
  } release{disk};
  FixCollector other;
  FanoutSink sink;
  sink.add(other);
  sink.add(recorder);
  Service service{
      vision::VisionConfig{},
      std::make_unique<LockstepFrames>(app::openSource("sim:roll", unpaced()), 30, other), sink};
  service.run();
  disk->open();
  recorder.waitIdle();
  const RecorderStats rs = recorder.stats();
  ASSERT_GT(rs.dropped, 0U);
  EXPECT_EQ(rs.recorded + rs.dropped, 30U);
  const StatusReport report = service.status();
  EXPECT_TRUE(report.stats.recorder.active);
  EXPECT_EQ(report.stats.recorder.dropped, rs.dropped);
  EXPECT_EQ(report.stats.recorder.written, rs.recorded);
  const dds::ServiceStatus status = toServiceStatus(report, "test");
  EXPECT_EQ(status.recorder_frames_dropped, rs.dropped);
  EXPECT_EQ(status.recorder_frames_written, rs.recorded);
  // Without a recorder, nothing is reported as recorded.
  FixCollector alone;
  Service plain{vision::VisionConfig{}, app::openSource("sim:roll", unpaced()), alone};
  EXPECT_FALSE(plain.status().stats.recorder.active);
}

TEST(RecorderSink, UnwritableFolderIsReportedAndFramesGoOn) {
  const TempDir dir;
  std::ofstream(dir.path() / "file") << "x";
  const std::string bad = (dir.path() / "file" / "rec").string();  // ENOTDIR, also for root
  RecorderSink sink(bad,
                    [&] { return openReplayRecording(bad, vision::CameraModel::reference()); });
  feed(sink, 3);
  sink.close();
  const RecorderStats s = sink.stats();
  EXPECT_TRUE(s.failed);
  EXPECT_NE(s.error.find(bad), std::string::npos) << s.error;
  EXPECT_NE(s.error.find("Not a directory"), std::string::npos) << s.error;
  EXPECT_EQ(s.recorded, 0U);
}

TEST(RecorderSink, ColourFramesAreCountedNotRecorded) {
  const TempDir tmp;
  const std::string dir = tmp / "rec";
  RecorderSink sink(dir,
                    [&] { return openReplayRecording(dir, vision::CameraModel::reference()); });
  const cv::Mat colour(8, 8, CV_8UC3);
  const std::vector<vision::Blob> blobs;
  const vision::Fix fix;
  sink.publish({colour, fix, blobs, 0, nullptr, false});
  feed(sink, 2);
  sink.close();
  EXPECT_EQ(sink.stats().unsupported, 1U);
  EXPECT_EQ(sink.stats().recorded, 2U);
  EXPECT_EQ(replay::ReplayReader::open(dir).size(), 2U);
}

}  // namespace
}  // namespace irpos::runtime
