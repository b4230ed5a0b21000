#include "irpos/runtime/recorder_sink.hpp"

#include <spdlog/spdlog.h>

#include "irpos/replay/fixes.hpp"
#include "irpos/replay/replay.hpp"

namespace irpos::runtime {
namespace {

class ReplayRecording final : public RecordingWriter {
 public:
  ReplayRecording(const std::string& dir, const vision::CameraModel& camera)
      : frames_(dir, replay::ReplayWriter::Mode::kCreate), fixes_(dir) {
    try {
      frames_.writeCalibration(camera);
    } catch (const std::exception& e) {
      throw replay::ReplayError(std::string("cannot write the calibration: ") + e.what());
    }
  }
  void write(const RecordedFrame& f) override {
    frames_.write(f.image, f.fix.sequence, f.fix.stamp_ns, f.truth, f.discontinuity);
    fixes_.write(f.fix);
  }

 private:
  replay::ReplayWriter frames_;  // PNG frames + frames.csv
  replay::FixesWriter fixes_;    // fixes.csv
};

}  // namespace

std::unique_ptr<RecordingWriter> openReplayRecording(const std::string& dir,
                                                     const vision::CameraModel& camera) {
  return std::make_unique<ReplayRecording>(dir, camera);
}

RecorderSink::RecorderSink(std::string name, Opener open, RecorderOptions options)
    : name_(std::move(name)), open_(std::move(open)), options_(options) {
  if (options_.queue_frames == 0) options_.queue_frames = 1;
  thread_ = std::thread([this] { run(); });
}

RecorderSink::~RecorderSink() {
  close();
}

void RecorderSink::publish(const ProcessedFrame& frame) {
  std::unique_lock lock(mutex_);
  if (closing_) return;
  if (stats_.failed) {
    ++stats_.unrecorded;
    return;
  }
  if (frame.image.type() != CV_8UC1 || frame.image.empty()) {
    ++stats_.unsupported;
    return;
  }
  if (queue_.size() >= options_.queue_frames) {
    ++stats_.dropped;  // the disk is behind: this frame is lost for the recording, not waited for
    return;
  }
  lock.unlock();
  // The copy happens outside the lock; only this thread adds to the queue, so the room checked
  // above is still there.
  RecordedFrame r{frame.image.clone(), frame.fix,
                  frame.truth ? std::optional<app::GroundTruth>(*frame.truth) : std::nullopt,
                  frame.discontinuity};
  lock.lock();
  queue_.push_back(std::move(r));
  wake_.notify_one();
}

void RecorderSink::publishStatus(const StatusReport&) {
  std::uint64_t dropped = 0;
  {
    std::lock_guard lock(mutex_);
    dropped = stats_.dropped;
  }
  if (dropped > dropped_logged_) {
    spdlog::warn(
        "recorder: {} frame(s) dropped so far for '{}' (the disk is slower than the "
        "camera; queue of {} frames full)",
        dropped, name_, options_.queue_frames);
    dropped_logged_ = dropped;
  }
}

void RecorderSink::addStatus(StatusReport& report) const {
  const RecorderStats s = stats();
  report.stats.recorder = {true, s.recorded, s.dropped, s.unrecorded, s.failed};
}

void RecorderSink::run() {
  std::unique_ptr<RecordingWriter> writer;
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) break;  // closing, and everything is written
    RecordedFrame frame = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    std::optional<std::string> error;
    try {
      if (!writer) {
        writer = open_();
        spdlog::info("recorder: recording to '{}'", name_);
      }
      writer->write(frame);
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    busy_ = false;
    if (error) {
      stats_.failed = true;
      stats_.error = *error;
      stats_.unrecorded += 1 + queue_.size();
      queue_.clear();
      spdlog::error(
          "recorder: recording to '{}' stopped: {}; the service goes on without "
          "recording",
          name_, *error);
      idle_.notify_all();
      break;  // publish() counts every later frame as unrecorded
    }
    ++stats_.recorded;
    if (queue_.empty()) idle_.notify_all();
  }
  idle_.notify_all();
}

void RecorderSink::close() {
  {
    std::lock_guard lock(mutex_);
    if (closing_) return;
    closing_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  const RecorderStats s = stats();
  if (s.recorded + s.dropped + s.unrecorded + s.unsupported == 0) return;
  spdlog::info(
      "recorder: {} frame(s) recorded to '{}', {} dropped (disk too slow), {} not "
      "recorded after an error, {} not 8-bit mono",
      s.recorded, name_, s.dropped, s.unrecorded, s.unsupported);
}

void RecorderSink::waitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return (queue_.empty() && !busy_) || stats_.failed || closing_; });
}

RecorderStats RecorderSink::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace irpos::runtime
