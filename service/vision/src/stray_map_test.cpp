#include "irpos/vision/stray_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "irpos/vision/resection.hpp"
#include "test_poses.hpp"

namespace irpos::vision {
namespace {

const std::array<Eigen::Vector3d, 3> kLeds = LedLayout{}.imageOrder();

// The map is off by default (max_entries 0); the measured setting.
StrayMapParams on() {
  StrayMapParams p;
  p.max_entries = 32;
  return p;
}

// A camera in front of the tripod at `range` and azimuth `az` (tripod frame), looking at the
// tripod origin; a ray to `source` from it with Gaussian angular noise of sigma radians.
Eigen::Vector3d eyeAt(double range, double az, double h = 0.3) {
  return {range * std::cos(az), range * std::sin(az), h};
}

StrayRay noisyRay(const Eigen::Vector3d& eye, const Eigen::Vector3d& source, double sigma,
                  std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  Eigen::Vector3d d = (source - eye).normalized();
  // Two directions across the ray.
  const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
  const double du = n(rng);
  const double dv = n(rng);
  d = (d + du * u + dv * v).normalized();
  return {eye, d, sigma};
}

using testing::lookingAtTripod;

TEST(StrayMap, RaysFromSeveralPositionsTriangulateAStaticSource) {
  std::mt19937 rng(3);
  const StrayMapParams p = on();
  const Eigen::Vector3d source(-0.2, 0.65, 0.1);
  StrayMap map;
  // A flight from 3 to 8 m, sweeping +-20 deg: the rays meet at the source.
  for (int i = 0; i < 40; ++i) {
    const double u = i / 40.0;
    map.add(noisyRay(eyeAt(3 + 5 * u, 0.35 * std::sin(6.3 * u)), source, 1e-3, rng), p);
  }
  const auto m = map.mapped(kLeds, p);
  ASSERT_EQ(m.size(), 1U);
  EXPECT_EQ(m[0].rays, 40);
  // 1 mrad at 3-8 m is 3-8 mm a ray: the point is known to a few mm.
  EXPECT_LT((m[0].position_m - source).norm(), 0.02);
  const double sigma = std::sqrt(m[0].cov_m2.trace());
  EXPECT_GT(sigma, 1e-4);
  EXPECT_LT((m[0].position_m - source).norm(), 4 * sigma + 1e-3);
}

TEST(StrayMap, TooFewRaysAreNotAMappedSource) {
  std::mt19937 rng(4);
  const StrayMapParams p = on();
  const Eigen::Vector3d source(-0.4, -0.8, 0.2);
  StrayMap map;
  for (int i = 0; i + 1 < p.min_rays; ++i) {
    map.add(noisyRay(eyeAt(4 + 0.3 * i, 0.05 * i), source, 1e-3, rng), p);
  }
  EXPECT_TRUE(map.mapped(kLeds, p).empty());
  map.add(noisyRay(eyeAt(7, 0.4), source, 1e-3, rng), p);
  EXPECT_EQ(map.mapped(kLeds, p).size(), 1U);
}

// A moving source (a person's phone, a reflection that slides along a surface as the camera
// moves): its rays do not meet in one point, so it is never mapped.
TEST(StrayMap, RaysThatDoNotConvergeAreNotMapped) {
  std::mt19937 rng(5);
  const StrayMapParams p = on();
  StrayMap map;
  for (int i = 0; i < 40; ++i) {
    const double u = i / 40.0;
    // 2 cm a frame sideways: each ray still meets the last ones' point at first.
    const Eigen::Vector3d source(-0.3, 0.6 + 0.02 * i, 0.0);
    map.add(noisyRay(eyeAt(3 + 5 * u, 0.35 * std::sin(6.3 * u)), source, 1e-3, rng), p);
  }
  EXPECT_TRUE(map.mapped(kLeds, p).empty());
}

// An LED must never be learned as a stray: an entry whose uncertainty reaches an LED is not
// mapped (here rays to the front LED itself, as a wrong triple's fixes could give).
TEST(StrayMap, AnEntryAtAnLedIsNeverMapped) {
  std::mt19937 rng(6);
  const StrayMapParams p = on();
  StrayMap map, beside;
  for (int i = 0; i < 30; ++i) {
    const double u = i / 30.0;
    const Eigen::Vector3d eye = eyeAt(3 + 5 * u, 0.35 * std::sin(6.3 * u));
    map.add(noisyRay(eye, kLeds[1], 1e-3, rng), p);
    // 5 cm from it is told apart (the point is known to millimetres).
    beside.add(noisyRay(eye, kLeds[1] + Eigen::Vector3d(0, 0.05, 0), 1e-3, rng), p);
  }
  EXPECT_TRUE(map.mapped(kLeds, p).empty());
  EXPECT_EQ(beside.mapped(kLeds, p).size(), 1U);
}

// Bounded memory: rays of sources seen once or twice (noise, moving things) never push a
// well-supported source out, and the entries stay within max_entries.
TEST(StrayMap, MemoryIsBoundedAndKeepsSupportedSources) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-2.0, 2.0);
  StrayMapParams p = on();
  p.max_entries = 8;
  const Eigen::Vector3d source(-0.5, 1.0, 0.4);
  StrayMap map;
  for (int i = 0; i < 200; ++i) {
    const double u = i / 200.0;
    const Eigen::Vector3d eye = eyeAt(3 + 5 * u, 0.35 * std::sin(6.3 * u));
    map.add(noisyRay(eye, source, 1e-3, rng), p);
    const double x = any(rng);
    const double y = any(rng);
    const double z = any(rng);
    map.add(noisyRay(eye, Eigen::Vector3d(x, y, z) * 3.0, 1e-3, rng), p);
    EXPECT_LE(map.entries(), 8U);
  }
  const auto m = map.mapped(kLeds, p);
  ASSERT_GE(m.size(), 1U);
  EXPECT_LT((m[0].position_m - source).norm(), 0.02);
}

// add() says whether the map changed (the pipeline recomputes mapped() only then): a ray that
// joins or starts an entry does; one dropped (map off, no sigma, full of supported entries) not.
TEST(StrayMap, AddSaysWhetherAnEntryChanged) {
  std::mt19937 rng(8);
  StrayMapParams p = on();
  p.max_entries = 2;
  StrayMap map;
  const Eigen::Vector3d a(-0.5, 1.0, 0.4), b(-0.8, -1.2, 0.1), c(0.3, 2.0, 1.0);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d eye = eyeAt(3 + i, 0.1 * i);
    EXPECT_TRUE(map.add(noisyRay(eye, a, 1e-3, rng), p)) << i;
    EXPECT_TRUE(map.add(noisyRay(eye, b, 1e-3, rng), p)) << i;
  }
  ASSERT_EQ(map.entries(), 2U);
  const std::vector<StraySource> before = map.mapped(kLeds, p);
  // Full of entries of two rays or more: a ray that meets neither is dropped.
  EXPECT_FALSE(map.add(noisyRay(eyeAt(7, 0.3), c, 1e-3, rng), p));
  StrayRay no_sigma = noisyRay(eyeAt(7, 0.3), a, 1e-3, rng);
  no_sigma.sigma_rad = 0;
  EXPECT_FALSE(map.add(no_sigma, p));
  StrayMapParams off = p;
  off.max_entries = 0;
  EXPECT_FALSE(map.add(noisyRay(eyeAt(7, 0.3), a, 1e-3, rng), off));
  const std::vector<StraySource> after = map.mapped(kLeds, p);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t k = 0; k < after.size(); ++k) {
    EXPECT_EQ(after[k].position_m, before[k].position_m);
  }
}

// The gate: the prediction is the projection of the triangulated point, and its sigma grows with
// the pose's position sigma by the source's parallax against the LEDs (none at the LEDs' depth).
TEST(StrayMap, PredictionIsTheProjectionWithTheParallaxOfThePoseError) {
  const CameraModel cam = CameraModel::reference();
  const StrayMapParams p = on();
  StraySource s;
  s.position_m = {-1.0, 0.4, 0.2};  // 1 m behind the tripod
  s.cov_m2 = Eigen::Matrix3d::Identity() * 1e-6;
  s.sighting_sigma_rad = 1e-4;
  const Pose tc = lookingAtTripod(eyeAt(6.0, 0.1));
  const auto a = StrayMap::predict(s, tc, 0.0, cam, p);
  ASSERT_TRUE(a.has_value());
  const auto px = project(cam, tc.inverse() * s.position_m);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(a->image_px.x, px->x, 1e-9);
  EXPECT_NEAR(a->image_px.y, px->y, 1e-9);
  // 1 mm over ~7 m and 0.1 mrad: a few hundredths of a pixel at f = 345 px.
  EXPECT_LT(a->sigma_px, 0.1);
  const auto b = StrayMap::predict(s, tc, 0.05, cam, p);
  ASSERT_TRUE(b.has_value());
  const double z = (tc.inverse() * s.position_m).z();
  const double parallax = 345.0 * 0.05 * std::abs(1.0 / z - 1.0 / tc.translation.norm());
  EXPECT_NEAR(b->sigma_px, std::hypot(a->sigma_px, parallax), 1e-6);
  // Behind the camera: no prediction.
  StraySource behind = s;
  behind.position_m = eyeAt(8.0, 0.1);
  EXPECT_FALSE(StrayMap::predict(behind, tc, 0.0, cam, p).has_value());
}

TEST(StrayMap, ValidateNamesBadValues) {
  EXPECT_EQ(validate(StrayMapParams{}), "");
  StrayMapParams p;
  p.max_entries = -1;
  EXPECT_NE(validate(p).find("max_entries"), std::string::npos);
  p = {};
  p.min_rays = 2;
  EXPECT_NE(validate(p).find("min_rays"), std::string::npos);
  p = {};
  p.gate_sigmas = 0;
  EXPECT_NE(validate(p).find("gate_sigmas"), std::string::npos);
}

}  // namespace
}  // namespace irpos::vision
