// Hand-off from the capture thread to the vision thread: one slot. For a live source the latest
// frame wins (put): a slow consumer gets the newest frame and the producer never blocks or queues
// (latency over completeness: an old pose is worth nothing to a flight controller). For a source
// that can wait (a replay), putWhenFree blocks until the slot is free: nothing is dropped.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

#include "irpos/app/frame_source.hpp"

namespace irpos::app {

class FrameSlot {
 public:
  // Stores the frame, replacing (and counting as dropped) one not taken yet. Ignored after
  // close(); returns false then.
  bool put(Frame&& frame);
  // Waits until the frame before has been taken, then stores this one (back-pressure: never
  // drops). Returns false, without storing, once closed (also while waiting).
  bool putWhenFree(Frame&& frame);
  // The stored frame, waiting up to `timeout` for one. nullopt on timeout, or once closed and
  // empty (a frame put before close() is still handed out).
  std::optional<Frame> take(std::chrono::nanoseconds timeout);
  // No more frames: wakes a waiting take().
  void close();

  bool closed() const;
  std::uint64_t dropped() const;   // frames replaced before they were taken
  std::uint64_t accepted() const;  // frames put (before close)

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;  // a frame was put, or closed
  std::condition_variable free_;   // the frame was taken, or closed
  std::optional<Frame> frame_;
  bool closed_ = false;
  std::uint64_t dropped_ = 0;
  std::uint64_t accepted_ = 0;
};

}  // namespace irpos::app
