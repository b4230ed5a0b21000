#include "scenarios.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace irpos::sim {

TableScenario::TableScenario(std::string name, std::unique_ptr<Renderer> renderer, Scene scene,
                             std::vector<FrameSpec> frames)
    : name_(std::move(name)),
      renderer_(std::move(renderer)),
      scene_(std::move(scene)),
      frames_(std::move(frames)) {}

Scene TableScenario::sceneOf(std::size_t index) const {
  if (index >= frames_.size()) {
    throw std::out_of_range("scenario " + name_ + ": frame " + std::to_string(index) +
                            " out of range (" + std::to_string(frames_.size()) + " frames)");
  }
  Scene s = scene_;
  s.led_hidden = frames_[index].led_hidden;
  s.flash_dn = frames_[index].flash_dn;
  s.strays.insert(s.strays.end(), frames_[index].strays.begin(), frames_[index].strays.end());
  return s;
}

GroundTruth TableScenario::truth(std::size_t index) const {
  const Scene s = sceneOf(index);
  GroundTruth t = renderer_->truth(frames_[index].world_from_camera, s);
  t.group_distance_m = frames_[index].group_distance_m;
  t.continues_previous = frames_[index].continues_previous;
  return t;
}

namespace {

// Pose a fraction t of the way from a to b (t may be negative: extrapolation).
vision::Pose interpolate(const vision::Pose& a, const vision::Pose& b, double t) {
  Eigen::AngleAxisd delta(a.rotation.inverse() * b.rotation);
  delta.angle() *= t;
  vision::Pose p;
  p.translation = a.translation + t * (b.translation - a.translation);
  p.rotation = (a.rotation * Eigen::Quaterniond(delta)).normalized();
  return p;
}

}  // namespace

std::optional<Exposure> exposureAround(const std::vector<FrameSpec>& frames, std::size_t i,
                                       double exposure_s, double fps) {
  if (exposure_s <= 0) return std::nullopt;
  const bool has_prev = i > 0 && frames[i].continues_previous;
  const bool has_next = i + 1 < frames.size() && frames[i + 1].continues_previous;
  if (!has_prev && !has_next) return std::nullopt;
  const double f = 0.5 * exposure_s * fps;  // half the exposure, in frame intervals
  const vision::Pose& p = frames[i].world_from_camera;
  const vision::Pose& prev = frames[has_prev ? i - 1 : i + 1].world_from_camera;
  const vision::Pose& next = frames[has_next ? i + 1 : i - 1].world_from_camera;
  return Exposure{interpolate(p, prev, has_prev ? f : -f), interpolate(p, next, has_next ? f : -f)};
}

std::optional<Exposure> TableScenario::exposureOf(std::size_t i) const {
  const SimConfig& cfg = renderer_->config();
  return exposureAround(frames_, i, cfg.exposure_s, cfg.fps);
}

SimFrame TableScenario::frame(std::size_t index) const {
  const Scene s = sceneOf(index);
  SimFrame f;
  f.sequence = index;
  f.stamp_ns = std::llround(static_cast<double>(index) * 1e9 / renderer_->config().fps);
  f.image = renderer_->render(frames_[index].world_from_camera, s, index, exposureOf(index));
  f.truth = truth(index);
  return f;
}

vision::CameraModel secondCamera() {
  vision::CameraModel c;
  c.width_px = 752;
  c.height_px = 480;
  c.fx_px = 520.0;
  c.fy_px = 521.5;  // slightly non-square pixels, as a real calibration gives
  c.cx_px = 368.2;
  c.cy_px = 246.7;
  c.distortion = {-0.12, 0.03, 0.0008, -0.0005, 0.0};
  return c;
}

double floorZWorld(const SimConfig& config) {
  return (config.world_from_tripod * Eigen::Vector3d(0, 0, -1.2)).z();
}

std::vector<std::string> scenarioNames() {
  return {"distance_sweep",   "figure_eight",       "distractors",      "roll",
          "occlusion",        "window_panes",       "stray_leds",       "stray_leds_hidden",
          "occlusion_flight", "calibration_flight", "stray_leds_static"};
}

std::unique_ptr<Scenario> makeScenario(const std::string& name, const SimConfig& config) {
  if (config.fps <= 0) throw std::invalid_argument("SimConfig.fps must be positive");
  auto renderer = std::make_unique<Renderer>(config);
  Scene scene;
  scene.floor_z_m = floorZWorld(config);
  std::vector<FrameSpec> frames;
  if (name == "distance_sweep") {
    frames = buildDistanceSweep(*renderer);
  } else if (name == "figure_eight") {
    frames = buildFigureEight(*renderer);
  } else if (name == "distractors") {
    scene = distractorScene(config);
    frames = buildDistractors(*renderer, scene);
  } else if (name == "roll") {
    frames = buildRoll(*renderer);
  } else if (name == "occlusion") {
    scene = occlusionScene(config);
    frames = buildOcclusion(*renderer);
  } else if (name == "window_panes") {
    scene = windowPanesScene(config);
    frames = buildWindowPanes(*renderer, scene);
  } else if (name == "stray_leds" || name == "stray_leds_hidden") {
    scene = strayScene(config);
    frames = buildStrayLeds(*renderer, scene, name == "stray_leds_hidden");
  } else if (name == "stray_leds_static") {
    scene = strayHiddenScene(config);
    frames = buildStrayLedsHidden(*renderer, scene);
  } else if (name == "calibration_flight") {
    frames = buildCalibrationFlight(*renderer);
  } else if (name == "occlusion_flight") {
    scene = hallScene(config);
    frames = buildOcclusionFlight(*renderer);
  } else if (auto site = makeSiteScenario(name, config)) {
    return site;
  } else {
    std::string known;
    for (const auto& n : scenarioNames()) known += (known.empty() ? "" : ", ") + n;
    for (const auto& n : siteScenarioNames()) known += ", " + n;
    throw std::invalid_argument("unknown scenario '" + name + "' (known: " + known + ")");
  }
  return std::make_unique<TableScenario>(name, std::move(renderer), std::move(scene),
                                         std::move(frames));
}

}  // namespace irpos::sim
