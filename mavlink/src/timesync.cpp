#include "irpos/mavlink/timesync.hpp"

#include <cmath>

namespace irpos::mavlink {

bool TimesyncEstimator::addSample(std::int64_t request_ns, std::int64_t fc_ns,
                                  std::int64_t now_ns) {
  const std::int64_t rtt = now_ns - request_ns;
  if (rtt < 0 || rtt > options_.max_round_trip_ns) return false;
  last_rtt_ = rtt;
  const double sample =
      static_cast<double>(fc_ns) - (static_cast<double>(request_ns) + static_cast<double>(rtt) / 2);
  if (offset_ && std::abs(sample - *offset_) > static_cast<double>(options_.reset_jump_ns)) {
    offset_.reset();
    ++resets_;
  }
  offset_ = offset_ ? *offset_ + options_.smoothing * (sample - *offset_) : sample;
  ++samples_;
  return true;
}

}  // namespace irpos::mavlink
