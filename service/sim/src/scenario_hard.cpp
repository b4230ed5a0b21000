// The scenarios of issue #11: look-alikes of the LEDs that a real lab has and our first
// simulator did not, and occlusions with them in continuous flight.
//  - window_panes: snapshots at 2-10 m; two windows on the back wall near the tripod, each a grid
//    of small panes (10 and 8 cm) between 5-6 cm glazing bars, with the sunlit facade of the
//    building opposite behind them (panes bright or dim where the facade has its own windows). At
//    6-10 m a pane is as large as an LED blob; any three panes make a triangle.
//  - stray_leds: snapshots at 2-10 m, all three LEDs visible, one or two stray IR LEDs per frame
//    near the tripod (another device's LED: same emitter, 0.5-1.5 x the brightness) and a small
//    lamp. Frames where a stray could stand in for an LED by every measure (lookalike.hpp) have
//    fix_expected = 0.
//  - stray_leds_hidden: the same, with one LED hidden in every frame and a stray near where it
//    would be: the stray "takes its place". fix_expected = 0 throughout: no fix is the
//    requirement. Its strays are new in every frame: nothing can learn where they are.
//  - stray_leds_static: a lab whose stray IR sources do not move, as a real lab's do not: four
//    stray LEDs fixed near the tripod for the whole scenario, one within 0.3 m of each LED and one
//    elsewhere, and the lamp. First a 10 s survey flight (tracking on, all three LEDs in view,
//    the strays seen from many positions), then the snapshots at 2-10 m with one LED hidden in
//    every frame: the stray beside it "takes its place". fix_expected = 0 in every snapshot: no
//    fix is the requirement.
//  - occlusion_flight: 30 s of the figure-eight flight (tracking on) in a hall with paned
//    windows, lamps, two stray LEDs and floor reflections; every 1.5 s one or two LEDs are hidden
//    for 0.1-0.5 s.
#include <cmath>
#include <numbers>

#include "camera_pose.hpp"
#include "random.hpp"
#include "scenarios.hpp"

namespace irpos::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kPanesStream = 0x70616E6573ULL;  // "panes"
constexpr std::uint64_t kStrayStream = 0x7374726179ULL;  // "stray"
constexpr double kSunlitFacadeDn = 380;  // a pane showing the sunlit facade (saturated)
constexpr double kDimFacadeDn = 130;     // a pane showing one of the facade's own windows
constexpr int kViewAttempts = 12;        // snapshots: viewpoints drawn until the LEDs are clear

// A window in the wall plane x = wall_x (tripod frame), lower left corner (y0, z0) seen from the
// flight area, rows x cols panes of pane_m separated by mullion_m. Each pane is its own Window,
// lit by the facade behind it.
void addPanedWindow(Scene& s, const vision::Pose& wt, double wall_x, double y0, double z0, int rows,
                    int cols, double pane_m, double mullion_m) {
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double y = y0 + c * (pane_m + mullion_m), z = z0 + r * (pane_m + mullion_m);
      Window w;
      w.corners_m = {wt * Eigen::Vector3d(wall_x, y, z),
                     wt * Eigen::Vector3d(wall_x, y + pane_m, z),
                     wt * Eigen::Vector3d(wall_x, y + pane_m, z + pane_m),
                     wt * Eigen::Vector3d(wall_x, y, z + pane_m)};
      // The facade opposite: its own windows show as dimmer panes here and there.
      w.level_dn = (r + 2 * c) % 5 == 0 ? kDimFacadeDn : kSunlitFacadeDn;
      w.edge_px = 0.7;
      s.windows.push_back(w);
    }
  }
}

// Independent viewpoints at the distances of kHardDistancesM, drawn (with the frame's strays)
// until the LEDs are clear of every distractor; the last attempt is kept otherwise (then its
// truth says fix_expected = 0).
template <typename Dress>
std::vector<FrameSpec> snapshots(const Renderer& renderer, const Scene& scene, std::uint64_t stream,
                                 Dress&& dress) {
  const SimConfig& cfg = renderer.config();
  std::vector<FrameSpec> frames;
  frames.reserve(kHardDistancesM.size() * kHardFramesPerDistance);
  for (const double d : kHardDistancesM) {
    const double az_max = maxAzimuth(renderer, d, maxHeight(d));
    for (std::size_t k = 0; k < kHardFramesPerDistance; ++k) {
      Rng rng(frameSeed(cfg.seed, stream, frames.size()));
      FrameSpec f;
      f.group_distance_m = d;
      f.continues_previous = false;
      for (int attempt = 0; attempt < kViewAttempts; ++attempt) {
        const Eigen::Vector3d eye = randomEye(rng, d, az_max);
        f.world_from_camera =
            aimAtLeds(renderer, eye, randomAttitude(rng, 15.0 * kDeg), marginPx(renderer, d));
        dress(f, rng, frames.size());
        Scene s = scene;
        s.led_hidden = f.led_hidden;
        s.strays.insert(s.strays.end(), f.strays.begin(), f.strays.end());
        if (renderer.truth(f.world_from_camera, s).fix_expected) break;
      }
      frames.push_back(f);
    }
  }
  return frames;
}

// A stray IR LED near the tripod (tripod frame), at least 0.2 m from every LED.
StrayLed randomStray(Rng& rng, const SimConfig& cfg) {
  const auto leds = cfg.leds.imageOrder();
  Eigen::Vector3d p;
  for (int tries = 0; tries < 20; ++tries) {
    p = {rng.uniform(-1.0, 0.6), rng.uniform(-1.5, 1.5), rng.uniform(-1.1, 0.7)};
    bool clear = true;
    for (const auto& l : leds) clear = clear && (p - l).norm() > 0.2;
    if (clear) break;
  }
  StrayLed s;
  s.position_m = cfg.world_from_tripod * p;
  s.intensity = rng.uniform(0.5, 1.5);
  return s;
}

}  // namespace

Scene windowPanesScene(const SimConfig& cfg) {
  const auto& wt = cfg.world_from_tripod;
  Scene s;
  s.floor_z_m = floorZWorld(cfg);
  // Back wall 1.5 m behind the tripod: a 4 x 4 window of 10 cm panes between 6 cm glazing bars to
  // the left, a 3 x 3 one of 8 cm panes and 5 cm bars to the right (old lattice windows).
  addPanedWindow(s, wt, -1.5, 1.5, 0.0, 4, 4, 0.10, 0.06);
  addPanedWindow(s, wt, -1.5, -2.1, -0.4, 3, 3, 0.08, 0.05);
  return s;
}

std::vector<FrameSpec> buildWindowPanes(const Renderer& renderer, const Scene& scene) {
  return snapshots(renderer, scene, kPanesStream, [](FrameSpec&, Rng&, std::size_t) {});
}

Scene strayScene(const SimConfig& cfg) {
  Scene s;
  s.floor_z_m = floorZWorld(cfg);
  // A small lamp on the back wall: a disc 1.4 x an LED core, saturated.
  s.lamps.push_back({cfg.world_from_tripod * Eigen::Vector3d(-1, 1.0, 0.5), 1.4, 0.7, 300});
  return s;
}

std::vector<FrameSpec> buildStrayLeds(const Renderer& renderer, const Scene& scene, bool hide_one) {
  const SimConfig& cfg = renderer.config();
  return snapshots(renderer, scene, kStrayStream ^ (hide_one ? 1U : 0U),
                   [&](FrameSpec& f, Rng& rng, std::size_t index) {
                     f.strays.clear();
                     f.strays.push_back(randomStray(rng, cfg));
                     if (rng.uniform() < 0.5) f.strays.push_back(randomStray(rng, cfg));
                     if (!hide_one) return;
                     const std::size_t hidden = index % 3;
                     f.led_hidden = {};
                     f.led_hidden[hidden] = true;
                     // The stray takes the hidden LED's place: within 0.3 m of it.
                     const Eigen::Vector3d led = cfg.leds.imageOrder()[hidden];
                     // One draw a statement (a constructor's arguments are unsequenced;
                     // GCC draws right to left, clang left to right): z, y, x as GCC did.
                     const double dz = rng.uniform(-0.3, 0.3);
                     const double dy = rng.uniform(-0.3, 0.3);
                     const double dx = rng.uniform(-0.3, 0.3);
                     const Eigen::Vector3d near(dx, dy, dz);
                     f.strays.front().position_m = cfg.world_from_tripod * (led + near);
                   });
}

Scene strayHiddenScene(const SimConfig& cfg) {
  Scene s = strayScene(cfg);
  Rng rng(frameSeed(cfg.seed, kStrayStream ^ 1U, 1U << 20));
  const auto leds = cfg.leds.imageOrder();
  for (const auto& led : leds) {
    // Within 0.3 m of the LED (each axis), as the per-frame strays of the snapshots were, and at
    // least 0.2 m from every LED, as randomStray: a static stray nearer than that merges with its
    // LED beyond a few metres in every view, so the lab gives no fix even with every LED in view
    // (seed 7 drew one 5.6 cm from A: its survey had not one frame where a fix was possible).
    // One draw a statement: z, y, x.
    Eigen::Vector3d near = Eigen::Vector3d::Zero();
    for (int tries = 0; tries < 20; ++tries) {
      const double dz = rng.uniform(-0.3, 0.3);
      const double dy = rng.uniform(-0.3, 0.3);
      const double dx = rng.uniform(-0.3, 0.3);
      near = led + Eigen::Vector3d(dx, dy, dz);
      bool clear = true;
      for (const auto& l : leds) clear = clear && (near - l).norm() > 0.2;
      if (clear) break;
    }
    StrayLed st;
    st.position_m = cfg.world_from_tripod * near;
    st.intensity = rng.uniform(0.5, 1.5);
    s.strays.push_back(st);
  }
  s.strays.push_back(randomStray(rng, cfg));
  return s;
}

std::vector<FrameSpec> buildStrayLedsHidden(const Renderer& renderer, const Scene& scene) {
  const SimConfig& cfg = renderer.config();
  // The survey: 10 s from 2 to 10 m and back, sideways and up and down within the views the
  // LEDs allow, every LED in view; the static strays are seen from ~600 positions.
  const auto n = static_cast<std::size_t>(std::lround(kStraySurveyS * cfg.fps));
  std::vector<FrameSpec> frames(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n);
    const double range = 2.0 * std::pow(5.0, 0.5 - 0.5 * std::cos(2 * std::numbers::pi * u));
    const double h = 0.5 * maxHeight(range) * std::sin(3 * std::numbers::pi * u);
    const double az =
        0.5 * maxAzimuth(renderer, range, std::abs(h)) * std::sin(2 * std::numbers::pi * u);
    const double ground = std::sqrt(range * range - h * h);
    Attitude att;
    att.roll_rad = 3.0 * kDeg * std::sin(2 * std::numbers::pi * 2.3 * u);
    att.pitch_rad = 2.0 * kDeg * std::sin(2 * std::numbers::pi * 1.7 * u + 1.0);
    frames[i].world_from_camera = aimAtLeds(
        renderer, Eigen::Vector3d(ground * std::cos(az), ground * std::sin(az), h), att, 30.0);
  }
  // Then the snapshots, one LED hidden in each (the static stray beside it stands in).
  std::vector<FrameSpec> shots =
      snapshots(renderer, scene, kStrayStream ^ 1U, [&](FrameSpec& f, Rng&, std::size_t index) {
        f.strays.clear();
        f.led_hidden = {};
        f.led_hidden[index % 3] = true;
      });
  frames.insert(frames.end(), shots.begin(), shots.end());
  return frames;
}

Scene hallScene(const SimConfig& cfg) {
  const auto& wt = cfg.world_from_tripod;
  Scene s = windowPanesScene(cfg);
  s.floor_reflections = true;
  s.lamps.push_back({wt * Eigen::Vector3d(-1, -0.8, 1.2), 3.0, 0.7, 320});  // ceiling lamp
  s.lamps.push_back({wt * Eigen::Vector3d(-1, 1.0, 0.5), 1.4, 0.7, 300});   // small lamp
  // Another device's IR LED on a table behind the tripod, one on the floor beside it.
  s.strays.push_back({wt * Eigen::Vector3d(-0.6, 1.1, -0.45), 0.9, 0.0057});
  s.strays.push_back({wt * Eigen::Vector3d(0.2, -1.2, -1.1), 1.1, 0.0057});
  return s;
}

std::vector<FrameSpec> buildOcclusionFlight(const Renderer& renderer) {
  std::vector<FrameSpec> frames = buildFigureEight(renderer);
  frames.resize(kOcclusionFlightFrames);
  // Event j at 0.75 s + 1.5 s * j: one LED (even j) or two (odd j) hidden for 6-30 frames.
  for (std::size_t j = 0; (j + 0.5) * kOcclusionFlightEvery < frames.size(); ++j) {
    const auto start = static_cast<std::size_t>((j + 0.5) * kOcclusionFlightEvery);
    const std::size_t length = 6 + (j * 7) % 25;
    for (std::size_t i = start; i < std::min(start + length, frames.size()); ++i) {
      frames[i].led_hidden[j % 3] = true;
      if (j % 2 == 1) frames[i].led_hidden[(j + 1) % 3] = true;
    }
  }
  return frames;
}

}  // namespace irpos::sim
