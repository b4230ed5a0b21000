// The camera realism of the renderer: PSF skirt, astigmatism, blooming, hot pixels and
// fixed-pattern noise, motion blur, and the separability rule of the ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "camera_pose.hpp"
#include "draw.hpp"
#include "psf.hpp"
#include "render.hpp"

namespace irpos::sim {
namespace {

// A configuration without noise or sensor defects, to look at the optics alone.
SimConfig noiseless() {
  SimConfig cfg;
  cfg.read_noise_dn = cfg.shot_noise_gain = 0;
  cfg.sensor.hot_pixel_fraction = 0;
  cfg.sensor.column_offset_dn = cfg.sensor.dsnu_dn = cfg.sensor.prnu = 0;
  return cfg;
}

vision::Pose frontPose(const SimConfig& cfg, double range_m, double az_rad = 0.1) {
  const Eigen::Vector3d eye(range_m * std::cos(az_rad), range_m * std::sin(az_rad), 0.2);
  return lookAt(eye, ledCentroidWorld(cfg));
}

// Second moments of the signal above `floor` in a window: major/minor sigma and major axis angle.
struct Moments {
  double major = 0, minor = 0, angle_rad = 0;
  cv::Point2d centre;
};
Moments moments(const cv::Mat& img, const cv::Rect& win, double floor) {
  double s = 0, sx = 0, sy = 0;
  for (int y = win.y; y < win.y + win.height; ++y) {
    for (int x = win.x; x < win.x + win.width; ++x) {
      double v = 0;
      if (img.type() == CV_32F) v = static_cast<double>(img.at<float>(y, x));
      if (img.type() == CV_8U) v = img.at<std::uint8_t>(y, x);
      if (v < floor) continue;
      s += v, sx += v * x, sy += v * y;
    }
  }
  const cv::Point2d c(sx / s, sy / s);
  double xx = 0, yy = 0, xy = 0;
  for (int y = win.y; y < win.y + win.height; ++y) {
    for (int x = win.x; x < win.x + win.width; ++x) {
      double v = 0;
      if (img.type() == CV_32F) v = static_cast<double>(img.at<float>(y, x));
      if (img.type() == CV_8U) v = img.at<std::uint8_t>(y, x);
      if (v < floor) continue;
      xx += v * (x - c.x) * (x - c.x), yy += v * (y - c.y) * (y - c.y),
          xy += v * (x - c.x) * (y - c.y);
    }
  }
  xx /= s, yy /= s, xy /= s;
  const double tr = 0.5 * (xx + yy), det = std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
  return {std::sqrt(tr + det), std::sqrt(std::max(tr - det, 0.0)),
          0.5 * std::atan2(2 * xy, xx - yy), c};
}

// Angle between two undirected axes, radians in [0, pi/2].
double axisAngle(double a, double b) {
  double d = std::fmod(std::abs(a - b), std::numbers::pi);
  return std::min(d, std::numbers::pi - d);
}

TEST(Optics, AstigmatismElongatesRadiallyTowardsTheCorners) {
  const SimConfig cfg;
  const Psf psf(cfg.camera, cfg.optics);
  const cv::Point2d pp(cfg.camera.cx_px, cfg.camera.cy_px);
  double last_ratio = 0;
  for (const double f : {0.0, 0.5, 0.9}) {  // fraction of the way to the bottom-right corner
    const cv::Point2d c = pp + f * (cv::Point2d(740.3, 470.6) - pp);
    cv::Mat signal = cv::Mat::zeros(480, 752, CV_32F);
    std::vector<cv::Rect> touched;
    psf.add(signal, touched, Spot{c, {}, 200.0, 1.3});
    // The core only: well above the skirt and the halo.
    const Moments m = moments(
        signal,
        cv::Rect(cv::Point(c) - cv::Point(12, 12), cv::Size(25, 25)) & cv::Rect(0, 0, 752, 480),
        40.0);
    // Symmetric: the light's centre does not move (all of it, in a wide window).
    const Moments all = moments(
        signal,
        cv::Rect(cv::Point(c) - cv::Point(30, 30), cv::Size(61, 61)) & cv::Rect(0, 0, 752, 480),
        0.0);
    if (f < 0.9) {  // (at 0.9 the corner clips the window)
      EXPECT_NEAR(all.centre.x, c.x, 0.02) << f;
      EXPECT_NEAR(all.centre.y, c.y, 0.02) << f;
    }
    const double ratio = m.major / m.minor;
    EXPECT_GT(ratio, last_ratio) << f;
    last_ratio = ratio;
    if (f == 0.0) {
      EXPECT_LT(ratio, 1.02);
    }
    if (f == 0.9) {
      EXPECT_GT(ratio, 1.3);
      const double radial = std::atan2(c.y - pp.y, c.x - pp.x);
      EXPECT_LT(axisAngle(m.angle_rad, radial), 5.0 * std::numbers::pi / 180)
          << "major axis radial";
    }
  }
}

TEST(Optics, SkirtIsAPowerLawFarOut) {
  const SimConfig cfg;
  const Psf psf(cfg.camera, cfg.optics);
  const Spot s{{376, 240}, {}, 1.0e4, 1.3};
  // Far from the core, the skirt (r^-3) dominates the Gaussians: doubling r divides by ~8.
  const double v20 = psf.value(s, {396, 240}), v40 = psf.value(s, {416, 240});
  EXPECT_GT(v20, 0.2);
  EXPECT_NEAR(v20 / v40, 8.0, 1.5);
}

TEST(Optics, BloomingStreaksAlongColumnsGrowWithBrightness) {
  // Vertical minus horizontal extent of the saturated blob of LED A, at 1, 2 and 4 m.
  const auto streak = [](double range, double bloom) {
    SimConfig cfg = noiseless();
    cfg.sensor.bloom_fraction = bloom;
    const Renderer r(cfg);
    const vision::Pose pose = frontPose(cfg, range, 0.0);
    const cv::Point a = r.truth(pose, {}).led_pixels_px[0];
    const cv::Mat img = r.render(pose, {}, 0);
    int up = 0, down = 0, left = 0, right = 0;
    while (img.at<std::uint8_t>(a.y - up - 1, a.x) == 255) ++up;
    while (img.at<std::uint8_t>(a.y + down + 1, a.x) == 255) ++down;
    while (img.at<std::uint8_t>(a.y, a.x - left - 1) == 255) ++left;
    while (img.at<std::uint8_t>(a.y, a.x + right + 1) == 255) ++right;
    return (up + down) - (left + right);
  };
  const int at1 = streak(1.0, 0.01), at2 = streak(2.0, 0.01), at4 = streak(4.0, 0.01);
  EXPECT_GT(at1, at2);
  EXPECT_GE(at2, at4);
  EXPECT_GE(at1, 8);                       // a clear streak up close
  EXPECT_LE(std::abs(streak(1.0, 0)), 1);  // no blooming: round
}

TEST(Optics, HotPixelsAndColumnOffsetsAreFixedAcrossFrames) {
  SimConfig cfg;
  const Renderer r(cfg);
  const auto& hot = r.noise().hotPixels();
  const double expected = cfg.sensor.hot_pixel_fraction * 752 * 480;
  EXPECT_GT(static_cast<double>(hot.size()), 0.9 * expected);
  EXPECT_LT(static_cast<double>(hot.size()), 1.3 * expected);  // clusters add a few
  // Looking away from the tripod: only noise and the fixed pattern.
  const vision::Pose away = lookAt({3, 0, 0}, {3, 5, 0});
  const cv::Mat f1 = r.render(away, {}, 1), f2 = r.render(away, {}, 2);
  int saturated = 0, bright_both = 0;
  for (const auto& p : hot) {
    saturated += f1.at<std::uint8_t>(p) == 255 && f2.at<std::uint8_t>(p) == 255;
    bright_both += f1.at<std::uint8_t>(p) > 12 + 8 && f2.at<std::uint8_t>(p) > 12 + 8;
  }
  EXPECT_GT(saturated, static_cast<int>(0.2 * expected));
  EXPECT_GT(bright_both, static_cast<int>(0.9 * static_cast<double>(hot.size())));
  // Column means: a fixed offset per column, the same in both frames.
  cv::Mat c1, c2;
  cv::reduce(f1, c1, 0, cv::REDUCE_AVG, CV_64F);
  cv::reduce(f2, c2, 0, cv::REDUCE_AVG, CV_64F);
  cv::Scalar m1, s1, m2, s2;
  cv::meanStdDev(c1, m1, s1);
  cv::meanStdDev(c2, m2, s2);
  EXPECT_GT(s1[0], 0.5);
  const double corr = (c1 - m1[0]).dot(c2 - m2[0]) / (752.0 * s1[0] * s2[0]);
  EXPECT_GT(corr, 0.8);
  // Switched off: no hot pixels, no column pattern.
  cfg.sensor.hot_pixel_fraction = 0;
  cfg.sensor.column_offset_dn = 0;
  const cv::Mat clean = Renderer(cfg).render(away, {}, 1);
  EXPECT_EQ(cv::countNonZero(clean == 255), 0);
}

TEST(Optics, MotionBlurSmearsAlongTheImageMotion) {
  const SimConfig cfg = noiseless();
  const Renderer r(cfg);
  const vision::Pose mid = frontPose(cfg, 6.0, 0.0);
  // Sideways motion of the camera: the LEDs move horizontally in the image.
  Exposure e{mid, mid};
  e.start.translation += Eigen::Vector3d(0, 0.05, 0);
  e.end.translation -= Eigen::Vector3d(0, 0.05, 0);
  const cv::Point2d a = r.truth(mid, {}).led_pixels_px[0];
  const cv::Rect win(cv::Point(a) - cv::Point(15, 10), cv::Size(31, 21));
  const Moments still = moments(r.render(mid, {}, 0), win, 60);
  const Moments blurred = moments(r.render(mid, {}, 0, e), win, 60);
  EXPECT_LT(still.major / still.minor, 1.1);
  EXPECT_GT(blurred.major / blurred.minor, 1.5);
  EXPECT_LT(axisAngle(blurred.angle_rad, 0.0), 5.0 * std::numbers::pi / 180);
  EXPECT_NEAR(blurred.centre.x, a.x, 0.1);  // centred on the mid-exposure position
  EXPECT_NEAR(blurred.centre.y, a.y, 0.1);
}

// The rule agrees with the renderer: where it says "separable", the noise-free frame thresholded
// at half the LED contrast has the two spots in different 8-connected components.
TEST(Optics, SeparabilityRuleMatchesTheRenderedThreshold) {
  const SimConfig cfg = noiseless();
  const Renderer r(cfg);
  int separable = 0, merged = 0;
  for (const double range : {6.0, 10.0, 15.0}) {
    for (double gap = 1.0; gap <= 12.0; gap += 0.5) {
      ImageLights lights;
      lights.spots.resize(2);
      const double sigma = r.ledSigmaPx(range), amp = r.ledPeakDn(range);
      lights.spots[0] = Spot{{300.3, 240.2}, {}, amp, sigma};
      lights.spots[1] = Spot{{300.3 + gap, 240.2}, {}, amp, sigma};
      const bool rule = r.separable(lights, 0, 1);
      cv::Mat signal = cv::Mat::zeros(480, 752, CV_32F);
      std::vector<cv::Rect> touched;
      for (const auto& s : lights.spots) r.psf().add(signal, touched, *s);
      cv::Mat img;
      signal.convertTo(img, CV_8U, 1.0, cfg.background_dn);
      const double threshold = cfg.background_dn + 0.5 * (255 - cfg.background_dn);
      cv::Mat labels;
      cv::connectedComponents(img >= threshold, labels, 8);
      const int la = labels.at<int>(cv::Point(lights.spots[0]->centre + cv::Point2d(0.5, 0.5)));
      const int lb = labels.at<int>(cv::Point(lights.spots[1]->centre + cv::Point2d(0.5, 0.5)));
      ASSERT_GT(la, 0);
      ASSERT_GT(lb, 0);
      if (rule) {
        EXPECT_NE(la, lb) << "range " << range << " gap " << gap;
        ++separable;
      } else {
        ++merged;
      }
      if (gap >= 11.0) {
        EXPECT_TRUE(rule) << range;
      }
      if (gap <= 2.0) {
        EXPECT_FALSE(rule) << range;
      }
    }
  }
  EXPECT_GT(separable, 20);
  EXPECT_GT(merged, 10);
}

}  // namespace
}  // namespace irpos::sim
