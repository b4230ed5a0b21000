#include "render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "camera_pose.hpp"
#include "irpos/sim/scenario.hpp"
#include "scenarios.hpp"

namespace irpos::sim {
namespace {

// Camera at `range_m` in front of the tripod, slightly above, looking at the LEDs.
vision::Pose frontPose(const SimConfig& cfg, double range_m, double az_rad = 0.1) {
  const Eigen::Vector3d eye(range_m * std::cos(az_rad), range_m * std::sin(az_rad), 0.2);
  return lookAt(eye, ledCentroidWorld(cfg));
}

// Centroid of the pixels >= threshold within `radius` of `near`, weighted by value - zero_dn.
cv::Point2d centroid(const cv::Mat& img, const cv::Point2d& near, double radius, int threshold,
                     double zero_dn) {
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const int v = img.at<std::uint8_t>(y, x);
      if (v < threshold || std::hypot(x - near.x, y - near.y) > radius) continue;
      const double w = v - zero_dn;
      sx += w * x, sy += w * y, sw += w;
    }
  }
  return {sx / sw, sy / sw};
}

int saturatedNear(const cv::Mat& img, const cv::Point2d& p, double radius) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      n += img.at<std::uint8_t>(y, x) == 255 && std::hypot(x - p.x, y - p.y) <= radius;
    }
  }
  return n;
}

TEST(Render, SameBitsTwiceDifferentSeedsDiffer) {
  SimConfig cfg;
  const Renderer a(cfg), b(cfg);
  const vision::Pose pose = frontPose(cfg, 4.0);
  const cv::Mat f1 = a.render(pose, {}, 7), f2 = b.render(pose, {}, 7);
  EXPECT_EQ(cv::countNonZero(f1 != f2), 0);
  EXPECT_GT(cv::countNonZero(f1 != a.render(pose, {}, 8)), 10000);  // other noise pattern
  cfg.seed = 2;
  EXPECT_GT(cv::countNonZero(f1 != Renderer(cfg).render(pose, {}, 7)), 10000);
}

TEST(Render, ScenarioFramesIndependentOfOrder) {
  const auto s1 = makeScenario("distractors");
  const auto s2 = makeScenario("distractors");
  const cv::Mat late = s1->frame(321).image;
  s2->frame(3);
  EXPECT_EQ(cv::countNonZero(late != s2->frame(321).image), 0);
  EXPECT_EQ(late.type(), CV_8UC1);
  EXPECT_EQ(late.cols, 752);
  EXPECT_EQ(late.rows, 480);
}

// The blob is the pixels above a threshold well clear of the noise; weighting by the excess over
// that threshold makes the centroid continuous in the sub-pixel position (no boundary jumps).
TEST(Render, LedCentroidAtProjectedPixel) {
  constexpr int kThreshold = 30;
  for (const bool noisy : {false, true}) {
    SimConfig cfg;
    if (!noisy) cfg.read_noise_dn = cfg.shot_noise_gain = 0;
    const Renderer r(cfg);
    for (const double range : {2.0, 6.0, 10.0}) {
      for (int k = 0; k < 4; ++k) {  // a few sub-pixel positions
        const vision::Pose pose = frontPose(cfg, range, 0.1 + 0.013 * k);
        const GroundTruth t = r.truth(pose, {});
        const cv::Mat img = r.render(pose, {}, static_cast<std::uint64_t>(k));
        const double reach = 2.0 * r.coreRadiusPx(range) + 4.0;
        for (std::size_t i = 0; i < 3; ++i) {
          ASSERT_TRUE(t.led_visible[i]);
          const cv::Point2d c = centroid(img, t.led_pixels_px[i], reach, kThreshold, kThreshold);
          EXPECT_NEAR(c.x, t.led_pixels_px[i].x, 0.05) << "range " << range << " LED " << i;
          EXPECT_NEAR(c.y, t.led_pixels_px[i].y, 0.05) << "range " << range << " LED " << i;
        }
      }
    }
  }
}

TEST(Render, CoreShrinksWithRange) {
  SimConfig cfg;
  const Renderer r(cfg);
  int last = 1 << 30;
  for (const double range : {1.0, 2.0, 4.0, 6.0, 10.0, 15.0}) {
    const vision::Pose pose = frontPose(cfg, range, 0.0);
    const GroundTruth t = r.truth(pose, {});
    const cv::Mat img = r.render(pose, {}, 3);
    // LED A: B is 0.5 m nearer the camera and much bigger up close.
    const cv::Point2d a = t.led_pixels_px[0];
    const int n = saturatedNear(img, a, std::min(25.0, 0.45 * cv::norm(a - t.led_pixels_px[1])));
    EXPECT_LT(n, last) << "range " << range;
    last = n;
    const double radius = std::sqrt(n / std::numbers::pi);
    if (range == 1.0) {
      EXPECT_GE(radius, 6.0);
      EXPECT_LE(radius, 10.0);
    }
    if (range == 10.0) {
      EXPECT_GE(radius, 1.4);
      EXPECT_LE(radius, 2.6);
    }
    if (range == 15.0) {
      EXPECT_GE(n, 2);  // a few saturated pixels, far above the noise
      EXPECT_GT(r.ledPeakDn(range), 180.0);
    }
  }
}

TEST(Render, DistractorsAndFlash) {
  const auto s = makeScenario("distractors");
  const auto& table = dynamic_cast<const TableScenario&>(*s);
  const std::size_t flash = kFlashEvery / 2;
  const SimFrame plain = s->frame(flash + 1), lit = s->frame(flash);
  EXPECT_GT(cv::mean(lit.image)[0], cv::mean(plain.image)[0] + 100.0);
  // Window and lamps: far more saturated pixels than three LED cores.
  int leds = 0;
  for (const auto& p : plain.truth.led_pixels_px) leds += saturatedNear(plain.image, p, 15);
  EXPECT_GT(cv::countNonZero(plain.image == 255), leds + 200);
  EXPECT_TRUE(plain.truth.fix_expected);
  // Floor reflection of LED B: brighter than the background at its mirror position.
  Eigen::Vector3d mirror = table.renderer().config().leds.front_m;
  mirror.z() = 2.0 * table.scene().floor_z_m - mirror.z();
  int checked = 0;
  for (std::size_t i = 0; i < s->frameCount() && checked < 5; i += 7) {
    const GroundTruth t = s->truth(i);
    const auto p = table.renderer().projectWorld(t.world_from_camera.inverse(), mirror);
    if (!p || p->x < 5 || p->y < 5 || p->x > 746 || p->y > 474) continue;
    ++checked;
    EXPECT_GT(s->frame(i).image.at<std::uint8_t>(cv::Point(cvRound(p->x), cvRound(p->y))), 80)
        << "frame " << i;
  }
  EXPECT_EQ(checked, 5);
}

TEST(Render, HiddenLedNotDrawn) {
  SimConfig cfg;
  const Renderer r(cfg);
  const vision::Pose pose = frontPose(cfg, 4.0);
  Scene hide;
  hide.led_hidden[2] = true;
  const GroundTruth t = r.truth(pose, hide);
  EXPECT_FALSE(t.led_visible[2]);
  EXPECT_FALSE(t.fix_expected);
  const cv::Mat img = r.render(pose, hide, 0);
  EXPECT_EQ(saturatedNear(img, t.led_pixels_px[2], 10), 0);
  EXPECT_GT(saturatedNear(img, t.led_pixels_px[0], 10), 0);
}

}  // namespace
}  // namespace irpos::sim
