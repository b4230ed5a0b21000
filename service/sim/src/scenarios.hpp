// Scenario internals: every scenario is a table of per-frame recipes (pose, group, occlusion,
// flash) built once from the seed, plus one scene of distractors; frames render from the table.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "irpos/sim/scenario.hpp"
#include "render.hpp"

namespace irpos::sim {

// What one frame needs besides the scenario-wide scene.
struct FrameSpec {
  vision::Pose world_from_camera;    // camera pose, world frame
  double group_distance_m = 0;       // scenario group (nominal distance), metres; 0: none
  std::array<bool, 3> led_hidden{};  // LEDs A, B, C occluded in this frame
  double flash_dn = 0;               // camera flash in this frame, DN added to every pixel
  bool continues_previous = true;    // pose follows on from the previous frame (trajectory)
  std::vector<StrayLed> strays;      // stray point lights of this frame, besides the scene's
};

// Camera poses at the start and end of frame i's exposure (exposure_s at fps), interpolated
// between the neighbouring frames of the same trajectory (extrapolated at its ends); nullopt
// without an exposure or for a frame that continues no trajectory.
std::optional<Exposure> exposureAround(const std::vector<FrameSpec>& frames, std::size_t i,
                                       double exposure_s, double fps);

// A scenario backed by a FrameSpec table.
class TableScenario final : public Scenario {
 public:
  TableScenario(std::string name, std::unique_ptr<Renderer> renderer, Scene scene,
                std::vector<FrameSpec> frames);

  const std::string& name() const override { return name_; }
  std::size_t frameCount() const override { return frames_.size(); }
  SimFrame frame(std::size_t index) const override;
  GroundTruth truth(std::size_t index) const override;

  const Scene& scene() const { return scene_; }
  const Renderer& renderer() const { return *renderer_; }

 private:
  Scene sceneOf(std::size_t index) const;  // throws std::out_of_range
  // Camera poses at the start and end of frame index's exposure, interpolated between the
  // neighbouring frames of the trajectory; nullopt for a snapshot or without exposure time.
  std::optional<Exposure> exposureOf(std::size_t index) const;

  std::string name_;                    // scenario name
  std::unique_ptr<Renderer> renderer_;  // owns the noise bank of the seed
  Scene scene_;                         // distractors shared by all frames
  std::vector<FrameSpec> frames_;       // one recipe per frame
};

// The Air Race figure eight (tripod frame): a 1:2 Lissajous curve whose lobes enclose two poles
// 5 m apart, flown at a constant mean speed. Closed form, so position and velocity are smooth.
struct FigureEight {
  double centre_x_m = 6.5;  // crossing point, tripod x (poles at x = 4 m and 9 m)
  // Crossing point, tripod y: off the tripod axis, but not so far that the near lobe goes beyond
  // ~28 deg azimuth, where LEDs A and B (0.5 m apart in depth) start to merge in the image.
  double centre_y_m = 0.8;
  double half_length_m = 3.75;   // x amplitude: the curve spans x = 2.75 .. 10.25 m
  double half_width_m = 1.2;     // y amplitude of the lobes (y = -0.4 .. 2.0 m)
  double height_m = 0.3;         // mean height above the LED plane (1.5 m above the floor)
  double height_wobble_m = 0.1;  // height variation along the lap
  double speed_mps = 2.0;        // mean ground speed
  double period_s = 0;           // lap time: arc length / speed (set by figureEight())

  Eigen::Vector3d position(double t_s) const;  // tripod frame, metres
  Eigen::Vector3d velocity(double t_s) const;  // tripod frame, metres per second
};
FigureEight figureEight();

// Table builders, one per scenario (scenario_sweeps.cpp, scenario_paths.cpp).
std::vector<FrameSpec> buildDistanceSweep(const Renderer& renderer);
Scene distractorScene(const SimConfig& config);
std::vector<FrameSpec> buildDistractors(const Renderer& renderer, const Scene& scene);
std::vector<FrameSpec> buildFigureEight(const Renderer& renderer);
std::vector<FrameSpec> buildRoll(const Renderer& renderer);
Scene occlusionScene(const SimConfig& config);
std::vector<FrameSpec> buildOcclusion(const Renderer& renderer);
// The installation's calibration flight: 60 s from 1.2 m to 14 m and back twice, with sideways
// and vertical sweeps, clear of distractors (what the LEDs' photometry is learned on).
std::vector<FrameSpec> buildCalibrationFlight(const Renderer& renderer);

// Snapshot helpers of scenario_sweeps.cpp. Largest azimuth (<= 35 deg) at which the LED cores
// stay 5 px apart from distance_m and heights up to h_max_m; height bound min(1, d/2) m; a random
// viewpoint at exactly distance_m (tripod frame); a random attitude perturbation; the image margin
// that keeps the LEDs well inside.
double maxAzimuth(const Renderer& renderer, double distance_m, double h_max_m);
double maxHeight(double distance_m);
class Rng;
Eigen::Vector3d randomEye(Rng& rng, double distance_m, double az_max_rad);
struct Attitude;
Attitude randomAttitude(Rng& rng, double max_yaw_rad);
double marginPx(const Renderer& r, double distance_m);

// Scenarios of issue #11 (scenario_hard.cpp): look-alikes of the LEDs, occlusions with them.
Scene windowPanesScene(const SimConfig& config);
std::vector<FrameSpec> buildWindowPanes(const Renderer& renderer, const Scene& scene);
Scene strayScene(const SimConfig& config);
std::vector<FrameSpec> buildStrayLeds(const Renderer& renderer, const Scene& scene, bool hide_one);
// stray_leds_static: its scene (the lamp and four static strays) and its frames (a survey flight
// with every LED in view, then snapshots with one LED hidden each).
Scene strayHiddenScene(const SimConfig& cfg);
inline constexpr double kStraySurveyS = 10.0;  // stray_leds_static's survey flight, seconds
std::vector<FrameSpec> buildStrayLedsHidden(const Renderer& renderer, const Scene& scene);
Scene hallScene(const SimConfig& config);
std::vector<FrameSpec> buildOcclusionFlight(const Renderer& renderer);
inline constexpr std::array<double, 5> kHardDistancesM{2, 4, 6, 8, 10};
inline constexpr std::size_t kHardFramesPerDistance = 120;
inline constexpr std::size_t kOcclusionFlightFrames = 1800;  // 30 s at 60 fps
inline constexpr std::size_t kOcclusionFlightEvery = 90;     // one occlusion event per 1.5 s

// The site scenarios (scenario_site.cpp): nullptr for a name that is not one.
std::unique_ptr<Scenario> makeSiteScenario(const std::string& name, const SimConfig& config);

// Floor height in the world for the configured tripod (LEDs 1.2 m above the floor).
double floorZWorld(const SimConfig& config);

// Frames per group of distance_sweep, and its nominal distances.
inline constexpr std::size_t kSweepFramesPerDistance = 150;
inline constexpr std::array<double, 8> kSweepDistancesM{1, 2, 4, 6, 8, 10, 12, 15};
inline constexpr std::size_t kDistractorFramesPerDistance = 120;
inline constexpr std::array<double, 5> kDistractorDistancesM{2, 4, 6, 8, 10};
inline constexpr std::size_t kFlashEvery = 200;      // distractors: one flash frame per this many
inline constexpr double kFlashDn = 120;              // flash brightness, DN
inline constexpr std::size_t kOcclusionCycle = 180;  // occlusion: frames per hidden LED cycle
inline constexpr std::size_t kOcclusionHidden = 60;  // frames hidden per cycle

}  // namespace irpos::sim
