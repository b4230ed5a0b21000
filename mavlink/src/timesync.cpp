#include "irpos/mavlink/timesync.hpp"

#include <cmath>
#include <cstdlib>

namespace irpos::mavlink {

bool TimesyncEstimator::addSample(std::int64_t request_ns, std::int64_t fc_ns,
                                  std::int64_t now_ns) {
  const std::int64_t rtt = now_ns - request_ns;
  if (rtt < 0 || rtt > options_.max_round_trip_ns) return false;
  last_rtt_ = rtt;
  const std::int64_t sample = fc_ns - (request_ns + rtt / 2);
  if (offset_ && std::abs(sample - *offset_) > options_.reset_jump_ns) {
    offset_.reset();
    ++resets_;
  }
  // Smoothing on the difference only (small), so no precision is lost on the offset itself.
  offset_ =
      offset_ ? *offset_ + std::llround(options_.smoothing * static_cast<double>(sample - *offset_))
              : sample;
  ++samples_;
  return true;
}

}  // namespace irpos::mavlink
