// Test helper: camera poses given by where the camera is and what it looks at, so a test states
// its scene and the rotation is built one way everywhere (OpenCV optical frame: z forward,
// x right, y down; world z up).
#pragma once

#include <Eigen/Geometry>

#include "irpos/vision/geometry.hpp"

namespace irpos::vision::testing {

// world_from_camera (or tripod_from_camera) for a camera at `eye` looking at `target`, upright
// (image right level, image down as close to world down as the view allows), then rolled about
// its optical axis by `roll_rad` and turned away from the target by `pan_rad` about its y axis.
inline Pose lookingAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      double roll_rad = 0, double pan_rad = 0) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // image right
  const Eigen::Vector3d y = z.cross(x);                                      // image down
  Eigen::Matrix3d r;
  r << x, y, z;
  const Eigen::Quaterniond q(r * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pan_rad, Eigen::Vector3d::UnitY()));
  return {q.normalized(), eye};
}

// The same, looking at the tripod's origin.
inline Pose lookingAtTripod(const Eigen::Vector3d& eye, double roll_rad = 0, double pan_rad = 0) {
  return lookingAt(eye, Eigen::Vector3d::Zero(), roll_rad, pan_rad);
}

}  // namespace irpos::vision::testing
