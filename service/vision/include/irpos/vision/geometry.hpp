// Geometry shared by every stage: rigid poses and the LED tripod layout.
//
// Frames (REP-103 style, all right-handed, metres):
//  - tripod: origin at the tripod centre at LED height, x along the front arm into the flight
//    area, y to the left seen from the tripod, z up.
//  - world: the lab frame; the tripod's pose in it is configured (identity by default).
//  - camera (optical, OpenCV convention): x right in the image, y down, z along the optical axis.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace irpos::vision {

// A rigid transform `to_from_from`: maps a point given in frame `from` to frame `to`.
// For a camera pose world_from_camera, `translation` is the optical centre in world coordinates.
struct Pose {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         // metres

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Pose operator*(const Pose& o) const {
    return {rotation * o.rotation, rotation * o.translation + translation};
  }
  Pose inverse() const {
    const Eigen::Quaterniond r = rotation.conjugate();
    return {r, -(r * translation)};
  }
};

// Positions of the three LEDs in the tripod frame (metres).
// Seen from a camera in front of the tripod and upright (roll within +-90 deg), the image order
// left to right is A = right LED, B = front LED, C = left LED: B lies between A and C in the image.
struct LedLayout {
  Eigen::Vector3d right_m{0.0, -0.5, 0.0};  // LED on the right arm (seen from the tripod)
  Eigen::Vector3d front_m{0.5, 0.0, 0.0};   // LED on the front arm, towards the flight area
  Eigen::Vector3d left_m{0.0, 0.5, 0.0};    // LED on the left arm

  // The LEDs in image order A, B, C (see above).
  std::array<Eigen::Vector3d, 3> imageOrder() const { return {right_m, front_m, left_m}; }
};

}  // namespace irpos::vision
