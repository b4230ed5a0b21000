// Scenarios of several LED sets (issue #16). One renderer per set: the frame is drawn by the
// first set's, with every other set's LEDs as point lights of the same PSF and emission law
// (Scene::strays, Scene::site_strays), and the truth asks each set's renderer whether a fix from
// that set is possible (its LEDs visible, separable from all other lights, B between A and C).
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "camera_pose.hpp"
#include "scenarios.hpp"

namespace irpos::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLedEmitterM = 0.0057;  // a tripod LED's emitter size (render.cpp)

vision::LedSet ledSet(int id, const Eigen::Vector3d& origin, double yaw_deg,
                      const vision::LedLayout& leds) {
  vision::LedSet s;
  s.id = id;
  s.world_from_set.translation = origin;
  s.world_from_set.rotation = Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ());
  s.leds = leds;
  return s;
}

// The hall's second geometry: side arms 0.6 m, the front LED 0.4 m out on a 0.3 m mast. Resected
// with the other geometry (or the other with this one), a level view becomes one from ~30 deg
// above or below the LED plane: outside the pitch bound or, metres off in height, the volume.
vision::LedLayout mastLeds() {
  vision::LedLayout l;
  l.right_m = {0, -0.6, 0};
  l.front_m = {0.4, 0, 0.3};
  l.left_m = {0, 0.6, 0};
  return l;
}

// 30 x 15 m, floor z = 0: the tripod geometry low (LEDs 0.5 m up) at the west wall and high
// (2.6 m) at the east wall, the mast geometry high at the north wall and low at the south wall.
// Sets of one geometry differ by 2.1 m in height: the wrong one puts a camera flying at 1.3-1.7 m
// above the 3 m ceiling or below the floor.
SiteSpec hallSite() {
  SiteSpec s;
  s.map.sets = {ledSet(1, {0.3, 7.5, 0.5}, 0, vision::LedLayout{}),
                ledSet(2, {15, 14.7, 2.6}, -90, mastLeds()),
                ledSet(3, {29.7, 7.5, 2.6}, 180, vision::LedLayout{}),
                ledSet(4, {15, 0.3, 0.5}, 90, mastLeds())};
  s.volume_min_m = {0.3, 0.3, 0.3};
  s.volume_max_m = {29.7, 14.7, 3.0};
  s.max_abs_roll_deg = 15;
  s.max_abs_pitch_deg = 35;
  return s;
}

// Two identical tripods 4 m apart on the west wall of a 12 x 8 m room, LEDs 1.2 m up. Seen from
// y > 3.7 m, set 1's LEDs taken for set 2's put the camera beyond the north wall (and set 2's
// seen from y < 4.3 m, taken for set 1's, beyond the south wall); elsewhere only continuity knows.
SiteSpec lookAlikeSite() {
  SiteSpec s;
  s.map.sets = {ledSet(1, {0.3, 2, 1.2}, 0, vision::LedLayout{}),
                ledSet(2, {0.3, 6, 1.2}, 0, vision::LedLayout{})};
  s.volume_min_m = {0.8, 0.3, 0.3};
  s.volume_max_m = {11.7, 7.7, 2.7};
  s.max_abs_roll_deg = 15;
  s.max_abs_pitch_deg = 35;
  return s;
}

// A 10 x 8 m room with a tripod low on the west wall (LEDs 0.5 m up) and a mast high on the south
// wall (2.4 m), 70-81 deg apart as seen from the flight path: looking at one, the other is out of
// view (the half-angle of view is 47.5 deg); turning from one to the other, the camera has both
// in view for a while (the sets overlap). They differ in geometry and
// height, so either taken for the other is outside the volume or the pitch bound.
SiteSpec handoverSite() {
  SiteSpec s;
  s.map.sets = {ledSet(1, {0.3, 4, 0.5}, 0, vision::LedLayout{}),
                ledSet(2, {6, 0.3, 2.4}, 90, mastLeds())};
  s.volume_min_m = {0.3, 0.3, 0.3};
  s.volume_max_m = {9.7, 7.7, 3.0};
  s.max_abs_roll_deg = 15;
  s.max_abs_pitch_deg = 35;
  return s;
}

Eigen::Vector3d centroidOf(const vision::LedSet& s) {
  const auto l = s.leds.imageOrder();
  return s.world_from_set * ((l[0] + l[1] + l[2]) / 3.0);
}

// Camera at eye with heading yaw (about world z) pitched to look at height target_z.
vision::Pose headingPose(const Eigen::Vector3d& eye, double yaw, const Eigen::Vector3d& target) {
  const double horizontal = std::hypot(target.x() - eye.x(), target.y() - eye.y());
  const double slope = (target.z() - eye.z()) / std::max(horizontal, 0.5);
  return lookAt(eye, eye + Eigen::Vector3d(std::cos(yaw), std::sin(yaw), slope));
}

// The hall lap: an ellipse about the hall's centre (10 x 4.5 m semi-axes) at 1.5 m/s, 1.3-1.7 m
// high, looking towards the sets weighted by 1 / distance^4 (the nearest dominates; between two
// the camera turns from one to the other), so the heading turns through 360 deg in a lap.
std::vector<FrameSpec> buildHall(const SiteSpec& site, double fps) {
  const double a = 10, b = 4.5, speed = 1.5;
  const Eigen::Vector3d centre(15, 7.5, 1.5);
  std::vector<FrameSpec> frames;
  double theta = std::numbers::pi;  // start at the west end, facing set 1
  const double lap = 2 * std::numbers::pi;
  for (double swept = 0; swept < lap;) {
    const Eigen::Vector3d eye = centre + Eigen::Vector3d(a * std::cos(theta), b * std::sin(theta),
                                                         0.2 * std::sin(3 * theta));
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    for (const auto& s : site.map.sets) {
      const Eigen::Vector3d to = centroidOf(s) - eye;
      dir += to.normalized() / std::pow(to.norm(), 4);
    }
    FrameSpec f;
    f.world_from_camera = lookAt(eye, eye + dir.normalized());
    frames.push_back(f);
    // Constant ground speed: the next angle step from |dP/dtheta|.
    const double step = speed / fps / std::hypot(a * std::sin(theta), b * std::cos(theta));
    theta -= step;  // clockwise seen from above: west -> north -> east -> south
    swept += step;
  }
  return frames;
}

// The look_alike flight (x = 5 m, 1.5 m high), looking at one tripod with the other 70 deg off
// the axis (out of view) while flying along the wall: set 1 from y = 4.8 to 2 (known from the
// volume at first, then by continuity); a turn away for a second; back from y = 2 to 4 (no
// continuity: no fix until the volume decides at y > 3.7); a hand-over at y = 4 by turning to
// set 2 (both in view half-way); set 2 from y = 4 to 6.5 (continuity past y = 4.3); a turn away;
// back to y = 4 (no fix until y < 4.3).
std::vector<FrameSpec> buildLookAlike(const SiteSpec& site, double fps) {
  const Eigen::Vector3d c1 = centroidOf(site.map.sets[0]), c2 = centroidOf(site.map.sets[1]);
  constexpr double kPan = 30 * kDeg;  // heading off the tripod, away from the other one
  // Heading towards `target` from eye, turned away from `other` by kPan.
  const auto aim = [&](const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& other) {
    const double to_t = std::atan2(target.y() - eye.y(), target.x() - eye.x());
    const double to_o = std::atan2(other.y() - eye.y(), other.x() - eye.x());
    const double away = std::remainder(to_t - to_o, 2 * std::numbers::pi) > 0 ? 1.0 : -1.0;
    return to_t + away * kPan;
  };
  std::vector<FrameSpec> frames;
  const auto add = [&](const Eigen::Vector3d& eye, double yaw, const Eigen::Vector3d& target) {
    FrameSpec f;
    f.world_from_camera = headingPose(eye, yaw, target);
    frames.push_back(f);
  };
  const auto count = [&](double seconds) { return static_cast<int>(std::lround(seconds * fps)); };
  const auto fly = [&](double y0, double y1, double seconds, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& other) {
    for (int i = 0, n = count(seconds); i < n; ++i) {
      const Eigen::Vector3d eye(5, y0 + (y1 - y0) * (i / double(n)), 1.5);
      add(eye, aim(eye, target, other), target);
    }
  };
  const auto turn = [&](const Eigen::Vector3d& eye, double from, double to, double seconds,
                        const Eigen::Vector3d& t0, const Eigen::Vector3d& t1) {
    for (int i = 0, n = count(seconds); i < n; ++i) {
      const double t = i / double(n);
      add(eye, from + (to - from) * t, t0 + (t1 - t0) * t);
    }
  };
  // Turns 100 deg away from `target` (0.5 s), a second with no LED in view, and back.
  const auto look_away = [&](double y, const Eigen::Vector3d& target, const Eigen::Vector3d& other,
                             double side) {
    const Eigen::Vector3d eye(5, y, 1.5);
    const double back = aim(eye, target, other), away = back + side * 100 * kDeg;
    turn(eye, back, away, 0.5, target, target);
    turn(eye, away, away, 1.0, target, target);
    turn(eye, away, back, 0.5, target, target);
  };
  fly(4.8, 2, 2.8, c1, c2);
  look_away(2, c1, c2, -1);
  fly(2, 4, 2, c1, c2);
  const Eigen::Vector3d middle(5, 4, 1.5);
  turn(middle, aim(middle, c1, c2), aim(middle, c2, c1), 0.5, c1, c2);
  fly(4, 6.5, 2.5, c2, c1);
  look_away(6.5, c2, c1, 1);
  fly(6.5, 4, 2.5, c2, c1);
  return frames;
}

// The handover flight: the camera drifts between (6.8, 5.3, 1.4) and (6.2, 4.7, 1.6) and back,
// turning its heading from set 1 to set 2 and back six times (each turn 1.5 s, up to 80 deg/s;
// each hold 1.5 s), so that every turn hands the fix over from one set to the other with both in
// view half-way. 19.5 s.
std::vector<FrameSpec> buildHandover(const SiteSpec& site, double fps) {
  const Eigen::Vector3d c1 = centroidOf(site.map.sets[0]), c2 = centroidOf(site.map.sets[1]);
  const Eigen::Vector3d a(6.8, 5.3, 1.4), b(6.2, 4.7, 1.6);
  const double hold_s = 1.5, turn_s = 1.5, period_s = 2 * (hold_s + turn_s);
  const double total_s = 3 * period_s + hold_s;
  std::vector<FrameSpec> frames;
  for (int i = 0, n = static_cast<int>(std::lround(total_s * fps)); i < n; ++i) {
    const double t = i / fps;
    // Out and back once over the flight, smoothly.
    const double u = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * t / total_s);
    const Eigen::Vector3d eye = a + (b - a) * u;
    // Weight of set 2 in the heading: 0 while holding on set 1, 1 on set 2, a smooth turn between.
    const double phase = std::fmod(t, period_s);
    double w = 0;
    if (phase < hold_s) {
      w = 0;
    } else if (phase < hold_s + turn_s) {
      w = 0.5 - 0.5 * std::cos(std::numbers::pi * (phase - hold_s) / turn_s);
    } else if (phase < 2 * hold_s + turn_s) {
      w = 1;
    } else {
      w = 0.5 + 0.5 * std::cos(std::numbers::pi * (phase - 2 * hold_s - turn_s) / turn_s);
    }
    const double h1 = std::atan2(c1.y() - eye.y(), c1.x() - eye.x());
    const double h2 = std::atan2(c2.y() - eye.y(), c2.x() - eye.x());
    const double yaw = h1 + w * std::remainder(h2 - h1, 2 * std::numbers::pi);
    FrameSpec f;
    f.world_from_camera = headingPose(eye, yaw, c1 + (c2 - c1) * w);
    frames.push_back(f);
  }
  return frames;
}

class SiteScenario final : public Scenario {
 public:
  SiteScenario(std::string name, const SimConfig& config, SiteSpec site, Scene scene,
               std::vector<FrameSpec> frames)
      : name_(std::move(name)),
        site_(std::move(site)),
        scene_(std::move(scene)),
        frames_(std::move(frames)),
        fps_(config.fps) {
    for (const auto& s : site_.map.sets) {
      SimConfig c = config;
      c.leds = s.leds;
      c.world_from_tripod = s.world_from_set;
      renderers_.push_back(std::make_unique<Renderer>(c));
    }
  }

  const std::string& name() const override { return name_; }
  std::size_t frameCount() const override { return frames_.size(); }

  GroundTruth truth(std::size_t index) const override {
    check(index);
    const vision::Pose& pose = frames_[index].world_from_camera;
    std::optional<GroundTruth> first;
    std::vector<int> in_view;
    for (std::size_t k = 0; k < renderers_.size(); ++k) {
      const GroundTruth t = renderers_[k]->truth(pose, sceneFor(k, pose));
      if (!t.fix_expected) continue;
      in_view.push_back(site_.map.sets[k].id);
      if (!first) first = t;
    }
    GroundTruth t = first ? *first : renderers_.front()->truth(pose, sceneFor(0, pose));
    t.fix_expected = first.has_value();
    t.continues_previous = frames_[index].continues_previous;
    t.led_sets_in_view = std::move(in_view);
    return t;
  }

  SimFrame frame(std::size_t index) const override {
    check(index);
    SimFrame f;
    f.sequence = index;
    f.stamp_ns = std::llround(static_cast<double>(index) * 1e9 / fps_);
    const vision::Pose& pose = frames_[index].world_from_camera;
    f.image = renderers_.front()->render(pose, sceneFor(0, pose), index, exposureOf(index));
    f.truth = truth(index);
    return f;
  }

 private:
  void check(std::size_t index) const {
    if (index >= frames_.size()) {
      throw std::out_of_range("scenario " + name_ + ": frame " + std::to_string(index) +
                              " out of range (" + std::to_string(frames_.size()) + " frames)");
    }
  }

  // The scene as set k's renderer sees it: every other set's LEDs as point lights, each as
  // bright as that set's emission law (Lambertian about its front arm) makes it at this pose.
  Scene sceneFor(std::size_t k, const vision::Pose& pose) const {
    Scene s = scene_;
    for (std::size_t j = 0; j < site_.map.sets.size(); ++j) {
      if (j == k) continue;
      const vision::LedSet& set = site_.map.sets[j];
      const Eigen::Vector3d axis = set.world_from_set.rotation * Eigen::Vector3d::UnitX();
      for (const auto& led : set.leds.imageOrder()) {
        const Eigen::Vector3d p = set.world_from_set * led;
        const double gain = std::max(0.0, axis.dot((pose.translation - p).normalized()));
        s.strays.push_back({p, gain, kLedEmitterM});
        ++s.site_strays;
      }
    }
    return s;
  }

  std::optional<Exposure> exposureOf(std::size_t i) const {
    return exposureAround(frames_, i, renderers_.front()->config().exposure_s, fps_);
  }

  std::string name_;
  SiteSpec site_;
  Scene scene_;
  std::vector<FrameSpec> frames_;
  double fps_;
  std::vector<std::unique_ptr<Renderer>> renderers_;  // one per set, in map order
};

}  // namespace

std::vector<std::string> siteScenarioNames() {
  return {"hall", "look_alike", "handover"};
}

std::optional<SiteSpec> scenarioSite(const std::string& name) {
  if (name == "hall") return hallSite();
  if (name == "look_alike") return lookAlikeSite();
  if (name == "handover") return handoverSite();
  return std::nullopt;
}

std::unique_ptr<Scenario> makeSiteScenario(const std::string& name, const SimConfig& config) {
  const std::optional<SiteSpec> site = scenarioSite(name);
  if (!site) return nullptr;
  Scene scene;
  scene.floor_z_m = 0;
  std::vector<FrameSpec> frames;
  if (name == "hall") {
    // Ceiling lamps and another device's IR LED on a table: the distractors of the other
    // scenarios (scenario_hard.cpp), here in a hall.
    scene.lamps.push_back({{8, 7.5, 3.9}, 3.0, 0.7, 320});
    scene.lamps.push_back({{22, 7.5, 3.9}, 3.0, 0.7, 320});
    scene.strays.push_back({{29.5, 12, 0.8}, 0.9, kLedEmitterM});
    frames = buildHall(*site, config.fps);
  } else if (name == "handover") {
    // A ceiling lamp, and another device's IR LED on the east wall (as in the hall: a stray next
    // to a set's LEDs is stray_leds' subject, one the attitude is needed for).
    scene.lamps.push_back({{5, 4, 3.2}, 3.0, 0.7, 320});
    scene.strays.push_back({{9.6, 7.0, 1.0}, 0.9, kLedEmitterM});
    frames = buildHandover(*site, config.fps);
  } else {
    scene.lamps.push_back({{6, 4, 3.2}, 3.0, 0.7, 320});
    frames = buildLookAlike(*site, config.fps);
  }
  return std::make_unique<SiteScenario>(name, config, *site, std::move(scene), std::move(frames));
}

}  // namespace irpos::sim
