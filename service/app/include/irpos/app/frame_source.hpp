// The source interface of the service: a FrameSource gives 8-bit mono frames with a sequence
// number and a capture stamp, and says how it is doing (SourceStatus). Knows nothing of the
// service configuration or of the kinds of source (those are in source.hpp and one file each).
#pragma once

#include <cstdint>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "irpos/replay/replay.hpp"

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
  // For shutdown, from any thread: a next() waiting for something that may take long (a reopen
  // backoff) returns nullopt soon, and so does every later call. Default: nothing waits long.
  virtual void interrupt() {}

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

}  // namespace irpos::app
