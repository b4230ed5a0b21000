#include "irpos/can/fix_slot.hpp"

#include <chrono>

namespace irpos::can {

void FixSlot::put(const vision::Fix& fix, std::int64_t received_ns) {
  {
    std::lock_guard lock(mutex_);
    if (fix_) ++replaced_;
    fix_ = ReceivedFix{fix, received_ns};
    source_lost_ = false;
    publisher_alive_ = true;  // a sample names its writer exactly; liveliness may not
    ++events_;
  }
  cv_.notify_one();
}

void FixSlot::publisherLost() {
  {
    std::lock_guard lock(mutex_);
    source_lost_ = true;
    ++events_;
  }
  cv_.notify_one();
}

void FixSlot::setPublisherAlive(bool alive) {
  std::lock_guard lock(mutex_);
  publisher_alive_ = alive;
}

void FixSlot::setForeignWriters(std::uint32_t count) {
  {
    std::lock_guard lock(mutex_);
    if (foreign_writers_ == count) return;
    foreign_writers_ = count;
    ++events_;
  }
  cv_.notify_one();
}

std::uint32_t FixSlot::foreignWriters() const {
  std::lock_guard lock(mutex_);
  return foreign_writers_;
}

std::optional<ReceivedFix> FixSlot::take() {
  std::lock_guard lock(mutex_);
  std::optional<ReceivedFix> out = std::move(fix_);
  fix_.reset();
  return out;
}

bool FixSlot::hasFix() const {
  std::lock_guard lock(mutex_);
  return fix_.has_value();
}

bool FixSlot::sourceLost() const {
  std::lock_guard lock(mutex_);
  return source_lost_;
}

bool FixSlot::publisherAlive() const {
  std::lock_guard lock(mutex_);
  return publisher_alive_;
}

std::uint64_t FixSlot::replaced() const {
  std::lock_guard lock(mutex_);
  return replaced_;
}

std::uint64_t FixSlot::events() const {
  std::lock_guard lock(mutex_);
  return events_;
}

void FixSlot::waitUntil(std::int64_t deadline_ns, std::uint64_t seen) {
  std::unique_lock lock(mutex_);
  const std::chrono::steady_clock::time_point until{std::chrono::nanoseconds(deadline_ns)};
  cv_.wait_until(lock, until, [&] { return events_ != seen || stopped_; });
}

void FixSlot::stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    ++events_;
  }
  cv_.notify_all();
}

bool FixSlot::stopped() const {
  std::lock_guard lock(mutex_);
  return stopped_;
}

}  // namespace irpos::can
