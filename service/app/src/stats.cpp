#include "irpos/app/stats.hpp"

#include <algorithm>
#include <cmath>

#include "irpos/common/percentile.hpp"

namespace irpos::app {
namespace {

constexpr std::size_t kMaxStamps = 100'000;  // ~1.6 s at the bench's 60 000 fps: plenty

}  // namespace

Stats::Stats(std::int64_t start_ns, std::int64_t window_ns, std::size_t samples)
    : start_ns_(start_ns),
      window_ns_(std::max<std::int64_t>(window_ns, 1)),
      capacity_(std::max<std::size_t>(samples, 1)) {
  times_ms_.reserve(capacity_);
}

void Stats::trim(std::deque<std::int64_t>& stamps, std::int64_t now_ns) const {
  while (!stamps.empty() && (stamps.front() <= now_ns - window_ns_ || stamps.size() > kMaxStamps)) {
    stamps.pop_front();
  }
}

double Stats::rate(const std::deque<std::int64_t>& stamps, std::int64_t now_ns) const {
  // Over the window, or over the uptime while that is shorter (no low reading at start).
  const std::int64_t span = std::min(window_ns_, now_ns - start_ns_);
  if (span <= 0) return 0;
  return static_cast<double>(stamps.size()) * 1e9 / static_cast<double>(span);
}

void Stats::frameIn(std::int64_t now_ns) {
  std::lock_guard lock(mutex_);
  ++frames_in_;
  in_.push_back(now_ns);
  trim(in_, now_ns);
}

void Stats::frameOut(std::int64_t now_ns, double processing_ms) {
  std::lock_guard lock(mutex_);
  ++frames_out_;
  out_.push_back(now_ns);
  trim(out_, now_ns);
  if (times_ms_.size() < capacity_) {
    times_ms_.push_back(processing_ms);
  } else {
    times_ms_[next_] = processing_ms;
  }
  next_ = (next_ + 1) % capacity_;
}

void Stats::dropped(std::uint64_t count) {
  std::lock_guard lock(mutex_);
  dropped_ += count;
}

StatsSnapshot Stats::snapshot(std::int64_t now_ns) const {
  std::lock_guard lock(mutex_);
  trim(in_, now_ns);
  trim(out_, now_ns);
  StatsSnapshot s;
  s.uptime_s = static_cast<double>(now_ns - start_ns_) * 1e-9;
  s.fps_in = rate(in_, now_ns);
  s.fps_out = rate(out_, now_ns);
  s.frames_in = frames_in_;
  s.frames_out = frames_out_;
  s.dropped = dropped_;
  std::vector<double> sorted = times_ms_;
  std::sort(sorted.begin(), sorted.end());
  s.samples = sorted.size();
  s.processing_p50_ms = common::percentileOfSorted(sorted, 50);
  s.processing_p90_ms = common::percentileOfSorted(sorted, 90);
  s.processing_p99_ms = common::percentileOfSorted(sorted, 99);
  return s;
}

}  // namespace irpos::app
