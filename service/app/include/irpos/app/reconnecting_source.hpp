// Keeps a live source (a camera, source.hpp's table says which) coming back after it disappears.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include "irpos/app/frame_source.hpp"
#include "irpos/common/backoff.hpp"

namespace irpos::app {

// Keeps a live source going: when it fails (or cannot be opened), reopens it through `open` after
// the backoff delay (irpos's one reopen backoff, common::Backoff), without ever throwing out of
// next(). Ends only when the source ends.
class ReconnectingSource final : public FrameSource {
 public:
  using Opener = std::function<std::unique_ptr<FrameSource>()>;
  // `first`: an already open source to start with (nullptr: open on the first next()).
  ReconnectingSource(std::string uri, Opener open, common::Backoff backoff = {},
                     std::unique_ptr<FrameSource> first = nullptr);

  // A frame, or nullopt while the source is lost (after one wait-and-reopen attempt) or ended.
  std::optional<Frame> next() override;
  // Wakes a next() waiting for its backoff or blocked in the camera's read (the inner source's
  // interrupt()); from then on next() returns nullopt.
  void interrupt() override;

 private:
  Opener open_;
  common::Backoff backoff_;
  std::unique_ptr<FrameSource> inner_;  // set and reset under stop_mutex_ (interrupt() uses it)
  std::uint64_t failures_ = 0;          // consecutive failed attempts
  bool opened_once_ = false;
  bool just_reopened_ = false;  // the next frame follows a gap: mark it as a discontinuity
  std::chrono::steady_clock::time_point retry_at_{};
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopped_ = false;
};

}  // namespace irpos::app
