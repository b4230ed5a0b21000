// The frame renderer: noisy background, LED point sources blurred by the optics, distractors.
// Internal to irpos_sim; scenarios drive it, the public API is scenario.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "irpos/sim/scenario.hpp"
#include "noise.hpp"

namespace irpos::sim {

// A sunlit window: a planar quad in the world, drawn saturated with a soft edge.
struct Window {
  std::array<Eigen::Vector3d, 4> corners_m;  // world frame, in order around the quad
  double level_dn = 400;                     // brightness inside, DN (> 255: saturated)
  double edge_px = 1.5;                      // edge softness, Gaussian sigma, pixels
};

// A lamp (or any other round light that is not an LED): a soft-edged disc. Its image radius is
// tied to the LED core radius of the frame, so it stays "clearly different" at every range.
struct Lamp {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // centre, world frame
  double radius_factor = 3.0;  // disc radius / LED core radius at the current tripod range
  double min_radius_px = 0.7;  // lower bound of the disc radius, pixels
  double peak_dn = 320;        // brightness inside the disc, DN (> 255: saturated)
};

// Everything in a frame besides the plain LEDs.
struct Scene {
  std::vector<Window> windows;       // sunlit windows
  std::vector<Lamp> lamps;           // lamps
  bool floor_reflections = false;    // draw the LEDs' mirror images in the floor
  double floor_z_m = -1.2;           // floor plane height, world z (metres)
  double reflection_gain = 0.3;      // reflection brightness / LED brightness
  double flash_dn = 0;               // camera flash: added to every pixel this frame, DN
  std::array<bool, 3> led_hidden{};  // LED A, B, C occluded (not drawn, not visible)
};

// Lights of a frame as seen in the image (shared by truth() and render()).
struct ImageLights {
  std::array<std::optional<cv::Point2d>, 3> leds;     // projected LED centres (nullopt: not imaged)
  std::array<double, 3> led_range_m{};                // distance camera - LED, metres
  std::array<double, 3> led_gain{};                   // emission-angle factor (cos law), 0..1
  std::vector<std::vector<cv::Point2d>> windows;      // window outlines, pixels
  std::vector<std::pair<cv::Point2d, double>> lamps;  // lamp centre and disc radius, pixels
};

class Renderer {
 public:
  explicit Renderer(const SimConfig& config);

  const SimConfig& config() const { return config_; }

  // Ground truth of the LEDs for a camera pose. group_distance_m is left 0 (scenario's job).
  GroundTruth truth(const vision::Pose& world_from_camera, const Scene& scene) const;
  // Renders the frame; `index` selects the noise pattern (same index, same bits).
  cv::Mat render(const vision::Pose& world_from_camera, const Scene& scene,
                 std::uint64_t index) const;

  // Pixel of a world point, nullopt if behind the camera or outside the region where the lens
  // model is monotonic (far outside the image, where the distortion polynomial folds back).
  std::optional<cv::Point2d> projectWorld(const vision::Pose& camera_from_world,
                                          const Eigen::Vector3d& p_world) const;
  ImageLights imageLights(const vision::Pose& world_from_camera, const Scene& scene) const;

  // Effective blur sigma of an LED at range_m (optics + emitter size), pixels.
  double ledSigmaPx(double range_m) const;
  // Peak LED signal above background at range_m on the LED axis, DN (unclipped).
  double ledPeakDn(double range_m) const;
  // Radius of the saturated core of an LED at range_m, pixels (0: not saturated); `gain` is the
  // emission-angle factor (1 on the LED axis).
  double coreRadiusPx(double range_m, double gain = 1.0) const;
  // Smallest gap between the saturated cores of two LEDs in the image, pixels; negative when
  // cores touch or when B is not between A and C, or when an LED does not project.
  double ledClearancePx(const vision::Pose& world_from_camera) const;

 private:
  double ledClearancePx(const ImageLights& lights) const;
  void addLed(cv::Mat& signal, std::vector<cv::Rect>& touched, const cv::Point2d& centre,
              double range_m, double gain, double blur) const;

  SimConfig config_;
  NoiseBank noise_;
  double max_radius_norm_ = 3.0;  // lens model valid (monotonic) up to this normalised radius
};

}  // namespace irpos::sim
