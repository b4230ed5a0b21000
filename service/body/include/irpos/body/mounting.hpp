// How the camera sits on the vehicle: body_from_camera, the camera optical frame (x right, y down,
// z forward) in the body frame (REP-103 FLU: x forward, y left, z up).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "irpos/vision/geometry.hpp"

namespace irpos::body {

// The mounting at roll = pitch = yaw = 0: a level camera looking forward along body x, image x
// along body -y (right), image y along body -z (down). Its columns are the optical axes in FLU.
Eigen::Quaterniond forwardLookingCamera();

// body_from_camera from [roll, pitch, yaw] in degrees: R = Rz(yaw) Ry(pitch) Rx(roll), body axes,
// applied to forwardLookingCamera(). Pitch +30 turns the optical axis 30 deg down (about body
// +y), yaw +90 makes the camera look along body +y (left). The same convention as
// attitude.camera_from_body_rpy_deg.
Eigen::Quaterniond bodyFromCameraRpy(const Eigen::Vector3d& rpy_deg);

// The mounting as a rigid transform: rotation body_from_camera, translation the camera's optical
// centre in the body frame (metres).
struct Mounting {
  vision::Pose body_from_camera{forwardLookingCamera(), Eigen::Vector3d::Zero()};
};

}  // namespace irpos::body
