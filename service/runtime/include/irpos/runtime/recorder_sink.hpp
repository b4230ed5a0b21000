// Recording: every processed frame (lossless image, fix, stamps, scene breaks) into a replay
// folder (docs/replay-format.md) that `dir:` replays with bit-identical fixes, or (the same sink
// with another writer, mcap_recording.hpp) into an MCAP file for Foxglove.
//   vision thread: publish() clones the frame into a bounded queue, or drops and counts it when
//                  the queue is full; it never waits for the disk
//   status thread: publishStatus() queues the report too when the writer records statuses
//   recorder thread: queue -> RecordingWriter (PNG, frames.csv, fixes.csv; or MCAP)
// A write error (disk full, folder not writable) stops the recording for good, logged with the
// path and the system's reason; the service goes on publishing. No retry: a recording with a
// hole would not replay bit-identically, and a full disk rarely empties by itself.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "irpos/app/config.hpp"
#include "irpos/runtime/service.hpp"
#include "irpos/vision/camera_model.hpp"

namespace irpos::runtime {

// One processed frame as the recorder keeps it: owned copies.
struct RecordedFrame {
  cv::Mat image;                          // CV_8UC1, cloned from the vision thread's frame
  vision::Fix fix;                        // its fix (detail is static text, safe to keep)
  std::optional<app::GroundTruth> truth;  // simulator truth, if the source had it
  bool discontinuity = false;             // the pipeline was reset before this frame
  std::int64_t system_stamp_ns = 0;       // capture time, system clock, ns since the epoch
  std::vector<vision::Blob> blobs;        // the pipeline's blobs (RecorderOptions::keep_blobs)
  // When the sink took it, system clock, ns since the epoch; never less than the previous
  // item's (frames and statuses), so a recording's log times increase even if the clock steps.
  std::int64_t log_time_ns = 0;
};

// One status report as the recorder keeps it (only for writers that record statuses).
struct RecordedStatus {
  StatusReport report;           // the report as the status topic publishes it
  std::int64_t log_time_ns = 0;  // when the sink took it, as RecordedFrame::log_time_ns
};

// Where recorded frames go. write() throws (std::exception) with a message naming the path and
// the system's reason when the frame cannot be stored.
class RecordingWriter {
 public:
  virtual ~RecordingWriter() = default;
  virtual void write(const RecordedFrame& frame) = 0;
  // A status report (RecorderOptions::record_status); throws as write(). Default: not recorded.
  virtual void writeStatus(const RecordedStatus& /*status*/) {}
  // After the last write, on the recorder thread: completes the file (an MCAP summary); throws
  // as write(). Default: nothing to complete.
  virtual void finish() {}
};

// A replay folder: PNG frames + frames.csv + fixes.csv + calibration.yaml (the camera the
// pipeline used, so a `dir:` replay uses it too). The constructor creates the folder and the
// files; throws replay::ReplayError naming the path and the reason. An existing recording in the
// folder is replaced.
std::unique_ptr<RecordingWriter> openReplayRecording(const std::string& dir,
                                                     const vision::CameraModel& camera);

struct RecorderOptions {
  // Frames waiting for the disk at most (64: ~1 s at 60 fps, 23 MB); the default is the
  // config's (app::RecordSettings), written once there.
  std::size_t queue_frames = static_cast<std::size_t>(app::RecordSettings{}.queue_frames);
  // Also queue every status report for RecordingWriter::writeStatus (they share the queue's
  // bound: a report that finds it full is dropped and counted). Off for replay folders.
  bool record_status = false;
  // Copy each frame's blobs into RecordedFrame::blobs (an annotated image needs them).
  bool keep_blobs = false;
};

// Counters of a recording; consistent with each other when read after close().
struct RecorderStats {
  std::uint64_t recorded = 0;     // frames written
  std::uint64_t dropped = 0;      // frames dropped because the queue was full (disk too slow)
  std::uint64_t unrecorded = 0;   // frames not recorded after the recording stopped on an error
  std::uint64_t unsupported = 0;  // frames that are not 8-bit mono (not recordable losslessly)
  std::uint64_t statuses = 0;     // status reports written (record_status)
  std::uint64_t statuses_dropped = 0;  // status reports dropped: the queue was full
  bool failed = false;                 // the recording stopped on an error
  std::string error;                   // that error: path and reason
};

class RecorderSink final : public FixSink {
 public:
  // Opens the writer with `open` on the recorder thread when the first frame comes (so that a
  // slow disk never delays start-up or the vision thread). `name` (the folder) is for the log.
  using Opener = std::function<std::unique_ptr<RecordingWriter>()>;
  RecorderSink(std::string name, Opener open, RecorderOptions options = {});
  ~RecorderSink() override;  // close()
  RecorderSink(const RecorderSink&) = delete;
  RecorderSink& operator=(const RecorderSink&) = delete;

  void publish(const ProcessedFrame& frame) override;
  // Logs newly dropped frames (at most once per status period); queues the report when
  // record_status.
  void publishStatus(const StatusReport& report) override;
  // The recording's counters added into report.stats.recorder (irpos/status, /metrics): with
  // two recordings (a replay folder and an MCAP file) the sums of both.
  void addStatus(StatusReport& report) const override;

  // Writes what is queued, stops the thread and logs a summary; later frames are ignored.
  // Idempotent.
  void close();
  // Waits until every frame queued so far is written (or the recording failed). For tests.
  void waitIdle();
  RecorderStats stats() const;

 private:
  void run();
  // The next log time (under mutex_): now, or the last one when the clock went back.
  std::int64_t nextLogTime();
  using Item = std::variant<RecordedFrame, RecordedStatus>;

  const std::string name_;
  Opener open_;
  RecorderOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;  // the recorder thread: a frame or close()
  std::condition_variable idle_;  // waitIdle(): the queue emptied
  std::deque<Item> queue_;
  std::int64_t last_log_time_ns_ = 0;  // under mutex_
  bool closing_ = false;
  bool busy_ = false;  // the recorder thread is writing a frame taken from the queue
  RecorderStats stats_;
  std::uint64_t dropped_logged_ = 0;  // dropped count last logged (status thread)
  std::thread thread_;
};

}  // namespace irpos::runtime
