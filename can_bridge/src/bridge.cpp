#include "irpos/can/bridge.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace irpos::can {
namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr std::int64_t kErrorLogPeriodNs = 1'000'000'000;

}  // namespace

Bridge::Bridge(const BridgeOptions& options, std::unique_ptr<CanSocket> socket, FixSlot& slot,
               Clock clock)
    : options_(options), socket_(std::move(socket)), slot_(slot), clock_(std::move(clock)) {
  validate(options_.encoder);
  if (options_.stale_timeout_ns <= 0 || options_.heartbeat_period_ns <= 0 ||
      options_.min_fix_interval_ns < 0 || options_.pending_fixes == 0 || options_.retry_ns <= 0 ||
      options_.reopen_min_ns <= 0 || options_.reopen_max_ns < options_.reopen_min_ns) {
    throw std::invalid_argument("bridge options: periods must be > 0 and pending_fixes >= 1");
  }
  if (!socket_ || !clock_) throw std::invalid_argument("bridge needs a socket and a clock");
  // The encoder compares whole milliseconds; statusInput() rounds the age up to match.
  options_.encoder.stale_after_ms = options_.stale_timeout_ns / kNsPerMs;
}

std::int64_t Bridge::step() {
  const std::int64_t now = clock_();
  if (!work_.fatal) {
    if (!socket_->isOpen() && now >= reopen_at_) reopen(now);
    if (socket_->isOpen()) {
      const ErrorFrames ef = socket_->drainErrorFrames();
      if (ef.total > 0) {
        work_.error_frames += ef.total;
        work_.bus_off += ef.bus_off;
        work_.controller_errors += ef.controller;
        unlogged_error_frames_ += ef.total;
        noteError("CAN error frame: " + ef.last);
      }
      if (unlogged_error_frames_ > 0 && now >= next_error_log_) {
        spdlog::warn("{} CAN error frame(s), last: {} (bus-off so far: {})", unlogged_error_frames_,
                     work_.last_error, work_.bus_off);
        unlogged_error_frames_ = 0;
        next_error_log_ = now + kErrorLogPeriodNs;
      }
    }
    takeFix(now);
    sendStatusIfDue(now);
    flush();
  }

  std::int64_t next = next_heartbeat_;
  if (work_.fatal) next = now + kErrorLogPeriodNs;
  const StatusInput in = statusInput(now);
  if (in.have_fix && !in.source_lost && in.age_ms <= options_.encoder.stale_after_ms) {
    next = std::min(next, last_fix_ns_ + options_.stale_timeout_ns + 1);  // the Stale edge
  }
  if (slot_.hasFix()) next = std::min(next, last_fix_taken_ + options_.min_fix_interval_ns);
  if (!pending_.empty() && retry_at_ >= 0) next = std::min(next, retry_at_);
  if (!socket_->isOpen() && !work_.fatal) next = std::min(next, reopen_at_);

  work_.fixes_skipped = slot_.replaced();
  work_.link_up = socket_->isOpen();
  work_.have_fix = have_fix_;
  work_.last_fix_ns = last_fix_ns_;
  work_.publisher_alive = slot_.publisherAlive();
  work_.state = bridgeState(in, encoder_, options_.encoder);
  std::lock_guard lock(counters_mutex_);
  published_ = work_;
  return next;
}

void Bridge::reopen(std::int64_t now) {
  std::string error;
  const OpenStatus st = socket_->open(error);
  if (st == OpenStatus::Ok) {
    if (opened_once_) {
      ++work_.reconnects;
      spdlog::info("CAN socket reopened (reconnect {})", work_.reconnects);
    } else {
      spdlog::info("CAN socket open");
    }
    opened_once_ = true;
    open_failures_ = 0;
    last_open_error_.clear();
    return;
  }
  noteError(error);
  if (st == OpenStatus::NoAfCan) {
    work_.fatal = true;
    spdlog::error("{}", error);
    return;
  }
  reopen_at_ = now + reopenBackoff().delay(++open_failures_).count();
  if (error != last_open_error_) {  // the same failure again is not logged again
    spdlog::warn("{}; retrying with backoff up to {} ms", error, options_.reopen_max_ns / kNsPerMs);
    last_open_error_ = error;
  }
}

common::Backoff Bridge::reopenBackoff() const {
  return {std::chrono::nanoseconds(options_.reopen_min_ns),
          std::chrono::nanoseconds(options_.reopen_max_ns)};
}

void Bridge::linkLost(std::int64_t now, const std::string& why) {
  spdlog::warn("{}: closing the CAN socket, reopening with backoff", why);
  noteError(why);
  socket_->close();
  for (const Pending& p : pending_) {
    if (p.is_fix) ++work_.fixes_dropped;
  }
  pending_.clear();
  retry_at_ = -1;
  open_failures_ = 1;  // a lost link is retried as after one failure, at the shortest delay
  reopen_at_ = now + reopenBackoff().delay(open_failures_).count();
}

void Bridge::takeFix(std::int64_t now) {
  if (options_.min_fix_interval_ns > 0 && work_.fixes_received > 0 &&
      now < last_fix_taken_ + options_.min_fix_interval_ns) {
    return;  // rate limit: the newest fix waits in the slot
  }
  std::optional<ReceivedFix> r = slot_.take();
  if (!r) return;
  last_fix_taken_ = now;
  ++work_.fixes_received;
  have_fix_ = true;
  last_status_ = r->fix.status;
  last_fix_ns_ = r->received_ns;
  const std::array<CanFrame, kFixFrames> frames = encodeFix(r->fix, encoder_, options_.encoder);
  if (!socket_->isOpen()) {
    ++work_.fixes_dropped;  // nowhere to send it; the status frames resume with the link
    return;
  }
  enqueue(Pending{{frames.begin(), frames.end()}, true, r->received_ns});
}

StatusInput Bridge::statusInput(std::int64_t now) const {
  StatusInput in;
  in.have_fix = have_fix_;
  in.last_status = last_status_;
  const std::int64_t age_ns = now - last_fix_ns_;
  in.age_ms = age_ns <= 0 ? 0 : (age_ns + kNsPerMs - 1) / kNsPerMs;  // rounded up
  in.source_lost = slot_.sourceLost();
  in.writer_conflict = slot_.foreignWriters() > 0;
  return in;
}

void Bridge::sendStatusIfDue(std::int64_t now) {
  const StatusInput in = statusInput(now);
  const BridgeState state = bridgeState(in, encoder_, options_.encoder);
  // A change of state (or of the writer conflict) goes out at once; else at the heartbeat rate.
  if (sent_status_once_ && state == last_sent_state_ && in.writer_conflict == last_sent_conflict_ &&
      now < next_heartbeat_) {
    return;
  }
  if (sent_status_once_ && state != last_sent_state_) {
    spdlog::info("bridge state {} -> {}", static_cast<int>(last_sent_state_),
                 static_cast<int>(state));
  }
  next_heartbeat_ = now + options_.heartbeat_period_ns;
  const CanFrame frame = encodeStatus(in, encoder_, options_.encoder);
  sent_status_once_ = true;
  last_sent_state_ = state;
  last_sent_conflict_ = in.writer_conflict;
  if (socket_->isOpen()) enqueue(Pending{{frame}, false, 0});
}

void Bridge::enqueue(Pending item) {
  if (item.is_fix) {
    const auto fixes = static_cast<std::size_t>(
        std::count_if(pending_.begin(), pending_.end(), [](const Pending& p) { return p.is_fix; }));
    if (fixes >= options_.pending_fixes) {  // drop the oldest pending fix, never block
      pending_.erase(std::find_if(pending_.begin(), pending_.end(),
                                  [](const Pending& p) { return p.is_fix; }));
      ++work_.fixes_dropped;
    }
  } else {
    // Only the newest status frame matters: an older one still waiting is replaced.
    pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                  [](const Pending& p) { return !p.is_fix; }),
                   pending_.end());
  }
  pending_.push_back(std::move(item));
}

void Bridge::flush() {
  while (!pending_.empty() && socket_->isOpen()) {
    Pending& head = pending_.front();
    std::string error;
    const WriteStatus st = socket_->write(head.frames.front(), error);
    switch (st) {
      case WriteStatus::Ok: {
        const std::int64_t written = clock_();
        retry_at_ = -1;
        ++work_.frames_sent;
        if (!head.is_fix) ++work_.status_frames_sent;
        head.frames.erase(head.frames.begin());
        if (head.frames.empty()) {
          if (head.is_fix) {
            ++work_.fixes_sent;
            if (options_.record_latency) {
              std::lock_guard lock(counters_mutex_);
              latencies_.push_back(written - head.received_ns);
            }
          }
          pending_.pop_front();
        }
        break;
      }
      case WriteStatus::QueueFull:
        ++work_.tx_queue_full;
        retry_at_ = clock_() + options_.retry_ns;
        return;
      case WriteStatus::LinkDown:
        ++work_.write_errors;
        linkLost(clock_(), error);
        return;
      case WriteStatus::Failed:
        ++work_.write_errors;
        noteError(error);
        spdlog::warn("{}", error);
        if (head.is_fix) ++work_.fixes_dropped;  // a fix with a frame missing is not usable
        pending_.pop_front();
        break;
    }
  }
}

void Bridge::noteError(const std::string& message) {
  work_.last_error = message;
}

BridgeCounters Bridge::counters() const {
  std::lock_guard lock(counters_mutex_);
  return published_;
}

std::vector<std::int64_t> Bridge::latencies() const {
  std::lock_guard lock(counters_mutex_);
  return latencies_;
}

}  // namespace irpos::can
