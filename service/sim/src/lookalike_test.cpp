#include "lookalike.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "camera_pose.hpp"

namespace irpos::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A stray that is LED C seen from another pose: turning camera and C about the line through A and
// B by theta leaves A and B where they are in the image, so (A, B, stray) is exactly the LED
// triple seen from the turned pose. Its brightness is what C has from there, times `brightness`.
struct Twin {
  Scene scene;
  vision::Pose camera;
};
Twin twin(const Renderer& r, double theta_rad, double brightness) {
  const SimConfig& cfg = r.config();
  const auto leds = cfg.leds.imageOrder();
  const Eigen::Vector3d a = leds[0], c = leds[2];
  const Eigen::Vector3d axis = (leds[1] - leds[0]).normalized();
  const Eigen::AngleAxisd turn(theta_rad, axis);
  Twin t;
  t.camera = lookAt({6.0, 0.3, 0.2}, ledCentroidWorld(cfg));
  const Eigen::Vector3d turned_eye = a + turn * (t.camera.translation - a);
  StrayLed s;
  s.position_m = a + turn.inverse() * (c - a);
  s.intensity = brightness * Eigen::Vector3d::UnitX().dot((turned_eye - c).normalized());
  t.scene.strays.push_back(s);
  return t;
}

TEST(LookAlike, AStrayThatIsTheLedTriangleFromALevelPoseIsMarked) {
  const Renderer r{SimConfig{}};
  const Twin t = twin(r, 12 * kDeg, 1.0);
  const ImageLights lights = r.imageLights(t.camera, t.scene);
  ASSERT_TRUE(lights.spots[kFirstStraySpot].has_value());
  ASSERT_TRUE(r.separable(lights, 2, kFirstStraySpot));  // two blobs, not one
  EXPECT_TRUE(strayLookAlike(r, lights));
  EXPECT_FALSE(r.truth(t.camera, t.scene).fix_expected);
  EXPECT_TRUE(r.truth(t.camera, Scene{}).fix_expected);  // without the stray: a fix
}

TEST(LookAlike, EvidenceTellsItApart) {
  const Renderer r{SimConfig{}};
  // Three times too bright for an LED at that distance.
  const Twin bright = twin(r, 12 * kDeg, 3.0);
  const ImageLights lights = r.imageLights(bright.camera, bright.scene);
  EXPECT_FALSE(strayLookAlike(r, lights));
  // A fix is then expected unless its larger blob merges with C's.
  EXPECT_EQ(r.truth(bright.camera, bright.scene).fix_expected,
            r.separable(lights, 2, kFirstStraySpot));
  // The pose it implies is far from level (turned by 50 deg).
  const Twin tilted = twin(r, 50 * kDeg, 1.0);
  EXPECT_FALSE(strayLookAlike(r, r.imageLights(tilted.camera, tilted.scene)));
}

}  // namespace
}  // namespace irpos::sim
