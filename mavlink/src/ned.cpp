#include "irpos/mavlink/ned.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace irpos::mavlink {

Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

NedState toNed(const BodySample& s) {
  const Eigen::Matrix3d a = nedFromEnu();
  const Eigen::Matrix3d r_enu_flu = s.world_from_body.normalized().toRotationMatrix();
  const Eigen::Matrix3d r = a * r_enu_flu * frdFromFlu().transpose();  // FRD -> NED

  NedState out;
  out.position = a * s.position_enu;
  out.ned_from_frd = Eigen::Quaterniond(r).normalized();
  if (out.ned_from_frd.w() < 0) out.ned_from_frd.coeffs() *= -1;  // one sign for each attitude
  out.rpy = rollPitchYaw(r);

  // Pose covariance: position and world rotation angles are both world vectors, turned by the
  // same proper rotation ENU -> NED; the rotation angles then become Euler angle errors through
  // the inverse of the Euler-rate matrix (world angular velocity = E(rpy) * d(rpy)/dt).
  const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> c_enu(
      s.pose_covariance.data());
  Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Zero();
  j.topLeftCorner<3, 3>() = a;
  const double cp = std::cos(out.rpy.y()), sp = std::sin(out.rpy.y());
  const double cy = std::cos(out.rpy.z()), sy = std::sin(out.rpy.z());
  Eigen::Matrix3d e;
  e << cy * cp, -sy, 0, sy * cp, cy, 0, -sp, 0, 1;
  if (std::abs(cp) > 1e-6) {
    j.bottomRightCorner<3, 3>() = e.inverse() * a;
    out.pose_covariance = j * c_enu * j.transpose();
  } else {  // gimbal lock: roll and yaw errors are not separable
    j.bottomRightCorner<3, 3>().setZero();
    out.pose_covariance = j * c_enu * j.transpose();
    out.pose_covariance.bottomRows<3>().setConstant(std::numeric_limits<double>::quiet_NaN());
    out.pose_covariance.rightCols<3>().setConstant(std::numeric_limits<double>::quiet_NaN());
  }

  // Velocity: world ENU -> world NED -> body FRD.
  const Eigen::Matrix3d body_from_enu = r.transpose() * a;
  out.velocity_body = body_from_enu * s.velocity_enu;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> v_enu(
      s.velocity_covariance.data());
  out.velocity_covariance = body_from_enu * v_enu * body_from_enu.transpose();
  return out;
}

std::array<float, 21> upperTriangle(const Eigen::Matrix<double, 6, 6>& m) {
  std::array<float, 21> out{};
  std::size_t k = 0;
  for (int row = 0; row < 6; ++row) {
    for (int col = row; col < 6; ++col) out[k++] = static_cast<float>(m(row, col));
  }
  return out;
}

}  // namespace irpos::mavlink
