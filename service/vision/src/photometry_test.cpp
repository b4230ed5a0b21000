#include "irpos/vision/photometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace irpos::vision {
namespace {

// A saturated Gaussian core: radius = s * sqrt(2 ln(k cos / (d^2 T))), the sim's own law.
double coreRadius(double range_m, double cos_emission) {
  return 1.6 * std::sqrt(2.0 * std::log(1e5 * cos_emission / (range_m * range_m * 120.0)));
}

PhotometricModel learned(double d0 = 1.5, double d1 = 12.0, double c0 = 0.6, int n = 300) {
  PhotometricModel m;
  for (int i = 0; i < n; ++i) {
    const double d = d0 * std::pow(d1 / d0, (i % 37) / 36.0);
    const double c = c0 + (1.0 - c0) * ((i * 7) % 11) / 10.0;
    m.add({d, c, coreRadius(d, c)});
  }
  return m;
}

TEST(Photometry, LearnsTheSizeOfAnLedAtEveryRangeAndAngle) {
  const PhotometricParams p;
  const PhotometricModel m = learned();
  ASSERT_TRUE(m.ready(p));
  for (double d : {1.5, 3.0, 6.0, 10.0, 12.0}) {
    for (double c : {0.6, 0.8, 1.0}) {
      EXPECT_NEAR(m.predictRadiusPx(d, c), coreRadius(d, c), 0.15) << d << " m, cos " << c;
    }
  }
  EXPECT_LE(m.sigmaLn(5.0, p), p.min_sigma_ln + 1e-12);  // the law is smooth: only the floor
}

TEST(Photometry, NotReadyBeforeEnoughFixesOrRangeSpan) {
  PhotometricParams p;
  EXPECT_FALSE(learned(1.5, 12.0, 0.6, 3 * p.min_fixes - 3).ready(p));
  EXPECT_TRUE(learned(1.5, 12.0, 0.6, 3 * p.min_fixes).ready(p));
  EXPECT_FALSE(learned(5.0, 6.0).ready(p));  // one distance: no slope with range
  const std::array<LedSighting, 3> huge{{{5, 1, 30}, {5, 1, 30}, {5, 1, 30}}};
  EXPECT_FALSE(checkPhotometry(huge, learned(5.0, 6.0), p).has_value());
}

TEST(Photometry, RejectsBlobsTooLargeOrSmallForThePosesRange) {
  const PhotometricParams p;
  const PhotometricModel m = learned();
  const auto at = [](double d, double r) {
    return std::array<LedSighting, 3>{{{d, 0.9, r}, {d - 0.4, 1.0, r}, {d, 0.9, r}}};
  };
  EXPECT_FALSE(checkPhotometry(at(10.0, coreRadius(10.0, 0.9)), m, p).has_value());
  // Window panes as large as LEDs at 3 m, resected at 10 m.
  EXPECT_TRUE(checkPhotometry(at(10.0, coreRadius(3.0, 0.9)), m, p).has_value());
  // LED-sized blobs at 10 m put at 3 m by a wrong pose.
  EXPECT_TRUE(checkPhotometry(at(3.0, coreRadius(10.0, 0.9)), m, p).has_value());
  PhotometricParams off = p;
  off.enabled = false;
  EXPECT_FALSE(checkPhotometry(at(10.0, coreRadius(3.0, 0.9)), m, off).has_value());
}

TEST(Photometry, OutsideTheLearnedRangeOnlyTheSafeSideIsChecked) {
  const PhotometricParams p;
  const PhotometricModel m = learned(2.0, 8.0);
  const auto at = [](double d, double r) {
    return std::array<LedSighting, 3>{{{d, 1.0, r}, {d, 1.0, r}, {d, 1.0, r}}};
  };
  // Farther than learned: an LED there is smaller than at 8 m, never larger.
  EXPECT_FALSE(checkPhotometry(at(15.0, coreRadius(15.0, 1.0)), m, p).has_value());
  EXPECT_TRUE(checkPhotometry(at(15.0, coreRadius(1.5, 1.0)), m, p).has_value());
  // Nearer than learned: larger than at 2 m, never smaller.
  EXPECT_FALSE(checkPhotometry(at(1.0, coreRadius(1.0, 1.0)), m, p).has_value());
  EXPECT_TRUE(checkPhotometry(at(1.0, coreRadius(7.0, 1.0)), m, p).has_value());
}

TEST(Photometry, Chi2TellsTheLabellingThatFitsTheSizes) {
  const PhotometricParams p;
  const PhotometricModel m = learned();
  const std::array<LedSighting, 3> fits{{{4.0, 0.9, coreRadius(4.0, 0.9)},
                                         {3.6, 1.0, coreRadius(3.6, 1.0)},
                                         {4.0, 0.9, coreRadius(4.0, 0.9)}}};
  // The same blobs put at 6 m by another labelling's pose.
  std::array<LedSighting, 3> other = fits;
  for (auto& s : other) s.range_m = 6.0;
  const auto good = photometricChi2(fits, m, p);
  const auto bad = photometricChi2(other, m, p);
  ASSERT_TRUE(good && bad);
  EXPECT_LT(*good, 1.0);
  EXPECT_GT(*bad, *good + p.decisive_chi2);
  // Not ready: no verdict.
  EXPECT_FALSE(photometricChi2(fits, PhotometricModel{}, p).has_value());
}

TEST(Photometry, SpreadRefusesAStandInWhoseBlobsDisagreeWithEachOther) {
  const PhotometricParams p;
  const PhotometricModel m = learned();
  // Seed 1 frame 377 of stray_leds_hidden: two LEDs 8 m away and a stray beside the hidden one,
  // resected at 5.65 m. The LEDs' blobs are ~3 sigma smaller than an LED's there, the stray's
  // ~3 sigma larger: each inside the per-blob gate, not together.
  const double pose_m = 5.65;
  const double stray_px = coreRadius(pose_m, 1.0) * std::exp(0.125);
  const std::array<LedSighting, 3> stand_in{{{pose_m, 1.0, coreRadius(8.0, 1.0)},
                                             {pose_m, 1.0, coreRadius(8.0, 1.0)},
                                             {pose_m, 1.0, stray_px}}};
  EXPECT_FALSE(checkPhotometry(stand_in, m, p).has_value());
  const auto spread = photometricSpread(stand_in, m, p);
  ASSERT_TRUE(spread.has_value());
  EXPECT_EQ(spread->degrees_of_freedom, 2);
  EXPECT_GT(spread->chi2, p.max_spread_chi2);
  EXPECT_TRUE(checkPhotometricSpread(stand_in, m, p).has_value());
  // Three LEDs whose cores all grew alike (a brighter exposure, a lamp's glare behind them):
  // 4 sigma each, shared, so no spread.
  std::array<LedSighting, 3> shared{{{6.0, 0.9, 0}, {5.6, 1.0, 0}, {6.0, 0.8, 0}}};
  for (auto& s : shared) s.radius_px = coreRadius(s.range_m, s.cos_emission) * std::exp(0.16);
  EXPECT_FALSE(checkPhotometry(shared, m, p).has_value());
  EXPECT_FALSE(checkPhotometricSpread(shared, m, p).has_value());
  // A blob outside the learned range is not judged, and two are no verdict (the edge of the
  // model, where right triples differ most).
  std::array<LedSighting, 3> edge = stand_in;
  edge[2].range_m = 20.0;
  EXPECT_FALSE(checkPhotometricSpread(edge, m, p).has_value());
  PhotometricParams off = p;
  off.max_spread_chi2 = 0;
  EXPECT_FALSE(checkPhotometricSpread(stand_in, m, off).has_value());
  off.max_spread_chi2 = -1;
  EXPECT_FALSE(validate(off).empty());
}

TEST(Photometry, SightingsOfAPose) {
  const std::array<Eigen::Vector3d, 3> leds{Eigen::Vector3d(0, -0.5, 0), Eigen::Vector3d(0.5, 0, 0),
                                            Eigen::Vector3d(0, 0.5, 0)};
  const auto s = sightingsOf({4.0, 3.0, 0.0}, leds, {2, 3, 4}, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(s[1].range_m, std::hypot(3.5, 3.0), 1e-12);
  EXPECT_NEAR(s[1].cos_emission, 3.5 / std::hypot(3.5, 3.0), 1e-12);
  EXPECT_NEAR(s[0].cos_emission, 4.0 / std::hypot(4.0, 3.5), 1e-12);
  EXPECT_EQ(s[2].radius_px, 4);
}

TEST(Photometry, StateRoundTripsAndBadStateIsRefused) {
  const PhotometricModel m = learned();
  const auto copy = PhotometricModel::fromState(m.state());
  ASSERT_TRUE(copy.has_value());
  EXPECT_DOUBLE_EQ(copy->predictRadiusPx(5.0, 0.9), m.predictRadiusPx(5.0, 0.9));
  auto bad = m.state();
  bad.knots[3].yy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(PhotometricModel::fromState(bad).has_value());
  bad = m.state();
  bad.sightings = -3;
  EXPECT_FALSE(PhotometricModel::fromState(bad).has_value());
  bad = m.state();
  bad.min_range_m = 0;
  EXPECT_FALSE(PhotometricModel::fromState(bad).has_value());
  bad = m.state();
  bad.shape.ax[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(PhotometricModel::fromState(bad).has_value());
  bad = m.state();
  bad.shape.blobs = 5;  // learned blobs without a radius span
  EXPECT_FALSE(PhotometricModel::fromState(bad).has_value());
}

// Real blobs (golden data): the independent renderer's frames (tests/external_render, seed 1),
// blob radius and area covariance xx, yy, xy as irpos's findBlobs measured them.
using Shapes = std::array<BlobShape, 3>;

// 44 LED blobs of confirmed fixes of the blinds-down calibration flight, up to 6 per shape knot
// (2.9-12.8 px): the saturated cores bloom along the columns (yy > xx) more as they grow.
PhotometricParams shapeParams() {
  PhotometricParams p;
  p.min_fixes = 10;  // 30 blobs
  return p;
}
PhotometricModel learnedShape() {
  const std::vector<BlobShape> leds{
      {3.04, {2.464, 2.283, -0.149}},   {2.99, {2.333, 2.252, 0.000}},
      {2.93, {2.256, 2.256, -0.012}},   {2.99, {2.333, 2.252, -0.000}},
      {2.99, {2.333, 2.252, 0.000}},    {2.93, {1.856, 2.621, -0.178}},
      {3.74, {3.174, 3.970, 0.000}},    {3.52, {3.058, 3.290, 0.000}},
      {3.34, {2.557, 3.174, -0.159}},   {3.24, {2.691, 2.750, 0.000}},
      {3.19, {2.798, 2.473, 0.053}},    {3.09, {2.417, 2.560, 0.000}},
      {4.75, {5.295, 6.273, 0.000}},    {4.18, {4.327, 4.631, 0.063}},
      {4.07, {4.179, 4.179, 0.000}},    {3.99, {3.938, 4.196, -0.038}},
      {4.15, {4.168, 4.602, 0.000}},    {3.83, {3.664, 3.841, -0.053}},
      {5.94, {8.392, 9.574, 0.105}},    {5.59, {7.438, 8.389, 0.103}},
      {5.86, {8.058, 9.543, -0.136}},   {4.95, {5.932, 6.549, 0.092}},
      {5.41, {6.552, 8.514, -0.042}},   {4.79, {5.318, 6.477, -0.027}},
      {7.44, {12.548, 16.162, 0.006}},  {6.91, {10.907, 13.729, 0.020}},
      {6.41, {9.588, 11.471, -0.280}},  {7.14, {11.324, 15.467, -0.007}},
      {5.97, {7.961, 10.418, -0.259}},  {6.00, {8.318, 10.146, -0.186}},
      {9.24, {18.775, 27.651, 0.349}},  {9.03, {18.040, 26.217, -0.260}},
      {8.35, {15.728, 21.291, -0.159}}, {7.86, {13.849, 18.882, 0.108}},
      {8.37, {15.568, 21.644, 0.391}},  {7.53, {12.897, 16.802, -0.126}},
      {10.17, {22.733, 34.875, 0.231}}, {11.55, {28.523, 48.437, 0.033}},
      {11.07, {26.239, 43.938, 0.111}}, {10.66, {23.860, 40.753, 0.082}},
      {9.97, {21.278, 33.962, 0.000}},  {9.47, {19.523, 30.146, 0.002}},
      {12.78, {34.507, 62.234, 0.166}}, {12.13, {31.039, 55.627, 0.233}},
  };
  PhotometricModel m;
  for (const BlobShape& b : leds) m.addShape(b);
  return m;
}

TEST(Photometry, ShapeRejectsRealWindowPanesAndKeepsRealLeds) {
  const PhotometricModel m = learnedShape();
  const PhotometricParams p = shapeParams();
  // Three sunlit panes of both windows (close_pairs row 17, FINDINGS.md F3): resected to a level
  // pose at 1.6 m, of the size the photometry expects there; elongation 1.75, 1.25, 1.30, wider
  // than tall where an LED of that size is taller than wide.
  EXPECT_TRUE(checkShape(Shapes{{{11.73, {71.172, 27.719, -12.405}},
                                 {14.07, {65.402, 42.058, 1.499}},
                                 {11.94, {54.593, 34.969, 6.213}}}},
                         m, p, 0)
                  .has_value());
  // Three panes of distractors row 83 (elongation 1.16, 1.64, 1.09), published at 1.7 m.
  EXPECT_TRUE(checkShape(Shapes{{{10.85, {26.991, 35.565, 1.433}},
                                 {10.69, {75.196, 49.763, 25.474}},
                                 {9.67, {33.276, 31.122, 2.621}}}},
                         m, p, 0)
                  .has_value());
  // The LEDs at 1.5 m (survey_blinds: the most elongated of that flight, 1.24-1.36) and in a
  // fast turn with motion blur (fast_turns_blinds, 4.3 m): LEDs, without any blur allowance.
  for (const Shapes& leds : {Shapes{{{10.88, {25.661, 40.592, 0.690}},
                                     {13.55, {38.801, 72.012, -0.010}},
                                     {9.98, {21.714, 33.020, -0.708}}}},
                             Shapes{{{4.82, {4.936, 7.134, -0.236}},
                                     {5.89, {8.270, 9.401, -0.134}},
                                     {5.50, {7.509, 7.828, 0.029}}}}}) {
    EXPECT_EQ(checkShape(leds, m, p, 0), std::nullopt) << leds[0].radius_px;
  }
  // The LEDs in a fast turn with the rolling shutter (fast_turns_rs, 5.9 m, elongation
  // 1.14-1.24, all three wider than tall): their track moved 17 px since the frame before, so
  // the shared stretch is a possible blur. The same blobs without a track (a cold start in that
  // turn) are not taken: no fix is the price.
  const Shapes turning{{{3.95, {4.885, 3.220, 0.214}},
                        {4.22, {5.190, 3.991, 0.000}},
                        {4.15, {5.024, 3.815, 0.000}}}};
  EXPECT_EQ(checkShape(turning, m, p, 17.0), std::nullopt);
  EXPECT_TRUE(checkShape(turning, m, p, 0).has_value());
}

TEST(Photometry, ShapeAllowsTheTracksMotionBlurAndNoMore) {
  const PhotometricModel m = learnedShape();
  const PhotometricParams p = shapeParams();
  // Three LED discs of radius 5 px smeared by a 9 px horizontal motion blur: a streak of length
  // L adds L^2 / 12 to the area variance along it.
  const auto smeared = [](double r, double blur) {
    return BlobShape{r, {r * r / 4 + blur * blur / 12, r * r / 4 + 1.0 / 12, 0}};
  };
  const Shapes blurred{smeared(5.0, 9), smeared(5.2, 9), smeared(4.8, 9)};
  // Still: an LED cannot be stretched alike with the other two without moving.
  EXPECT_TRUE(checkShape(blurred, m, p, 0).has_value());
  EXPECT_TRUE(checkShape(blurred, m, p, 4).has_value());
  // The track moved 9 px a frame: that much blur is possible.
  EXPECT_EQ(checkShape(blurred, m, p, 9), std::nullopt);
  // But a blur shared by all three does not excuse one blob of another shape.
  Shapes odd = blurred;
  odd[1] = smeared(5.2, 20);
  EXPECT_TRUE(checkShape(odd, m, p, 20).has_value());
}

TEST(Photometry, ShapeIsJudgedOnlyWhereLearned) {
  const PhotometricParams p = shapeParams();
  const Shapes panes{{{11.73, {71.172, 27.719, -12.405}},
                      {14.07, {65.402, 42.058, 1.499}},
                      {11.94, {54.593, 34.969, 6.213}}}};
  // Fewer blobs than 3 * min_fixes: not yet.
  PhotometricModel few;
  for (int i = 0; i < 29; ++i) few.addShape({12.0, {31.0, 55.0, 0.2}});
  EXPECT_EQ(checkShape(panes, few, p, 0), std::nullopt);
  few.addShape({12.0, {31.0, 55.0, 0.2}});
  EXPECT_TRUE(checkShape(panes, few, p, 0).has_value());
  // Blobs of a radius far from any learned one are not judged (how a larger LED blooms is not
  // known); off, nothing is.
  const PhotometricModel m = learnedShape();
  EXPECT_FALSE(m.predictShape(40.0, p).has_value());
  EXPECT_FALSE(m.predictShape(1.5, p).has_value());
  EXPECT_TRUE(m.predictShape(8.0, p).has_value());
  PhotometricParams off = p;
  off.shape = false;
  EXPECT_EQ(checkShape(panes, m, off, 0), std::nullopt);
  // Anisotropy: a disc 0, an ellipse twice as tall as wide (-0.6, 0): (1 - 4) / (1 + 4).
  EXPECT_NEAR(anisotropyOf({1, 1, 0}).norm(), 0, 1e-12);
  EXPECT_NEAR(anisotropyOf({1, 4, 0}).x(), -0.6, 1e-12);
  // Bad input learns nothing.
  PhotometricModel none;
  none.addShape({std::numeric_limits<double>::quiet_NaN(), {1, 1, 0}});
  none.addShape({3, {std::numeric_limits<double>::infinity(), 1, 0}});
  none.addShape({-2, {1, 1, 0}});
  EXPECT_EQ(none.state().shape.blobs, 0);
}

TEST(Photometry, ImpossibleSightingsAreNotLearned) {
  PhotometricModel m;
  m.add({std::numeric_limits<double>::quiet_NaN(), 1, 3});
  m.add({5, 0.0, 3});  // seen from behind the beam
  m.add({-1, 1, 3});
  EXPECT_EQ(m.state().sightings, 0);
}

}  // namespace
}  // namespace irpos::vision
