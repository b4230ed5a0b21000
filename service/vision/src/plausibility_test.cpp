#include "irpos/vision/plausibility.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace irpos::vision {
namespace {

constexpr std::int64_t kMs = 1'000'000;

PlausibilityInput at(double x, double y, double z, std::int64_t stamp_ns = 0) {
  return {{x, y, z}, stamp_ns, 0.1, 0.01, {5, 4.5, 5}, {3, 3, 3}};
}

TEST(Plausibility, InsideTheVolumeIsPlausible) {
  EXPECT_FALSE(checkPlausibility(at(5, 0, 0.5), std::nullopt, {}));
}

TEST(Plausibility, OutsideTheVolume) {
  EXPECT_TRUE(checkPlausibility(at(-1, 0, 0), std::nullopt, {}));  // behind the tripod
  EXPECT_TRUE(checkPlausibility(at(5, 0, 9), std::nullopt, {}));   // above the ceiling
  EXPECT_TRUE(
      checkPlausibility(at(std::numeric_limits<double>::quiet_NaN(), 0, 0), std::nullopt, {}));
}

TEST(Plausibility, SpeedAgainstARecentFix) {
  const PreviousFix prev{{5, 0, 0}, 0};
  // 0.1 m in 16.7 ms is 6 m/s: fine. 1 m is 60 m/s: not.
  EXPECT_FALSE(checkPlausibility(at(5.1, 0, 0, 16 * kMs + 666'667), prev, {}));
  const auto why = checkPlausibility(at(6, 0, 0, 16 * kMs + 666'667), prev, {});
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("faster"), std::string_view::npos);
  // An old fix says nothing about speed.
  EXPECT_FALSE(checkPlausibility(at(8, 0, 0, 2000 * kMs), prev, {}));
}

// Mechanism 4 of issue #11: the allowed jump grew with the time since the last fix, so 0.35 s
// after it a wrong triple 1.7 m off passed. Now the bound stops at max_speed * loss_timeout_s and
// a pose beyond it after a longer loss is a new track, to be confirmed.
TEST(Plausibility, MotionBoundStopsGrowingAfterALoss) {
  const PlausibilityParams p;  // 8 m/s, loss_timeout 0.1 s
  EXPECT_NEAR(motionBoundM(0.05, 0, p), 0.4, 1e-12);
  EXPECT_NEAR(motionBoundM(0.35, 0, p), 0.8, 1e-12);
  const PreviousFix prev{{5, 0, 0}, 0};
  EXPECT_EQ(relateToTrack({5.5, 0, 0}, 350 * kMs, 0, prev, p), TrackRelation::Continues);
  EXPECT_EQ(relateToTrack({6.7, 0, 0}, 350 * kMs, 0, prev, p), TrackRelation::NewTrack);
  EXPECT_EQ(relateToTrack({6.7, 0, 0}, 50 * kMs, 0, prev, p), TrackRelation::TooFast);
  EXPECT_EQ(relateToTrack({5, 0, 0}, -10 * kMs, 0, prev, p), TrackRelation::NewTrack);
}

TEST(Plausibility, NewTrackNeedsConsistentFrames) {
  const PlausibilityParams p;  // confirm_frames 2
  std::optional<TrackCandidate> cand;
  EXPECT_FALSE(confirmNewTrack(cand, {7, 0, 0}, 0, 0.01, p));
  // The next frame elsewhere: starts over.
  EXPECT_FALSE(confirmNewTrack(cand, {9, 0, 0}, 17 * kMs, 0.01, p));
  EXPECT_EQ(cand->frames, 1);
  // Consistent with it: confirmed.
  EXPECT_TRUE(confirmNewTrack(cand, {9.05, 0, 0}, 33 * kMs, 0.01, p));
  // A gap longer than the loss timeout does not continue a candidate far away.
  std::optional<TrackCandidate> gap;
  EXPECT_FALSE(confirmNewTrack(gap, {7, 0, 0}, 0, 0.01, p));
  EXPECT_FALSE(confirmNewTrack(gap, {8.5, 0, 0}, 500 * kMs, 0.01, p));
}

TEST(Plausibility, NoiseIsNotSpeed) {
  // Two fixes 1/60 s apart that differ by their noise (sigma 0.1 m at long range).
  PlausibilityInput c = at(15.3, 0, 0, 16 * kMs);
  c.max_position_sigma_m = 0.1;
  EXPECT_FALSE(checkPlausibility(c, PreviousFix{{15.0, 0, 0}, 0}, {}));
}

TEST(Plausibility, ResidualAndUncertainty) {
  PlausibilityInput c = at(5, 0, 0);
  c.residual_px = 3.0;
  EXPECT_TRUE(checkPlausibility(c, std::nullopt, {}));
  c = at(5, 0, 0);
  c.max_position_sigma_m = 5.0;
  EXPECT_TRUE(checkPlausibility(c, std::nullopt, {}));
}

TEST(Plausibility, BlobSizesMustFitTheLedDistances) {
  PlausibilityInput c = at(1, 0, 0);
  c.led_distance_m = {1.1, 0.5, 1.1};  // B much nearer...
  c.blob_radius_px = {7, 15, 7.5};     // ...and larger: fine
  EXPECT_FALSE(checkPlausibility(c, std::nullopt, {}));
  c.blob_radius_px = {7, 6.8, 7.5};  // ...but smaller: a mixed-up triple
  EXPECT_TRUE(checkPlausibility(c, std::nullopt, {}));
  c.led_distance_m = {5.1, 4.6, 5.1};  // at range the sizes say nothing
  EXPECT_FALSE(checkPlausibility(c, std::nullopt, {}));
}

TEST(Plausibility, ValidateNamesBadParameters) {
  PlausibilityParams p;
  EXPECT_EQ(validate(p), "");
  p.volume_min_m.x() = 100;
  EXPECT_NE(validate(p).find("volume"), std::string::npos);
}

}  // namespace
}  // namespace irpos::vision
