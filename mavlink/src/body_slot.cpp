#include "irpos/mavlink/body_slot.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace irpos::mavlink {

BodySlot::BodySlot() : event_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (event_fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
}

BodySlot::~BodySlot() {
  ::close(event_fd_);
}

void BodySlot::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(event_fd_, &one, sizeof one);  // EAGAIN: already set
}

void BodySlot::clearWake() {
  std::uint64_t count = 0;
  [[maybe_unused]] const ssize_t n = ::read(event_fd_, &count, sizeof count);
}

void BodySlot::put(const BodySample& sample) {
  {
    std::lock_guard lock(mutex_);
    if (sample_) ++replaced_;
    sample_ = sample;
    source_lost_ = false;
  }
  wake();
}

void BodySlot::publisherLost() {
  {
    std::lock_guard lock(mutex_);
    source_lost_ = true;
  }
  wake();
}

void BodySlot::stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  wake();
}

std::optional<BodySample> BodySlot::take() {
  std::lock_guard lock(mutex_);
  std::optional<BodySample> out = std::move(sample_);
  sample_.reset();
  return out;
}

bool BodySlot::hasSample() const {
  std::lock_guard lock(mutex_);
  return sample_.has_value();
}

bool BodySlot::sourceLost() const {
  std::lock_guard lock(mutex_);
  return source_lost_;
}

bool BodySlot::stopped() const {
  std::lock_guard lock(mutex_);
  return stopped_;
}

std::uint64_t BodySlot::replaced() const {
  std::lock_guard lock(mutex_);
  return replaced_;
}

}  // namespace irpos::mavlink
