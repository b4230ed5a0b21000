#include "irpos/body/mounting.hpp"

#include <numbers>

namespace irpos::body {

Eigen::Quaterniond forwardLookingCamera() {
  Eigen::Matrix3d m;
  // Columns: optical x (right) = body -y, optical y (down) = body -z, optical z = body x.
  m << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return Eigen::Quaterniond(m);
}

Eigen::Quaterniond bodyFromCameraRpy(const Eigen::Vector3d& rpy_deg) {
  constexpr double kRad = std::numbers::pi / 180.0;
  const Eigen::Quaterniond mount = Eigen::AngleAxisd(rpy_deg.z() * kRad, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(rpy_deg.y() * kRad, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(rpy_deg.x() * kRad, Eigen::Vector3d::UnitX());
  return (mount * forwardLookingCamera()).normalized();
}

}  // namespace irpos::body
