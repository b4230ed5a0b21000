// figure_eight, roll, occlusion and calibration_flight: smooth closed-form trajectories.
#include <cmath>
#include <numbers>

#include "camera_pose.hpp"
#include "scenarios.hpp"

namespace irpos::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMarginPx = 30.0;  // LEDs kept this far inside the image

// Viewpoint at `range_m` from the tripod origin, azimuth `az_rad`, height `h_m`.
Eigen::Vector3d polarEye(double range_m, double az_rad, double h_m) {
  const double ground = std::sqrt(range_m * range_m - h_m * h_m);
  return {ground * std::cos(az_rad), ground * std::sin(az_rad), h_m};
}

}  // namespace

Eigen::Vector3d FigureEight::position(double t_s) const {
  const double th = kTwoPi * t_s / period_s;
  return {centre_x_m + half_length_m * std::sin(th), centre_y_m + half_width_m * std::sin(2 * th),
          height_m + height_wobble_m * std::sin(th + 0.7)};
}

Eigen::Vector3d FigureEight::velocity(double t_s) const {
  const double w = kTwoPi / period_s;
  const double th = w * t_s;
  return {w * half_length_m * std::cos(th), 2 * w * half_width_m * std::cos(2 * th),
          w * height_wobble_m * std::cos(th + 0.7)};
}

FigureEight figureEight() {
  FigureEight f;
  // Arc length of one lap (Simpson on the unit-period curve), then the period for the speed.
  f.period_s = 1.0;
  constexpr int kSteps = 4000;
  double length = 0;
  for (int i = 0; i <= kSteps; ++i) {
    const double w = (i == 0 || i == kSteps) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    length += w * f.velocity(static_cast<double>(i) / kSteps).norm();
  }
  length /= 3.0 * kSteps;
  f.period_s = length / f.speed_mps;
  return f;
}

std::vector<FrameSpec> buildFigureEight(const Renderer& renderer) {
  const double fps = renderer.config().fps;
  const FigureEight path = figureEight();
  const auto n = static_cast<std::size_t>(std::lround(60.0 * fps));  // 60 s
  std::vector<FrameSpec> frames(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fps;
    // Gentle attitude wobble of a MAV holding its camera on the LEDs.
    Attitude att;
    att.roll_rad = 3.0 * kDeg * std::sin(kTwoPi * 0.37 * t);
    att.pitch_rad = 2.0 * kDeg * std::sin(kTwoPi * 0.23 * t + 1.0);
    att.yaw_rad = 3.0 * kDeg * std::sin(kTwoPi * 0.31 * t + 2.0);
    frames[i].world_from_camera = aimAtLeds(renderer, path.position(t), att, kMarginPx);
  }
  return frames;
}

std::vector<FrameSpec> buildRoll(const Renderer& renderer) {
  constexpr std::size_t kFrames = 600;
  std::vector<FrameSpec> frames(kFrames);
  for (std::size_t i = 0; i < kFrames; ++i) {
    const double u = static_cast<double>(i) / kFrames;      // 0..1 over the scenario
    const double range = 5.0 - 3.0 * std::cos(kTwoPi * u);  // 2 m -> 8 m -> 2 m
    const Eigen::Vector3d eye =
        polarEye(range, 12.0 * kDeg * std::sin(kTwoPi * u + 0.5), 0.25 * std::sin(3 * kTwoPi * u));
    Attitude att;
    att.roll_rad = 80.0 * kDeg * std::sin(3 * kTwoPi * u);  // three sweeps -80..+80 deg
    att.pitch_rad = 1.5 * kDeg * std::sin(7 * kTwoPi * u);
    att.yaw_rad = 1.5 * kDeg * std::cos(5 * kTwoPi * u);
    frames[i].world_from_camera = aimAtLeds(renderer, eye, att, kMarginPx);
  }
  return frames;
}

std::vector<FrameSpec> buildCalibrationFlight(const Renderer& renderer) {
  const double fps = renderer.config().fps;
  const auto n = static_cast<std::size_t>(std::lround(60.0 * fps));  // 60 s
  constexpr double kNearM = 1.2, kFarM = 14.0;
  std::vector<FrameSpec> frames(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n);  // 0..1 over the flight
    // Twice from the near end to the far end and back, evenly in log range; sideways sweeps to
    // 80 % of the widest view the LEDs allow at that range, up and down within the height bound.
    const double s = 0.5 - 0.5 * std::cos(2 * kTwoPi * u);
    const double range = kNearM * std::pow(kFarM / kNearM, s);
    const double h = 0.8 * maxHeight(range) * std::sin(5 * kTwoPi * u);
    const double az = 0.8 * maxAzimuth(renderer, range, std::abs(h)) * std::sin(7 * kTwoPi * u);
    Attitude att;
    att.roll_rad = 3.0 * kDeg * std::sin(kTwoPi * 11 * u);
    att.pitch_rad = 2.0 * kDeg * std::sin(kTwoPi * 13 * u + 1.0);
    frames[i].world_from_camera = aimAtLeds(renderer, polarEye(range, az, h), att, kMarginPx);
  }
  return frames;
}

Scene occlusionScene(const SimConfig& cfg) {
  Scene s;
  s.floor_z_m = floorZWorld(cfg);
  // One big saturated lamp near the tripod in the image: with one LED hidden there are still
  // three bright blobs, and only the radius tells the lamp apart.
  s.lamps.push_back({cfg.world_from_tripod * Eigen::Vector3d(-1, -1.3, 0.6), 3.0, 0.7, 320});
  return s;
}

std::vector<FrameSpec> buildOcclusion(const Renderer& renderer) {
  constexpr std::size_t kFrames = 3 * kOcclusionCycle;
  std::vector<FrameSpec> frames(kFrames);
  for (std::size_t i = 0; i < kFrames; ++i) {
    const double u = static_cast<double>(i) / kFrames;
    const double range = 4.5 - 1.5 * std::cos(kTwoPi * u);  // 3 m -> 6 m -> 3 m
    const Eigen::Vector3d eye =
        polarEye(range, 20.0 * kDeg * std::sin(kTwoPi * u), 0.3 * std::sin(2 * kTwoPi * u));
    Attitude att;
    att.roll_rad = 2.0 * kDeg * std::sin(3 * kTwoPi * u);
    att.pitch_rad = 1.5 * kDeg * std::sin(5 * kTwoPi * u);
    att.yaw_rad = 3.0 * kDeg * std::sin(4 * kTwoPi * u);
    frames[i].world_from_camera = aimAtLeds(renderer, eye, att, kMarginPx);
    // LED A, then B, then C is hidden for the middle third of its cycle.
    const std::size_t phase = i % kOcclusionCycle;
    if (phase >= kOcclusionHidden && phase < 2 * kOcclusionHidden) {
      frames[i].led_hidden[i / kOcclusionCycle] = true;
    }
  }
  return frames;
}

}  // namespace irpos::sim
