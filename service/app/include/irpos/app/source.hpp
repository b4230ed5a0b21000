// Frame sources of the service: the simulator, replay folders, video files and V4L2 cameras, all
// giving 8-bit mono frames with a sequence number and a capture stamp; ReconnectingSource keeps a
// live camera coming back after it disappears.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "irpos/replay/replay.hpp"
#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/geometry.hpp"

namespace irpos::app {

// Ground truth where the source has it (simulator, replays recorded with it).
using GroundTruth = replay::FrameTruth;

struct Frame {
  cv::Mat image;                     // CV_8UC1
  std::uint64_t sequence = 0;        // source frame counter, increasing
  std::int64_t stamp_ns = 0;         // capture time, ns (steady clock for live and sim sources)
  std::optional<GroundTruth> truth;  // nullopt: no ground truth
  // The scene does not continue from the previous frame (first frame, a loop restart, the
  // independent snapshots of some scenarios): the consumer should reset its tracking state.
  bool discontinuity = false;
};

// A source that cannot be opened: the message names the URI and what is wrong.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class SourceState {
  kOpening,    // not streaming yet (first open, or a reopen in progress)
  kStreaming,  // frames are coming
  kLost,       // the source failed (camera gone); lastError() says why
  kEnded,      // a finite source has no more frames
};
const char* toString(SourceState state);

// What a status report needs; safe to read from another thread than the one calling next().
struct SourceStatus {
  SourceState state = SourceState::kOpening;
  std::string last_error;        // the last problem (also a skipped frame); empty: none
  std::uint64_t frames = 0;      // frames delivered
  std::uint64_t skipped = 0;     // frames skipped as unreadable (replays)
  std::uint64_t reconnects = 0;  // successful reopens (ReconnectingSource)
};

class FrameSource {
 public:
  explicit FrameSource(std::string uri) : uri_(std::move(uri)) {}
  virtual ~FrameSource() = default;
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;

  // The next frame, blocking as long as the source needs (paced sources wait for its time).
  // nullopt: no frame; state() tells whether the source ended (kEnded) or failed (kLost).
  virtual std::optional<Frame> next() = 0;

  const std::string& uri() const { return uri_; }
  SourceState state() const { return status().state; }
  std::string lastError() const { return status().last_error; }
  SourceStatus status() const {
    std::lock_guard lock(mutex_);
    return status_;
  }

 protected:
  // For implementations: update the shared status under its lock.
  template <class F>
  void updateStatus(F&& f) {
    std::lock_guard lock(mutex_);
    f(status_);
  }
  void setState(SourceState state, std::optional<std::string> error = std::nullopt) {
    updateStatus([&](SourceStatus& s) {
      s.state = state;
      if (error) s.last_error = std::move(*error);
    });
  }

 private:
  const std::string uri_;
  mutable std::mutex mutex_;  // status_ is read by the status thread
  SourceStatus status_;
};

// What openSource needs from the service configuration.
struct SourceOptions {
  bool loop = true;       // sim: restart the scenario at its end
  bool realtime = true;   // sim:, dir:, file: paced at their frame rate (off: as fast as read)
  int exposure_us = 100;  // v4l2: manual exposure, microseconds
  int gain = 0;           // v4l2: manual gain, device units
  vision::CameraModel camera = vision::CameraModel::reference();  // sim: rendering camera
  vision::LedLayout leds;                                         // sim: LED layout
  vision::Pose world_from_tripod;                                 // sim: tripod pose
  std::uint64_t seed = 1;                                         // sim: noise seed
};

struct ServiceConfig;
// The options for the service's source: loop, exposure and gain from the config; the camera and
// tripod of the pipeline (resolveCamera), so simulated frames match what the pipeline expects.
SourceOptions sourceOptions(const ServiceConfig& config, const vision::CameraModel& camera);

// "scheme:target" split at the first ':'; throws SourceError for a missing scheme or target, or
// an unknown scheme (known: sim, dir, file, v4l2). "sim" alone means sim:figure_eight.
struct SourceUri {
  std::string scheme;
  std::string target;
};
SourceUri parseSourceUri(const std::string& uri);

// Opens sim:<scenario>, dir:<replay folder>, file:<video> or v4l2:/dev/videoN. Throws SourceError
// naming the URI and the problem (unknown scheme or scenario, missing folder or device, ...).
std::unique_ptr<FrameSource> openSource(const std::string& uri, const SourceOptions& options);

// openSource, and for v4l2: wrapped in a ReconnectingSource with the default backoff. The first
// open happens here, so a wrong URI or missing device at start-up still throws SourceError.
std::unique_ptr<FrameSource> openServiceSource(const std::string& uri,
                                               const SourceOptions& options);

// Exponential backoff between reopen attempts.
struct Backoff {
  std::chrono::milliseconds initial{100};
  std::chrono::milliseconds max{5000};
  // Delay before attempt `failures` + 1 after `failures` consecutive failures (>= 1).
  std::chrono::milliseconds delay(std::uint64_t failures) const;
};

// Keeps a live source going: when it fails (or cannot be opened), reopens it through `open` after
// the backoff delay, without ever throwing out of next(). Ends only when the source ends.
class ReconnectingSource final : public FrameSource {
 public:
  using Opener = std::function<std::unique_ptr<FrameSource>()>;
  // `first`: an already open source to start with (nullptr: open on the first next()).
  ReconnectingSource(std::string uri, Opener open, Backoff backoff = {},
                     std::unique_ptr<FrameSource> first = nullptr);

  // A frame, or nullopt while the source is lost (after one wait-and-reopen attempt) or ended.
  std::optional<Frame> next() override;
  // For shutdown, from any thread: wakes a next() waiting for its backoff; from then on next()
  // returns nullopt.
  void stop();

 private:
  Opener open_;
  Backoff backoff_;
  std::unique_ptr<FrameSource> inner_;
  std::uint64_t failures_ = 0;  // consecutive failed attempts
  bool opened_once_ = false;
  bool just_reopened_ = false;  // the next frame follows a gap: mark it as a discontinuity
  std::chrono::steady_clock::time_point retry_at_{};
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopped_ = false;
};

}  // namespace irpos::app
