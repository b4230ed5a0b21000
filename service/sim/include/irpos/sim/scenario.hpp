// The reference simulator: renders 8-bit mono frames of the LED tripod through a camera model
// (lens distortion included) with ground truth for every frame. Deterministic for a seed: frame i
// of a scenario is the same image whenever and in whatever order it is asked for.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/geometry.hpp"
#include "irpos/vision/site.hpp"

namespace irpos::sim {

// The lens: what a real lab camera adds to the ideal blurred point (all on by default; set a
// fraction or factor to 0 to switch that effect off).
struct OpticsConfig {
  // Wide PSF skirt: a Moffat profile peak * (1 + r^2 / alpha^2)^-1.5 (power-law tail ~ r^-3, as
  // scattering in real lenses), peak = skirt_fraction * core peak. 0.004 puts ~1.5 % of an LED's
  // light in the skirt.
  double skirt_fraction = 0.004;  // skirt peak / core peak
  double skirt_alpha_px = 3.0;    // Moffat width alpha, pixels
  // Veiling glare: a very wide, weak Gaussian around every point light (visible up close).
  double glare_fraction = 1.5e-4;  // glare peak / core peak
  double glare_sigma_px = 18.0;    // glare sigma, pixels
  // Astigmatism: towards the image corners the spot becomes an ellipse oriented along the radius
  // from the principal point. Sigma along the radius grows by radial * rho^2, across it by
  // tangential * rho^2, rho = distance from the principal point / half the image diagonal (1 in
  // the corners).
  double astigmatism_radial = 0.8;      // radial sigma growth at rho = 1 (0.8: 1.8 x)
  double astigmatism_tangential = 0.2;  // tangential sigma growth at rho = 1
};

// The sensor: blooming and fixed-pattern defects (fixed for a seed: the same in every frame).
struct SensorConfig {
  // Blooming: charge above the full well of a pixel spills along its column (CCD-like, or CMOS
  // with weak anti-blooming); bloom_fraction of the excess is not drained and fills the pixels
  // above and below the saturated run to full well, half each way. 0.01: a ~1 px streak at 2 m,
  // ~7 px each way at 1 m.
  double full_well_dn = 400.0;   // charge a pixel holds, DN (> 255: the ADC saturates first)
  double bloom_fraction = 0.01;  // fraction of the excess charge that spills, 0..1
  // Hot pixels at fixed random positions, a few as 2-pixel clusters; some saturate.
  double hot_pixel_fraction = 2e-4;     // fraction of all pixels that are hot
  double hot_saturated_fraction = 0.3;  // of those, the fraction that reads 255
  double hot_min_dn = 15.0;             // dark signal of the others, DN above background: min
  double hot_max_dn = 150.0;            // ... and max (uniform)
  double hot_cluster_fraction = 0.15;   // of the hot pixels, the fraction with a hot neighbour
  // Fixed-pattern noise.
  double column_offset_dn = 0.8;  // per-column offset, Gaussian sigma, DN
  double dsnu_dn = 0.5;           // per-pixel dark offset, Gaussian sigma, DN
  double prnu = 0.01;             // per-pixel gain variation, Gaussian sigma, fraction of signal
};

struct SimConfig {
  vision::CameraModel camera = vision::CameraModel::reference();  // rendering camera
  vision::LedLayout leds;                                         // LED positions, tripod frame
  vision::Pose world_from_tripod;  // tripod pose in the world frame (identity: world = tripod)
  std::uint64_t seed = 1;          // noise and pose sampling seed
  double fps = 60.0;               // frame rate of the timestamps, frames per second
  double background_dn = 12.0;     // mean background level, digital numbers (0..255)
  double read_noise_dn = 2.0;      // Gaussian read noise, standard deviation in DN
  double shot_noise_gain = 0.05;   // shot noise variance per DN of signal (DN)
  // Exposure time, seconds. Trajectory frames are blurred along the image motion of each light
  // from the pose at stamp - exposure/2 to stamp + exposure/2 (0: no motion blur). The pose of
  // the ground truth is the one at the stamp (mid-exposure).
  double exposure_s = 0.004;
  OpticsConfig optics;  // PSF skirt, glare, astigmatism
  SensorConfig sensor;  // blooming, hot pixels, fixed-pattern noise
};

// A second camera, unlike the reference one: a longer lens (fx = fy = 520 px, 72 deg horizontal
// angle of view) with less barrel distortion and a tangential term, principal point off centre,
// same 752x480 sensor. Select it with SimConfig::camera (irpos-sim / irpos-eval --camera second);
// the pipeline must then be given the same calibration.
vision::CameraModel secondCamera();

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
  // Scenarios with several LED sets (siteScenarioNames): the ids of the sets a fix may come from
  // in this frame (each with fix_expected's conditions on its own LEDs); the fields above are
  // those of the first of them (or of the site's first set when there is none). Empty otherwise.
  std::vector<int> led_sets_in_view;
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

// Known names: distance_sweep, figure_eight, distractors, roll, occlusion, window_panes,
// stray_leds, stray_leds_hidden, occlusion_flight, calibration_flight: one tripod
// (SimConfig::leds, world_from_tripod).
std::vector<std::string> scenarioNames();

// Scenarios of several LED sets over one flight area (issue #16), with their own site map:
// hall (30 x 15 m, four sets of two geometries at two heights, a lap past every set turning
// through 360 deg), look_alike (two identical tripods 4 m apart on one wall) and handover (a
// tripod and a mast 70-81 deg apart, the camera turning from one to the other and back six times).
// SimConfig's leds and world_from_tripod are not used by them.
std::vector<std::string> siteScenarioNames();

// What a pipeline needs to know of a site scenario's flight area.
struct SiteSpec {
  vision::SiteMap map;                                     // the LED sets, world frame
  Eigen::Vector3d volume_min_m = Eigen::Vector3d::Zero();  // flight volume, world frame
  Eigen::Vector3d volume_max_m = Eigen::Vector3d::Zero();
  // The level-flight prior the vehicle can promise (vision::OrientationPrior), degrees.
  double max_abs_roll_deg = 90;
  double max_abs_pitch_deg = 90;
};
// The site of a name of siteScenarioNames(); nullopt for any other name.
std::optional<SiteSpec> scenarioSite(const std::string& name);
// Throws std::invalid_argument naming the unknown scenario and listing the known ones.
std::unique_ptr<Scenario> makeScenario(const std::string& name, const SimConfig& config = {});

}  // namespace irpos::sim
