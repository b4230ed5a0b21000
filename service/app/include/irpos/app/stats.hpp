// Running figures for the 1 Hz status topic: frame rates in and out over a sliding window, drops,
// processing-time percentiles over the last frames, uptime. Memory is bounded whatever the rate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

namespace irpos::app {

// The recordings' counters (--record, --record-mcap), filled in by the recorder sinks
// (runtime::RecorderSink), summed over both when both record; all 0 without a recording.
struct RecorderCounters {
  bool active = false;           // a recording was asked for
  std::uint64_t written = 0;     // frames recorded
  std::uint64_t dropped = 0;     // frames not recorded because its queue was full (disk too slow)
  std::uint64_t unrecorded = 0;  // frames not recorded after a write error stopped the recording
  bool failed = false;           // a write error stopped the recording (the log says why)
};

struct StatsSnapshot {
  double uptime_s = 0;          // since construction
  double fps_in = 0;            // frames from the source per second, over the window
  double fps_out = 0;           // frames processed per second, over the window
  std::uint64_t frames_in = 0;  // totals since start
  std::uint64_t frames_out = 0;
  std::uint64_t dropped = 0;     // frames replaced before processing
  std::size_t samples = 0;       // processing times the percentiles are over
  double processing_p50_ms = 0;  // processing time percentiles (common::percentile), ms;
  double processing_p90_ms = 0;  // 0 without samples
  double processing_p99_ms = 0;
  RecorderCounters recorder;  // not from Stats: the recorder adds them (FixSink::addStatus)
};

// Thread-safe: the capture, vision and status threads each call their part. Times are steady
// clock nanoseconds (steadyNowNs()), passed in so tests need no sleeping.
class Stats {
 public:
  // `start_ns`: uptime origin; `window_ns`: rate window; `samples`: processing times kept.
  explicit Stats(std::int64_t start_ns, std::int64_t window_ns = 2'000'000'000,
                 std::size_t samples = 1000);

  void frameIn(std::int64_t now_ns);
  void frameOut(std::int64_t now_ns, double processing_ms);
  void dropped(std::uint64_t count = 1);

  StatsSnapshot snapshot(std::int64_t now_ns) const;

 private:
  // Removes stamps older than the window; also caps the deque so a burst cannot grow it.
  void trim(std::deque<std::int64_t>& stamps, std::int64_t now_ns) const;
  double rate(const std::deque<std::int64_t>& stamps, std::int64_t now_ns) const;

  const std::int64_t start_ns_;
  const std::int64_t window_ns_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::deque<std::int64_t> in_;  // stamps in the window
  mutable std::deque<std::int64_t> out_;
  std::vector<double> times_ms_;  // ring buffer of processing times
  std::size_t next_ = 0;          // ring buffer write position
  std::uint64_t frames_in_ = 0;
  std::uint64_t frames_out_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace irpos::app
