#include "irpos/app/stats.hpp"

#include <gtest/gtest.h>

namespace irpos::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(Stats, RatesOverTheWindow) {
  Stats s(0, 1000 * kMs);
  // 60 fps in, 30 fps out for 3 s.
  for (int i = 1; i <= 180; ++i) {
    const std::int64_t t = i * 1000 * kMs / 60;
    s.frameIn(t);
    if (i % 2 == 0) s.frameOut(t, 1.0);
  }
  const auto snap = s.snapshot(3000 * kMs);
  EXPECT_NEAR(snap.fps_in, 60, 1.01);
  EXPECT_NEAR(snap.fps_out, 30, 1.01);
  EXPECT_EQ(snap.frames_in, 180u);
  EXPECT_EQ(snap.frames_out, 90u);
  EXPECT_DOUBLE_EQ(snap.uptime_s, 3.0);
  // Nothing for 2 s: the rates fall to zero, the totals stay.
  const auto later = s.snapshot(5000 * kMs);
  EXPECT_EQ(later.fps_in, 0);
  EXPECT_EQ(later.frames_in, 180u);
}

TEST(Stats, RateAtStartUsesTheUptime) {
  Stats s(0, 2000 * kMs);
  for (int i = 1; i <= 30; ++i) s.frameIn(i * 1000 * kMs / 60);
  EXPECT_NEAR(s.snapshot(500 * kMs).fps_in, 60, 0.01);
}

TEST(Stats, PercentilesOverTheLastFrames) {
  Stats s(0, 1000 * kMs, 100);
  for (int i = 1; i <= 100; ++i) s.frameOut(i, static_cast<double>(i));
  auto snap = s.snapshot(200);
  EXPECT_EQ(snap.samples, 100u);
  // common::percentile (linear between closest ranks) of 1..100.
  EXPECT_DOUBLE_EQ(snap.processing_p50_ms, 50.5);
  EXPECT_NEAR(snap.processing_p90_ms, 90.1, 1e-9);
  EXPECT_NEAR(snap.processing_p99_ms, 99.01, 1e-9);
  // 100 more at 1000 ms replace the old ones: the buffer is bounded.
  for (int i = 0; i < 100; ++i) s.frameOut(300 + i, 1000);
  snap = s.snapshot(500);
  EXPECT_EQ(snap.samples, 100u);
  EXPECT_DOUBLE_EQ(snap.processing_p50_ms, 1000);
}

TEST(Stats, EmptyAndDrops) {
  Stats s(10, 1000 * kMs);
  auto snap = s.snapshot(10);
  EXPECT_EQ(snap.fps_in, 0);
  EXPECT_EQ(snap.processing_p99_ms, 0);
  s.dropped();
  s.dropped(4);
  EXPECT_EQ(s.snapshot(20).dropped, 5u);
}

}  // namespace
}  // namespace irpos::app
