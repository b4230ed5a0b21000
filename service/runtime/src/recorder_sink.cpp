#include "irpos/runtime/recorder_sink.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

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

std::int64_t RecorderSink::nextLogTime() {
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
  last_log_time_ns_ = std::max(last_log_time_ns_, now);
  return last_log_time_ns_;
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
  // The copy happens outside the lock; only this thread adds frames to the queue, and a status
  // that took the room meanwhile makes the queue one longer than its bound at most.
  RecordedFrame r{frame.image.clone(),
                  frame.fix,
                  frame.truth ? std::optional<app::GroundTruth>(*frame.truth) : std::nullopt,
                  frame.discontinuity,
                  frame.system_stamp_ns,
                  options_.keep_blobs ? frame.blobs : std::vector<vision::Blob>{}};
  lock.lock();
  r.log_time_ns = nextLogTime();
  queue_.emplace_back(std::move(r));
  wake_.notify_one();
}

void RecorderSink::publishStatus(const StatusReport& report) {
  std::uint64_t dropped = 0;
  {
    std::lock_guard lock(mutex_);
    dropped = stats_.dropped;
    if (options_.record_status && !closing_ && !stats_.failed) {
      if (queue_.size() >= options_.queue_frames) {
        ++stats_.statuses_dropped;
      } else {
        queue_.emplace_back(RecordedStatus{report, nextLogTime()});
        wake_.notify_one();
      }
    }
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
  // Added to what other recorders put there (--record and --record-mcap both run).
  const RecorderStats s = stats();
  app::RecorderCounters& r = report.stats.recorder;
  r.active = true;
  r.written += s.recorded;
  r.dropped += s.dropped;
  r.unrecorded += s.unrecorded;
  r.failed = r.failed || s.failed;
}

void RecorderSink::run() {
  std::unique_ptr<RecordingWriter> writer;
  std::unique_lock lock(mutex_);
  // Records a failure (path and reason): everything queued and later is unrecorded.
  auto fail = [&](const std::string& error) {
    stats_.failed = true;
    stats_.error = error;
    for (const Item& item : queue_)
      stats_.unrecorded += std::holds_alternative<RecordedFrame>(item);
    queue_.clear();
    spdlog::error(
        "recorder: recording to '{}' stopped: {}; the service goes on without "
        "recording",
        name_, error);
    idle_.notify_all();
  };
  while (true) {
    wake_.wait(lock, [this] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) break;  // closing, and everything is written
    Item item = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    const bool is_frame = std::holds_alternative<RecordedFrame>(item);
    std::optional<std::string> error;
    try {
      if (!writer) {
        writer = open_();
        spdlog::info("recorder: recording to '{}'", name_);
      }
      if (is_frame) {
        writer->write(std::get<RecordedFrame>(item));
      } else {
        writer->writeStatus(std::get<RecordedStatus>(item));
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    busy_ = false;
    if (error) {
      stats_.unrecorded += is_frame ? 1 : 0;
      fail(*error);
      return;  // publish() counts every later frame as unrecorded
    }
    ++(is_frame ? stats_.recorded : stats_.statuses);
    if (queue_.empty()) idle_.notify_all();
  }
  if (writer) {
    lock.unlock();
    std::optional<std::string> error;
    try {
      writer->finish();
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    if (error) fail(*error);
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
