#include "irpos/vision/plausibility.hpp"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string_view>

namespace irpos::vision {
namespace {

constexpr std::int64_t kMs = 1'000'000;

PlausibilityInput at(double x, double y, double z, std::int64_t stamp_ns = 0) {
  PlausibilityInput c;
  c.position_m = {x, y, z};
  c.stamp_ns = stamp_ns;
  c.residual_px = 0.1;
  c.max_position_sigma_m = 0.01;
  c.led_distance_m = {5, 4.5, 5};
  c.blob_radius_px = {3, 3, 3};
  return c;
}

// The triple of a pose: per LED its distance, emission cosine, field cosine, blob radius and the
// blob's area covariance (xx, yy, xy).
struct Led {
  double distance_m;
  double cos_emission;
  double field_cos;
  double radius_px;
  std::array<double, 3> cov_px2;
};

PlausibilityInput triple(const std::array<Led, 3>& leds) {
  PlausibilityInput c = at(2, 0, 0);
  for (std::size_t i = 0; i < 3; ++i) {
    c.led_distance_m[i] = leds[i].distance_m;
    c.led_cos_emission[i] = leds[i].cos_emission;
    c.led_field_cos[i] = leds[i].field_cos;
    c.blob_radius_px[i] = leds[i].radius_px;
    c.blob_area_cov_px2[i] = leds[i].cov_px2;
  }
  return c;
}

// Neither checkPlausibility nor checkBlobEvidence has anything against the triple.
bool accepted(const PlausibilityInput& c, const PlausibilityParams& p = {}) {
  return !checkPlausibility(c, std::nullopt, p) && !checkBlobEvidence(c, p);
}

bool rejectedFor(const PlausibilityInput& c, std::string_view why,
                 const PlausibilityParams& p = {}) {
  EXPECT_FALSE(checkPlausibility(c, std::nullopt, p)) << "the other checks pass";
  const auto got = checkBlobEvidence(c, p);
  return got && got->find(why) != std::string_view::npos;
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

// Issue #11, F4 (tests/external_render/FINDINGS.md): before the photometry is learned, a merged
// A+B blob taken as B, LED C and a halogen ceiling spot taken as A resected 12 m short. The pose
// puts the spot nearer and more directly lit than C (irradiance 1.5-1.8x C's), yet its blob has
// less than half C's area. The distance rule misses it (2.39 * 1.25 > 2.90 m); irradiance does
// not.
TEST(Plausibility, AMoreBrightlyLitLedMustNotLookSmaller) {
  // seq 96 of the independent renderer's close_pairs_blinds, seed 3 (the wrong pose).
  const auto spot = triple({Led{2.39, 0.92, 0.954, 2.03, {1.1, 1.1, -0.2}},
                            Led{2.21, 0.77, 1.000, 4.18, {9.2, 2.4, 0.2}},
                            Led{2.90, 0.76, 0.999, 2.98, {2.3, 2.3, 0.0}}});
  EXPECT_TRUE(rejectedFor(spot, "more brightly lit"));
  EXPECT_GT(sizeIrradianceExcess(spot), 2.5);
  PlausibilityParams off;
  off.size_irradiance_ratio = 0;
  off.max_row_stretch = 0;
  EXPECT_TRUE(accepted(spot, off)) << "the distance rule alone passes it";

  // The right fix that came nearest (seed 7, calibration_blinds seq 84): C's blob 0.7x A's area
  // at about A's irradiance; within the margin. (Its C blob is stretched along the rows, merged
  // with something beside the LED: the shape rule refuses it, a frame lost, not a wrong fix.)
  const auto right = triple({Led{6.34, 0.98, 0.996, 4.11, {4.4, 4.2, 0.2}},
                             Led{5.77, 0.99, 1.000, 4.30, {4.4, 5.0, 0.0}},
                             Led{6.24, 1.00, 0.997, 3.43, {4.6, 2.1, 0.3}}});
  EXPECT_FALSE(rejectedFor(right, "more brightly lit"));
  EXPECT_LT(sizeIrradianceExcess(right), 1.5);
  EXPECT_TRUE(rejectedFor(right, "merged"));
}

// The lens's vignetting is not calibrated: an LED near the edge of the image may be twice as
// bright at the lens as one in the centre and still give the much smaller blob (cos^4 of 41 deg
// is 0.32). Such a pose is not rejected.
TEST(Plausibility, VignettingMayDimTheLedAtTheEdge) {
  auto c = triple({Led{1.2, 0.95, 0.75, 4.0, {4.0, 4.0, 0.0}},
                   Led{1.3, 0.90, 0.95, 6.0, {9.0, 9.0, 0.0}},
                   Led{1.4, 0.60, 1.00, 6.2, {9.6, 9.6, 0.0}}});
  EXPECT_TRUE(accepted(c, {}));
  // The same LED in the centre: 2.15x C's irradiance, and 0.42x its area.
  c.led_field_cos[0] = 1.0;
  EXPECT_TRUE(rejectedFor(c, "more brightly lit"));
}

// F4 at seq 36-56: the sizes agree with the wrong pose's irradiances, but the merged A+B blob
// is two LED images side by side along the rows (elongation 2.3), its neighbours round.
TEST(Plausibility, TwoMergedLedsAreNotOneLed) {
  // seq 48 of close_pairs_blinds, seed 3 (the wrong pose: the spot, the merged pair, C).
  const auto merged = triple({Led{1.43, 0.98, 0.868, 3.61, {3.1, 3.6, 0.0}},
                              Led{1.15, 0.79, 1.000, 4.72, {13.1, 4.3, 4.0}},
                              Led{1.84, 0.76, 0.998, 3.24, {2.5, 2.9, 0.1}}});
  EXPECT_TRUE(rejectedFor(merged, "merged"));
  PlausibilityParams off;
  off.max_row_stretch = 0;
  EXPECT_TRUE(accepted(merged, off)) << "its sizes fit the pose";

  // A motion blur of 10 px along the rows stretches all three alike (+L^2/12 to xx): each blob
  // is as elongated as the merged pair, and the triple is plausible.
  constexpr double kBlur = 100.0 / 12.0;
  const auto blurred = triple({Led{5.0, 0.95, 1.0, 3.0, {2.3 + kBlur, 2.3, 0.0}},
                               Led{4.5, 0.95, 1.0, 3.1, {2.4 + kBlur, 2.4, 0.0}},
                               Led{5.0, 0.95, 1.0, 3.0, {2.3 + kBlur, 2.3, 0.0}}});
  EXPECT_TRUE(accepted(blurred, {}));
  // ...and the merged pair under the same blur is still two LEDs.
  auto merged_blurred = merged;
  for (auto& cov : merged_blurred.blob_area_cov_px2) cov[0] += kBlur;
  EXPECT_TRUE(rejectedFor(merged_blurred, "merged"));
}

// Blooming spills a saturated core's charge down its column: the simulator's 1.2 m views give the
// front LED's blob an elongation of 2.3 (calibration_flight, seed 1), vertical. Not a merged pair.
TEST(Plausibility, ABloomingStreakIsNotAMergedPair) {
  const auto c = triple({Led{1.30, 0.92, 0.90, 8.1, {12.2, 23.6, 0.4}},
                         Led{0.73, 0.97, 1.00, 17.5, {37.9, 197.3, -0.2}},
                         Led{1.30, 0.92, 0.90, 8.1, {12.2, 23.6, -0.4}}});
  EXPECT_TRUE(accepted(c, {}));
  // The same spread along the rows is a merged pair.
  auto sideways = c;
  sideways.blob_area_cov_px2[1] = {197.3, 37.9, 0.2};
  EXPECT_TRUE(rejectedFor(sideways, "merged"));
}

TEST(Plausibility, ValidateNamesBadParameters) {
  PlausibilityParams p;
  EXPECT_EQ(validate(p), "");
  p.volume_min_m.x() = 100;
  EXPECT_NE(validate(p).find("volume"), std::string::npos);
  p = {};
  p.size_irradiance_ratio = 0.5;
  EXPECT_NE(validate(p).find("size_irradiance_ratio"), std::string::npos);
  p = {};
  p.max_row_stretch = -1;
  EXPECT_NE(validate(p).find("max_row_stretch"), std::string::npos);
  p = {};
  p.stretch_min_area_px = 0;
  EXPECT_NE(validate(p).find("stretch_min_area_px"), std::string::npos);
}

}  // namespace
}  // namespace irpos::vision
