#include "irpos/vision/photometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
