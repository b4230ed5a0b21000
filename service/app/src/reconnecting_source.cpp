// ReconnectingSource: a failed camera is dropped and reopened after a growing delay; a reopen
// that throws counts as a failure like a lost stream. Nothing here ends the process.
#include "irpos/app/reconnecting_source.hpp"

#include <spdlog/spdlog.h>

namespace irpos::app {

namespace {

// A backoff delay in whole milliseconds, for the log.
long long millis(std::chrono::nanoseconds d) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(d).count();
}

}  // namespace

ReconnectingSource::ReconnectingSource(std::string uri, Opener open, common::Backoff backoff,
                                       std::unique_ptr<FrameSource> first)
    : FrameSource(std::move(uri)),
      open_(std::move(open)),
      backoff_(backoff),
      inner_(std::move(first)),
      opened_once_(inner_ != nullptr) {
  setState(inner_ ? SourceState::kStreaming : SourceState::kOpening);
}

void ReconnectingSource::interrupt() {
  {
    std::lock_guard lock(stop_mutex_);
    stopped_ = true;
    // A camera read that blocks (a stalled network camera) returns too. inner_ changes only
    // under this lock, so it is not destroyed while this runs.
    if (inner_) inner_->interrupt();
  }
  stop_cv_.notify_all();
}

std::optional<Frame> ReconnectingSource::next() {
  if (state() == SourceState::kEnded) return std::nullopt;
  {
    std::lock_guard lock(stop_mutex_);
    if (stopped_) return std::nullopt;
  }
  if (!inner_) {
    {
      std::unique_lock lock(stop_mutex_);
      if (stop_cv_.wait_until(lock, retry_at_, [this] { return stopped_; })) return std::nullopt;
    }
    if (failures_ > 0) setState(SourceState::kOpening);
    try {
      std::unique_ptr<FrameSource> opened = open_();
      std::lock_guard lock(stop_mutex_);
      if (stopped_) return std::nullopt;  // interrupted while opening: it would not be woken
      inner_ = std::move(opened);
    } catch (const std::exception& e) {
      ++failures_;
      retry_at_ = std::chrono::steady_clock::now() + backoff_.delay(failures_);
      spdlog::warn("{}: reopen failed ({}), retrying in {} ms", uri(), e.what(),
                   millis(backoff_.delay(failures_)));
      setState(SourceState::kLost, e.what());
      return std::nullopt;
    }
    if (opened_once_) updateStatus([](SourceStatus& s) { ++s.reconnects; });
    opened_once_ = true;
    setState(SourceState::kStreaming);
  }
  std::optional<Frame> f = inner_->next();
  if (f) {
    failures_ = 0;  // a delivered frame resets the backoff
    f->discontinuity = f->discontinuity || just_reopened_;
    just_reopened_ = false;
    updateStatus([](SourceStatus& s) {
      s.state = SourceState::kStreaming;
      ++s.frames;
    });
    return f;
  }
  {
    std::lock_guard lock(stop_mutex_);
    if (stopped_) return std::nullopt;  // interrupted: shutting down, not a lost camera
  }
  const SourceStatus inner = inner_->status();
  if (inner.state == SourceState::kEnded) {
    setState(SourceState::kEnded);
    return std::nullopt;
  }
  // Lost (or stuck opening): drop it and reopen after the backoff.
  const std::string why = inner.last_error.empty() ? uri() + ": no frame" : inner.last_error;
  {
    std::lock_guard lock(stop_mutex_);
    inner_.reset();
  }
  ++failures_;
  just_reopened_ = true;
  retry_at_ = std::chrono::steady_clock::now() + backoff_.delay(failures_);
  // `why` names the source already (every source error starts with its URI).
  spdlog::warn("{}; reopening in {} ms", why, millis(backoff_.delay(failures_)));
  setState(SourceState::kLost, why);
  return std::nullopt;
}

}  // namespace irpos::app
