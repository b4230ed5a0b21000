#include "irpos/body/mounting.hpp"

#include <gtest/gtest.h>

namespace irpos::body {
namespace {

void expectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_LT((a - b).norm(), 1e-12) << a.transpose() << " vs " << b.transpose();
}

TEST(Mounting, DefaultLooksForwardImageRightIsBodyRightImageDownIsBodyDown) {
  const Eigen::Quaterniond q = Mounting{}.body_from_camera.rotation;
  expectNear(q * Eigen::Vector3d::UnitZ(), {1, 0, 0});   // optical axis: body x
  expectNear(q * Eigen::Vector3d::UnitX(), {0, -1, 0});  // image right: body -y
  expectNear(q * Eigen::Vector3d::UnitY(), {0, 0, -1});  // image down: body -z
  expectNear(Mounting{}.body_from_camera.translation, {0, 0, 0});
  EXPECT_LT(q.angularDistance(bodyFromCameraRpy({0, 0, 0})), 1e-12);
}

TEST(Mounting, PitchThirtyLooksThirtyDegreesDown) {
  const Eigen::Quaterniond q = bodyFromCameraRpy({0, 30, 0});
  expectNear(q * Eigen::Vector3d::UnitZ(), {std::sqrt(3.0) / 2, 0, -0.5});
  expectNear(q * Eigen::Vector3d::UnitX(), {0, -1, 0});  // image right stays body right
}

TEST(Mounting, YawNinetyLooksLeft) {
  const Eigen::Quaterniond q = bodyFromCameraRpy({0, 0, 90});
  expectNear(q * Eigen::Vector3d::UnitZ(), {0, 1, 0});
  expectNear(q * Eigen::Vector3d::UnitX(), {1, 0, 0});  // image right: body forward
}

TEST(Mounting, RollNinetyTurnsImageRightToBodyDown) {
  const Eigen::Quaterniond q = bodyFromCameraRpy({90, 0, 0});
  expectNear(q * Eigen::Vector3d::UnitZ(), {1, 0, 0});
  expectNear(q * Eigen::Vector3d::UnitX(), {0, 0, -1});
  expectNear(q * Eigen::Vector3d::UnitY(), {0, 1, 0});
}

TEST(Mounting, PitchNinetyLooksStraightDown) {
  const Eigen::Quaterniond q = bodyFromCameraRpy({0, 90, 0});
  expectNear(q * Eigen::Vector3d::UnitZ(), {0, 0, -1});
  expectNear(q * Eigen::Vector3d::UnitY(), {-1, 0, 0});  // image down: body backwards
}

}  // namespace
}  // namespace irpos::body
