// The flight controller's clock seen from ours, from MAVLink TIMESYNC round trips: we ask with
// ts1 = our time, it answers with tc1 = its time; its clock at the round trip's midpoint minus
// ours is one offset sample. Slow round trips (queued serial bytes) are refused: their midpoint
// says little. A jump beyond a second is a flight-controller reboot: the estimate restarts.
#pragma once

#include <cstdint>
#include <optional>

namespace irpos::mavlink {

struct TimesyncOptions {
  std::int64_t max_round_trip_ns = 50'000'000;  // slower answers are not used
  double smoothing = 0.1;                       // weight of each new sample (0..1]
  std::int64_t reset_jump_ns = 1'000'000'000;   // a sample this far off restarts the estimate
};

class TimesyncEstimator {
 public:
  explicit TimesyncEstimator(TimesyncOptions options = {}) : options_(options) {}

  // An answer to our request sent at `request_ns` (= its ts1), with the FC's time `fc_ns`,
  // received at `now_ns` (our clock). False if not used (too slow, or time went backwards).
  bool addSample(std::int64_t request_ns, std::int64_t fc_ns, std::int64_t now_ns);

  bool synced() const { return offset_.has_value(); }
  std::int64_t offsetNs() const { return offset_.value_or(0); }
  // Our time -> the FC's time; unchanged while not synced.
  std::int64_t toFcTime(std::int64_t our_ns) const { return our_ns + offsetNs(); }
  std::uint64_t samples() const { return samples_; }  // accepted so far
  std::uint64_t resets() const { return resets_; }    // restarts on a jump
  std::int64_t lastRoundTripNs() const { return last_rtt_; }

 private:
  TimesyncOptions options_;
  // FC time - our time, ns. Integer: the two clocks can be 1.7e18 ns apart (Unix time against
  // boot time), where a double would keep only 256 ns steps.
  std::optional<std::int64_t> offset_;
  std::uint64_t samples_ = 0;
  std::uint64_t resets_ = 0;
  std::int64_t last_rtt_ = 0;
};

}  // namespace irpos::mavlink
