// Camera poses for the scenarios: "look at the tripod" plus attitude perturbations, and shrinking
// a perturbation until the LEDs stay inside the image.
#pragma once

#include "irpos/vision/geometry.hpp"
#include "render.hpp"

namespace irpos::sim {

// Attitude perturbation of the camera, applied in the camera (optical) frame after "look at".
struct Attitude {
  double roll_rad = 0;   // about the optical axis (z), positive turns camera x towards y
  double pitch_rad = 0;  // about the camera x axis (right), positive looks down
  double yaw_rad = 0;    // about the camera y axis (down), positive looks right
};

// world_from_camera for an optical centre `eye` looking at `target` with world z up (no roll),
// then perturbed by `attitude`. `eye` must not be straight above or below `target`.
vision::Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                    const Attitude& attitude = {});

// Centroid of the three LEDs in the world frame: what a MAV centres its camera on.
Eigen::Vector3d ledCentroidWorld(const SimConfig& config);

// Looks at the LED centroid from `eye_tripod` (tripod frame) with the perturbation `attitude`,
// scaling its pitch and yaw down (1, 0.75, 0.5, 0.25, 0) until all three LEDs project at least
// `margin_px` inside the image. Roll is kept: it turns the image about its centre.
vision::Pose aimAtLeds(const Renderer& renderer, const Eigen::Vector3d& eye_tripod,
                       const Attitude& attitude, double margin_px);

// How far B lies from the nearer of A and C along the line A -> C, pixels; negative when B is not
// between them (very close, far off-axis viewpoints: B, 0.5 m nearer, leaves the A-C span).
double ledGapPx(const std::array<cv::Point2d, 3>& leds_px);

// True when all three LEDs project at least margin_px inside the image.
bool ledsInside(const Renderer& renderer, const vision::Pose& world_from_camera, double margin_px);

}  // namespace irpos::sim
