#include "render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "camera_pose.hpp"
#include "draw.hpp"

namespace irpos::sim {

namespace {

// LED optics. An LED is a point source: peak = A / d^2 with a Gaussian profile whose sigma
// combines the optics blur and the emitter's own size (which dominates at close range). With
// these values the saturated core has a radius of ~8 px at 1 m, ~2 px at 10 m and ~1.3 px
// (peak ~440 DN) at 15 m.
constexpr double kOpticsSigmaPx = 1.2;      // lens blur, pixels
constexpr double kEmitterRadiusM = 0.0057;  // emitter size as a Gaussian sigma, metres
constexpr double kLedIntensity = 1.0e5;     // peak signal at 1 m on the LED axis, DN * m^2
// Glare halo: a wider, weaker Gaussian around every light; visible only at close range.
constexpr double kHaloFraction = 0.001;  // halo peak / core peak
constexpr double kHaloSigmaScale = 3.0;  // halo sigma = scale * core sigma + add
constexpr double kHaloSigmaAddPx = 2.0;
constexpr double kReflectionBlur = 1.4;   // floor reflections: sigma factor (rough floor)
constexpr double kLampEdgePx = 0.8;       // lamp disc edge softness, pixels
constexpr double kVisibleMarginPx = 4.0;  // LED visible only this far inside the image
constexpr double kMinGain = 0.05;         // LED seen from behind (cos law) below this
constexpr double kSaturationDn = 255.0;

std::array<Eigen::Vector3d, 3> ledsWorld(const SimConfig& c) {
  std::array<Eigen::Vector3d, 3> out;
  const auto leds = c.leds.imageOrder();
  for (std::size_t i = 0; i < 3; ++i) out[i] = c.world_from_tripod * leds[i];
  return out;
}

// Largest normalised radius (<= 3) up to which the radial distortion is increasing.
double monotonicRadius(const std::vector<double>& d) {
  auto k = [&](std::size_t i) { return i < d.size() ? d[i] : 0.0; };
  double last = 0;
  for (double r = 0.005; r <= 3.0; r += 0.005) {
    const double r2 = r * r;
    const double den = 1 + k(5) * r2 + k(6) * r2 * r2 + k(7) * r2 * r2 * r2;
    const double num = 1 + k(0) * r2 + k(1) * r2 * r2 + k(4) * r2 * r2 * r2;
    const double rd = den > 1e-6 ? r * num / den : -1.0;
    if (rd <= last) return 0.98 * (r - 0.005);
    last = rd;
  }
  return 3.0;
}

}  // namespace

Renderer::Renderer(const SimConfig& config)
    : config_(config),
      noise_(config.camera.width_px, config.camera.height_px, config.seed),
      max_radius_norm_(monotonicRadius(config.camera.distortion)) {}

double Renderer::ledSigmaPx(double range_m) const {
  const double emitter_px = kEmitterRadiusM * config_.camera.fx_px / std::max(range_m, 0.05);
  return std::sqrt(kOpticsSigmaPx * kOpticsSigmaPx + emitter_px * emitter_px);
}

double Renderer::ledPeakDn(double range_m) const {
  return kLedIntensity / std::max(range_m * range_m, 1e-4);
}

double Renderer::coreRadiusPx(double range_m, double gain) const {
  const double headroom = kSaturationDn - config_.background_dn;
  const double peak = gain * ledPeakDn(range_m);
  if (peak <= headroom) return 0.0;
  return ledSigmaPx(range_m) * std::sqrt(2.0 * std::log(peak / headroom));
}

std::optional<cv::Point2d> Renderer::projectWorld(const vision::Pose& camera_from_world,
                                                  const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d p = camera_from_world * p_world;
  if (p.z() <= 0.05) return std::nullopt;
  if (std::hypot(p.x() / p.z(), p.y() / p.z()) > max_radius_norm_) return std::nullopt;
  return vision::project(config_.camera, p);
}

ImageLights Renderer::imageLights(const vision::Pose& world_from_camera, const Scene& scene) const {
  ImageLights out;
  const vision::Pose camera_from_world = world_from_camera.inverse();
  const Eigen::Vector3d eye = world_from_camera.translation;
  const Eigen::Vector3d axis = config_.world_from_tripod.rotation * Eigen::Vector3d::UnitX();
  const auto leds = ledsWorld(config_);
  for (std::size_t i = 0; i < 3; ++i) {
    out.leds[i] = projectWorld(camera_from_world, leds[i]);
    out.led_range_m[i] = (eye - leds[i]).norm();
    // Lambertian emitter: half intensity at 60 deg off the LED axis (front, along tripod x).
    out.led_gain[i] = std::max(0.0, axis.dot((eye - leds[i]).normalized()));
  }
  for (const auto& w : scene.windows) {
    constexpr int kPerEdge = 12;  // distortion bends straight edges: sample them
    std::vector<cv::Point2d> outline;
    for (std::size_t e = 0; e < 4; ++e) {
      const Eigen::Vector3d& a = w.corners_m[e];
      const Eigen::Vector3d& b = w.corners_m[(e + 1) % 4];
      for (int s = 0; s < kPerEdge; ++s) {
        if (auto p = projectWorld(camera_from_world, a + (b - a) * (s / double{kPerEdge}))) {
          outline.push_back(*p);
        }
      }
    }
    out.windows.push_back(std::move(outline));
  }
  const double range = (eye - config_.world_from_tripod.translation).norm();
  for (const auto& l : scene.lamps) {
    if (auto p = projectWorld(camera_from_world, l.position_m)) {
      out.lamps.emplace_back(*p, std::max(l.min_radius_px, l.radius_factor * coreRadiusPx(range)));
    }
  }
  return out;
}

double Renderer::ledClearancePx(const ImageLights& lights) const {
  std::array<cv::Point2d, 3> px;
  std::array<double, 3> radius{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!lights.leds[i]) return -1.0;
    px[i] = *lights.leds[i];
    radius[i] = coreRadiusPx(lights.led_range_m[i], lights.led_gain[i]);
  }
  // The resection assumes B between A and C in the image (paper, Fig. 12).
  if (ledGapPx(px) <= 0) return -1.0;
  double clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t j = (i + 1) % 3;
    clearance = std::min(clearance, cv::norm(px[i] - px[j]) - radius[i] - radius[j]);
  }
  return clearance;
}

double Renderer::ledClearancePx(const vision::Pose& world_from_camera) const {
  return ledClearancePx(imageLights(world_from_camera, Scene{}));
}

GroundTruth Renderer::truth(const vision::Pose& world_from_camera, const Scene& scene) const {
  GroundTruth t;
  t.world_from_camera = world_from_camera;
  t.range_m = (world_from_camera.translation - config_.world_from_tripod.translation).norm();
  const ImageLights lights = imageLights(world_from_camera, scene);
  const double w = config_.camera.width_px, h = config_.camera.height_px;
  const double m = kVisibleMarginPx;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  bool all = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& p = lights.leds[i];
    t.led_pixels_px[i] = p ? *p : cv::Point2d(nan, nan);
    t.led_visible[i] = p && !scene.led_hidden[i] && lights.led_gain[i] > kMinGain && p->x >= m &&
                       p->y >= m && p->x <= w - 1 - m && p->y <= h - 1 - m;
    all = all && t.led_visible[i];
  }
  t.fix_expected = all;
  if (!all) return t;

  // The three blobs must be separable and clear of distractors, and not drowned by a flash.
  constexpr double kMinClearancePx = 3.0;
  if (ledClearancePx(lights) < kMinClearancePx) t.fix_expected = false;
  const double core = coreRadiusPx(t.range_m);
  const double sigma = ledSigmaPx(t.range_m);
  const double clear = core + 3.0 * sigma + 4.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const cv::Point2d& p = t.led_pixels_px[i];
    for (std::size_t k = 0; k < lights.windows.size(); ++k) {
      const auto& outline = lights.windows[k];
      if (outline.size() < 3) continue;
      std::vector<cv::Point2f> contour(outline.begin(), outline.end());
      const double edge = 4.0 * scene.windows[k].edge_px;
      if (cv::pointPolygonTest(contour, cv::Point2f(p), true) > -(clear + edge)) {
        t.fix_expected = false;
      }
    }
    for (const auto& [centre, radius] : lights.lamps) {
      if (cv::norm(p - centre) < radius + clear + 4.0 * kLampEdgePx) t.fix_expected = false;
    }
  }
  if (scene.flash_dn > 0) {
    const double r = core + 2.0;
    const double halo_sigma = kHaloSigmaScale * sigma + kHaloSigmaAddPx;
    const double peak = ledPeakDn(t.range_m);
    const double around = peak * std::exp(-r * r / (2 * sigma * sigma)) +
                          kHaloFraction * peak * std::exp(-r * r / (2 * halo_sigma * halo_sigma));
    if (config_.background_dn + scene.flash_dn + around >= kSaturationDn - 5.0) {
      t.fix_expected = false;
    }
  }
  return t;
}

void Renderer::addLed(cv::Mat& signal, std::vector<cv::Rect>& touched, const cv::Point2d& centre,
                      double range_m, double gain, double blur) const {
  const double sigma = ledSigmaPx(range_m) * blur;
  const double amp = gain * ledPeakDn(range_m);
  touched.push_back(addGaussian(signal, centre, amp, sigma));
  touched.push_back(
      addGaussian(signal, centre, kHaloFraction * amp, kHaloSigmaScale * sigma + kHaloSigmaAddPx));
}

cv::Mat Renderer::render(const vision::Pose& world_from_camera, const Scene& scene,
                         std::uint64_t index) const {
  const auto& cam = config_.camera;
  const double pedestal = config_.background_dn + scene.flash_dn;
  const double read = config_.read_noise_dn, gain = config_.shot_noise_gain;
  const cv::Mat noise = noise_.frame(index);

  // Plain pixels in one vectorised pass; lit pixels are recomposited below.
  cv::Mat out;
  noise.convertTo(out, CV_8U, std::sqrt(read * read + gain * pedestal), pedestal);

  cv::Mat signal = cv::Mat::zeros(cam.height_px, cam.width_px, CV_32F);
  std::vector<cv::Rect> touched;
  const ImageLights lights = imageLights(world_from_camera, scene);
  for (std::size_t k = 0; k < lights.windows.size(); ++k) {
    const auto& w = scene.windows[k];
    touched.push_back(addPolygon(signal, lights.windows[k], w.level_dn, w.edge_px));
  }
  for (std::size_t k = 0; k < lights.lamps.size(); ++k) {
    const auto& [centre, radius] = lights.lamps[k];
    touched.push_back(addDisc(signal, centre, radius, scene.lamps[k].peak_dn, kLampEdgePx));
  }
  const vision::Pose camera_from_world = world_from_camera.inverse();
  const auto leds = ledsWorld(config_);
  for (std::size_t i = 0; i < 3; ++i) {
    if (scene.led_hidden[i] || lights.led_gain[i] <= 0) continue;
    if (lights.leds[i]) {
      addLed(signal, touched, *lights.leds[i], lights.led_range_m[i], lights.led_gain[i], 1.0);
    }
    if (scene.floor_reflections) {
      Eigen::Vector3d mirror = leds[i];
      mirror.z() = 2.0 * scene.floor_z_m - mirror.z();
      if (auto p = projectWorld(camera_from_world, mirror)) {
        const double range = (world_from_camera.translation - mirror).norm();
        addLed(signal, touched, *p, range, scene.reflection_gain * lights.led_gain[i],
               kReflectionBlur);
      }
    }
  }
  // Overlapping rectangles are simply recomposited: the result depends only on signal and noise.
  for (const auto& r : touched) {
    if (!r.empty()) composite(signal, noise, r, pedestal, read, gain, out);
  }
  return out;
}

}  // namespace irpos::sim
