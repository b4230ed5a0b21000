// ENU/FLU (REP-103, what irpos publishes) -> NED/FRD (what MAVLink flight controllers use), in
// one place: position, attitude, velocity (world -> body FRD, as ODOMETRY's child frame wants)
// and both covariances, the attitude's taken from world-frame rotation angles to the
// roll/pitch/yaw angles MAVLink's covariance states are.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "irpos/body/ned.hpp"
#include "irpos/mavlink/body_sample.hpp"

namespace irpos::mavlink {

// The axis swaps themselves are irpos_body's, the one place irpos converts ENU/FLU -> NED/FRD
// (the service's PX4 topic uses them too): world (e, n, u) -> (n, e, -u), body (f, l, u) ->
// (f, -l, -u).
using body::frdFromFlu;
using body::nedFromEnu;

// The body estimate in NED/FRD.
struct NedState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                // NED, m
  Eigen::Quaterniond ned_from_frd = Eigen::Quaterniond::Identity();  // attitude
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // ZYX Euler roll, pitch, yaw of ned_from_frd, rad
  // 6x6 of (x, y, z, roll, pitch, yaw), NED; NaN where unknown (the attitude's at pitch +-90°).
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();        // body FRD, m/s
  Eigen::Matrix3d velocity_covariance = Eigen::Matrix3d::Zero();  // body FRD, (m/s)^2
};

NedState toNed(const BodySample& s);

// ZYX Euler angles (roll about x, then pitch about y, then yaw about z, applied as
// R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation.
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& r);

// The upper-right triangle of a 6x6 matrix, row by row (21 values: MAVLink covariances).
std::array<float, 21> upperTriangle(const Eigen::Matrix<double, 6, 6>& m);

}  // namespace irpos::mavlink
