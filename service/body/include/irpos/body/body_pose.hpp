// The body pose of one camera fix: world_from_body = world_from_camera * camera_from_body, and its
// 6x6 covariance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "irpos/body/mounting.hpp"
#include "irpos/vision/fix.hpp"

namespace irpos::body {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Variance put on the orientation block when the orientation covariance is unknown, rad^2 (the
// robot_localization "do not trust" value; irpos/pose_cov uses the same, dds::convert.hpp).
inline constexpr double kUnknownOrientationVariance = 1e6;

struct BodyPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // body origin, world frame (ENU), m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world_from_body (FLU)
  // Row-major as ROS: (x, y, z, rotation about world X, Y, Z); m^2, rad^2, m*rad.
  Matrix6d covariance = Matrix6d::Zero();
  bool orientation_covariance_known = false;  // false: the orientation block is the marker above
};

// The body pose of `fix` (its pose fields; the caller decides whether the fix is valid).
//
// Covariance: a rotation error dtheta about the world axes (R' = exp([dtheta]x) R) is the same
// for the camera and the rigidly mounted body. It moves the body origin p_b = p_c - R_wb t (t: the
// camera offset in the body) by [a]x dtheta with a = R_wb t, the lever arm in the world. So
//   Cov(p_b) = Cov(p_c) + [a]x S [a]x^T,  Cov(p_b, theta) = [a]x S,  Cov(theta) = S
// with S the orientation covariance of the camera (world axes, rad^2). vision::Fix has none yet:
// without `orientation_cov_rad2` the position block is the camera's position covariance alone
// (the lever arm term is left out, not blown up by the "unknown" marker) and the orientation
// block is kUnknownOrientationVariance on the diagonal.
BodyPose bodyPose(const vision::Fix& fix, const Mounting& mounting,
                  const std::optional<Eigen::Matrix3d>& orientation_cov_rad2 = std::nullopt);

}  // namespace irpos::body
