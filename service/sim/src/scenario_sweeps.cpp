// distance_sweep and distractors: random viewpoints per frame, grouped by nominal distance.
// distance_sweep: azimuth uniform in +-45 deg at every distance (close and merged LED pairs
// included; merged ones have fix_expected = 0), height up to min(1 m, d / 2), attitude noise.
#include <cmath>
#include <numbers>

#include "camera_pose.hpp"
#include "random.hpp"
#include "scenarios.hpp"

namespace irpos::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kSweepStream = 0x7377656570ULL;       // "sweep"
constexpr std::uint64_t kDistractorStream = 0x6469737472ULL;  // "distr"
constexpr double kMaxAzimuthRad = 35 * kDeg;
// distance_sweep: views up to this far off the tripod axis at every range. The paper puts the
// tripod in a corner of the hall, so a MAV sees it from up to +-45 deg; there the front LED B
// comes within a few pixels of the nearer side LED (at 45 deg it is in line with it), and up close
// B leaves the A-C span. The truth's separability rule (Renderer::separable) says which of these
// frames can give a fix.
constexpr double kSweepMaxAzimuthRad = 45 * kDeg;
// distractors: in the image, the front LED B approaches the nearer outer LED as the azimuth grows;
// keep at least this gap between the saturated cores at the nominal pose.
constexpr double kMinClearancePx = 5.0;

}  // namespace

// Largest azimuth (<= 35 deg) at which a camera at distance_m and any height up to h_max_m,
// looking at the LEDs, keeps the cores kMinClearancePx apart.
double maxAzimuth(const Renderer& renderer, double distance_m, double h_max_m) {
  const SimConfig& cfg = renderer.config();
  const Eigen::Vector3d target = ledCentroidWorld(cfg);
  for (double az = kMaxAzimuthRad; az > 0; az -= 0.5 * kDeg) {
    bool ok = true;
    for (const double side : {-1.0, 1.0}) {
      for (const double h : {-h_max_m, 0.0, h_max_m}) {
        const double g = std::sqrt(distance_m * distance_m - h * h);
        const Eigen::Vector3d eye =
            cfg.world_from_tripod * Eigen::Vector3d(g * std::cos(az), side * g * std::sin(az), h);
        ok = ok && renderer.ledClearancePx(lookAt(eye, target)) >= kMinClearancePx;
      }
    }
    if (ok) return az;
  }
  return 0.0;
}

double maxHeight(double distance_m) {
  return std::min(1.0, 0.5 * distance_m);
}

// A viewpoint at exactly `distance_m` from the tripod origin, random azimuth and height.
Eigen::Vector3d randomEye(Rng& rng, double distance_m, double az_max_rad) {
  const double az = rng.uniform(-az_max_rad, az_max_rad);
  const double h_max = maxHeight(distance_m);  // elevation at most 30 deg up close
  const double h = rng.uniform(-h_max, h_max);
  const double ground = std::sqrt(distance_m * distance_m - h * h);
  return {ground * std::cos(az), ground * std::sin(az), h};
}

Attitude randomAttitude(Rng& rng, double max_yaw_rad) {
  Attitude a;
  a.yaw_rad = rng.uniform(-max_yaw_rad, max_yaw_rad);
  a.pitch_rad = 2.0 * kDeg * rng.normal();
  a.roll_rad = 3.0 * kDeg * rng.normal();
  return a;
}

// Keep the LEDs well inside: margin grows with the blob size.
double marginPx(const Renderer& r, double distance_m) {
  return 20.0 + 2.0 * r.coreRadiusPx(distance_m);
}

std::vector<FrameSpec> buildDistanceSweep(const Renderer& renderer) {
  const SimConfig& cfg = renderer.config();
  std::vector<FrameSpec> frames;
  frames.reserve(kSweepDistancesM.size() * kSweepFramesPerDistance);
  for (const double d : kSweepDistancesM) {
    for (std::size_t k = 0; k < kSweepFramesPerDistance; ++k) {
      Rng rng(frameSeed(cfg.seed, kSweepStream, frames.size()));
      const Eigen::Vector3d eye = randomEye(rng, d, kSweepMaxAzimuthRad);
      const Attitude att = randomAttitude(rng, 20.0 * kDeg);
      FrameSpec f;
      f.world_from_camera = aimAtLeds(renderer, eye, att, marginPx(renderer, d));
      f.group_distance_m = d;
      f.continues_previous = false;  // independent snapshots
      frames.push_back(f);
    }
  }
  return frames;
}

Scene distractorScene(const SimConfig& cfg) {
  // Tripod in a corner: back wall 1 m behind it (tripod x = -1); heights relative to the LEDs
  // (floor -1.2 m, ceiling +1.8 m). Positions are in the tripod frame, moved to the world here.
  const auto& wt = cfg.world_from_tripod;
  Scene s;
  s.floor_z_m = floorZWorld(cfg);
  s.floor_reflections = true;
  Window w;  // the sunlit window beside the tripod (paper, Fig. 14)
  w.corners_m = {wt * Eigen::Vector3d(-1, 1.2, -0.3), wt * Eigen::Vector3d(-1, 2.8, -0.3),
                 wt * Eigen::Vector3d(-1, 2.8, 1.3), wt * Eigen::Vector3d(-1, 1.2, 1.3)};
  s.windows.push_back(w);
  // A big saturated ceiling lamp, a tiny bright indicator light, a big dim wall lamp.
  s.lamps.push_back({wt * Eigen::Vector3d(-1, -0.8, 1.2), 3.0, 0.7, 320});
  s.lamps.push_back({wt * Eigen::Vector3d(-1, 0.6, -0.9), 0.35, 0.7, 240});
  s.lamps.push_back({wt * Eigen::Vector3d(-1, -1.8, 0.1), 2.2, 0.7, 150});
  return s;
}

std::vector<FrameSpec> buildDistractors(const Renderer& renderer, const Scene& scene) {
  const SimConfig& cfg = renderer.config();
  std::vector<FrameSpec> frames;
  frames.reserve(kDistractorDistancesM.size() * kDistractorFramesPerDistance);
  for (const double d : kDistractorDistancesM) {
    const double az_max = maxAzimuth(renderer, d, maxHeight(d));
    for (std::size_t k = 0; k < kDistractorFramesPerDistance; ++k) {
      Rng rng(frameSeed(cfg.seed, kDistractorStream, frames.size()));
      FrameSpec f;
      f.group_distance_m = d;
      f.continues_previous = false;  // independent snapshots
      // Draw viewpoints until no distractor touches an LED (the pipeline should then find a
      // fix); after a few tries keep the last one, truth then says fix_expected = false.
      for (int attempt = 0; attempt < 30; ++attempt) {
        const Eigen::Vector3d eye = randomEye(rng, d, az_max);
        const Attitude att = randomAttitude(rng, 15.0 * kDeg);
        f.world_from_camera = aimAtLeds(renderer, eye, att, marginPx(renderer, d));
        if (renderer.truth(f.world_from_camera, scene).fix_expected) break;
      }
      if (frames.size() % kFlashEvery == kFlashEvery / 2) f.flash_dn = kFlashDn;
      frames.push_back(f);
    }
  }
  return frames;
}

}  // namespace irpos::sim
