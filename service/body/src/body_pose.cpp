#include "irpos/body/body_pose.hpp"

namespace irpos::body {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(),  //
      a.z(), 0, -a.x(),   //
      -a.y(), a.x(), 0;
  return s;
}

}  // namespace

BodyPose bodyPose(const vision::Fix& fix, const Mounting& mounting,
                  const std::optional<Eigen::Matrix3d>& orientation_cov_rad2) {
  const vision::Pose world_from_camera{fix.orientation.normalized(), fix.position_m};
  const vision::Pose world_from_body = world_from_camera * mounting.body_from_camera.inverse();
  BodyPose out;
  out.position_m = world_from_body.translation;
  out.orientation = world_from_body.rotation.normalized();
  out.covariance.topLeftCorner<3, 3>() = fix.position_cov_m2;
  if (orientation_cov_rad2) {
    const Eigen::Matrix3d& s = *orientation_cov_rad2;
    const Eigen::Matrix3d j = skew(out.orientation * mounting.body_from_camera.translation);
    out.covariance.topLeftCorner<3, 3>() += j * s * j.transpose();
    out.covariance.topRightCorner<3, 3>() = j * s;
    out.covariance.bottomLeftCorner<3, 3>() = (j * s).transpose();
    out.covariance.bottomRightCorner<3, 3>() = s;
    out.orientation_covariance_known = true;
  } else {
    out.covariance.bottomRightCorner<3, 3>() =
        Eigen::Matrix3d::Identity() * kUnknownOrientationVariance;
  }
  return out;
}

}  // namespace irpos::body
