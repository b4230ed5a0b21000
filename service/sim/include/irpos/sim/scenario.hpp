// The reference simulator: renders 8-bit mono frames of the LED tripod through a camera model
// (lens distortion included) with ground truth for every frame. Deterministic for a seed: frame i
// of a scenario is the same image whenever and in whatever order it is asked for.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/geometry.hpp"

namespace irpos::sim {

struct SimConfig {
  vision::CameraModel camera = vision::CameraModel::reference();  // rendering camera
  vision::LedLayout leds;                                         // LED positions, tripod frame
  vision::Pose world_from_tripod;  // tripod pose in the world frame (identity: world = tripod)
  std::uint64_t seed = 1;          // noise and pose sampling seed
  double fps = 60.0;               // frame rate of the timestamps, frames per second
  double background_dn = 12.0;     // mean background level, digital numbers (0..255)
  double read_noise_dn = 2.0;      // Gaussian read noise, standard deviation in DN
  double shot_noise_gain = 0.05;   // shot noise variance per DN of signal (DN)
};

// Ground truth for one rendered frame.
struct GroundTruth {
  vision::Pose world_from_camera;              // true camera pose (optical frame), world frame
  std::array<cv::Point2d, 3> led_pixels_px{};  // true (distorted) image positions of A, B, C
  std::array<bool, 3> led_visible{};           // LED rendered (inside the image and not occluded)
  double range_m = 0;                          // distance camera centre - tripod origin
  // Scenario group the frame belongs to, e.g. the nominal distance of distance_sweep (metres);
  // 0 where the scenario has no groups.
  double group_distance_m = 0;
  // True when the frame should give a valid fix: all three LEDs visible and not disturbed by a
  // frame-wide event such as a camera flash that saturates the LEDs' surroundings.
  bool fix_expected = true;
  // The pose continues from the previous frame (a trajectory at fps). False for the independent
  // snapshots of distance_sweep and distractors: there a consumer must not track or check speed
  // across frames (it resets its state).
  bool continues_previous = true;
};

struct SimFrame {
  cv::Mat image;               // CV_8UC1, camera.width_px x camera.height_px
  std::uint64_t sequence = 0;  // frame index in the scenario
  std::int64_t stamp_ns = 0;   // capture time since scenario start, nanoseconds (sequence / fps)
  GroundTruth truth;
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual const std::string& name() const = 0;
  virtual std::size_t frameCount() const = 0;
  // Renders frame `index` (0 <= index < frameCount()); throws std::out_of_range otherwise.
  virtual SimFrame frame(std::size_t index) const = 0;
  // Ground truth only, without rendering (cheap).
  virtual GroundTruth truth(std::size_t index) const = 0;
};

// Known names: distance_sweep, figure_eight, distractors, roll, occlusion.
std::vector<std::string> scenarioNames();
// Throws std::invalid_argument naming the unknown scenario and listing the known ones.
std::unique_ptr<Scenario> makeScenario(const std::string& name, const SimConfig& config = {});

}  // namespace irpos::sim
