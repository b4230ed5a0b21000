#include "irpos/body/ned.hpp"

namespace irpos::body {

Eigen::Matrix3d nedFromEnu() {
  Eigen::Matrix3d m;
  m << 0, 1, 0,  //
      1, 0, 0,   //
      0, 0, -1;
  return m;
}

Eigen::Matrix3d frdFromFlu() {
  return Eigen::Vector3d(1, -1, -1).asDiagonal();
}

Eigen::Vector3d enuToNed(const Eigen::Vector3d& v) {
  return nedFromEnu() * v;
}

Eigen::Quaterniond enuFluToNedFrd(const Eigen::Quaterniond& world_from_body) {
  const Eigen::Matrix3d r =
      nedFromEnu() * world_from_body.normalized().toRotationMatrix() * frdFromFlu();
  return Eigen::Quaterniond(r).normalized();
}

Eigen::Matrix3d enuToNed(const Eigen::Matrix3d& cov) {
  return nedFromEnu() * cov * nedFromEnu().transpose();
}

Eigen::Vector3d fluToFrd(const Eigen::Vector3d& v) {
  return frdFromFlu() * v;
}

}  // namespace irpos::body
