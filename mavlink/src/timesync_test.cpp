#include "irpos/mavlink/timesync.hpp"

#include <gtest/gtest.h>

namespace irpos::mavlink {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(Timesync, OffsetFromTheMidpoint) {
  TimesyncEstimator t;
  EXPECT_FALSE(t.synced());
  // Sent at 1000 ms ours, answered at 1004 ms ours; FC said 50 002 ms at the midpoint.
  EXPECT_TRUE(t.addSample(1000 * kMs, 50'002 * kMs, 1004 * kMs));
  EXPECT_TRUE(t.synced());
  EXPECT_EQ(t.offsetNs(), 49'000 * kMs);
  EXPECT_EQ(t.toFcTime(2000 * kMs), 51'000 * kMs);
}

TEST(Timesync, SlowRoundTripsAreRefused) {
  TimesyncEstimator t({.max_round_trip_ns = 10 * kMs});
  EXPECT_FALSE(t.addSample(0, 5 * kMs, 11 * kMs));
  EXPECT_FALSE(t.addSample(10 * kMs, 5 * kMs, 9 * kMs));  // answered before asked
  EXPECT_FALSE(t.synced());
}

TEST(Timesync, SmoothsAndRestartsOnAJump) {
  TimesyncEstimator t(
      {.max_round_trip_ns = 50 * kMs, .smoothing = 0.5, .reset_jump_ns = 1000 * kMs});
  t.addSample(0, 100 * kMs, 0);
  t.addSample(0, 102 * kMs, 0);
  EXPECT_EQ(t.offsetNs(), 101 * kMs);
  t.addSample(0, 5000 * kMs, 0);  // the FC rebooted: its clock restarted
  EXPECT_EQ(t.offsetNs(), 5000 * kMs);
  EXPECT_EQ(t.resets(), 1u);
}

}  // namespace
}  // namespace irpos::mavlink
