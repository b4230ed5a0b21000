// ENU/FLU (ROS, REP-103) -> NED/FRD (PX4, MAVLink): the one place irpos converts.
//
// World: NED x = ENU y, NED y = ENU x, NED z = -ENU z (a reflection-free swap: R_ned_enu is
// symmetric, det +1). Body: FRD x = FLU x, FRD y = -FLU y, FRD z = -FLU z. When the world's y axis
// is not true north the result is a world-fixed FRD frame with arbitrary heading (PX4
// POSE_FRAME_FRD), the same numbers.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace irpos::body {

// R_ned_enu: maps ENU coordinates to NED coordinates (its own inverse).
Eigen::Matrix3d nedFromEnu();
// R_frd_flu: maps FLU body coordinates to FRD (its own inverse).
Eigen::Matrix3d frdFromFlu();

// A point or a vector (position, world velocity) from ENU to NED.
Eigen::Vector3d enuToNed(const Eigen::Vector3d& v);
// world_from_body (ENU, FLU) -> world_from_body (NED, FRD): R_ned_enu R R_flu_frd.
Eigen::Quaterniond enuFluToNedFrd(const Eigen::Quaterniond& world_from_body);
// A 3x3 covariance of a world vector (position, velocity, rotation about the world axes).
Eigen::Matrix3d enuToNed(const Eigen::Matrix3d& cov);
// A body-frame vector (velocity in the body, angular rate) from FLU to FRD.
Eigen::Vector3d fluToFrd(const Eigen::Vector3d& v);

}  // namespace irpos::body
