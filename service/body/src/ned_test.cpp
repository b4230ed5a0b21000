#include "irpos/body/ned.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace irpos::body {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond rpy(double roll_deg, double pitch_deg, double yaw_deg) {
  return Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX());
}

// Both conventions use R = Rz(yaw) Ry(pitch) Rx(roll) about their own axes; only the signs and
// the heading reference differ.
void expectSame(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  EXPECT_LT(a.angularDistance(b), 1e-12)
      << a.coeffs().transpose() << " vs " << b.coeffs().transpose();
}

TEST(Ned, PositionAndVelocitySwapXYAndFlipZ) {
  EXPECT_EQ(enuToNed(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(2, 1, -3));
  EXPECT_EQ(fluToFrd(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(1, -2, -3));
}

TEST(Ned, FacingNorthIsYawZero) {
  expectSame(enuFluToNedFrd(rpy(0, 0, 90)), Eigen::Quaterniond::Identity());
}

TEST(Ned, FacingEastIsYawNinety) {
  expectSame(enuFluToNedFrd(rpy(0, 0, 0)), rpy(0, 0, 90));
}

TEST(Ned, FacingWestIsYawMinusNinety) {
  expectSame(enuFluToNedFrd(rpy(0, 0, 180)), rpy(0, 0, -90));
}

TEST(Ned, NoseUpIsPositivePitch) {
  // FLU: nose up turns x towards +z, a negative rotation about y (left). FRD: positive about y
  // (right). Facing north so the heading is 0 in both.
  const Eigen::Quaterniond q = enuFluToNedFrd(rpy(0, -10, 90));
  expectSame(q, rpy(0, 10, 0));
  EXPECT_NEAR((q * Eigen::Vector3d::UnitX()).z(), -std::sin(10 * kDeg), 1e-12);  // nose: up
}

TEST(Ned, RightWingDownIsPositiveRollInBoth) {
  const Eigen::Quaterniond q = enuFluToNedFrd(rpy(15, 0, 90));
  expectSame(q, rpy(15, 0, 0));
  EXPECT_GT((q * Eigen::Vector3d::UnitY()).z(), 0);  // FRD y (right wing) points down (+z NED)
}

TEST(Ned, CombinedAttitudeKeepsEveryAxis) {
  const Eigen::Quaterniond enu = rpy(7, -12, 33);
  const Eigen::Quaterniond ned = enuFluToNedFrd(enu);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis_flu = Eigen::Vector3d::Unit(k);
    // The same physical axis, written in each convention, must land on the same world direction.
    EXPECT_LT((enuToNed(Eigen::Vector3d(enu * axis_flu)) - ned * fluToFrd(axis_flu)).norm(), 1e-12);
  }
}

TEST(Ned, CovarianceSwapsItsAxes) {
  Eigen::Matrix3d c;
  c << 1, 0.1, 0.2,  //
      0.1, 2, 0.3,   //
      0.2, 0.3, 3;
  const Eigen::Matrix3d n = enuToNed(c);
  EXPECT_DOUBLE_EQ(n(0, 0), 2);
  EXPECT_DOUBLE_EQ(n(1, 1), 1);
  EXPECT_DOUBLE_EQ(n(2, 2), 3);
  EXPECT_DOUBLE_EQ(n(0, 1), 0.1);
  EXPECT_DOUBLE_EQ(n(0, 2), -0.3);  // north-down = -(y, z) of ENU
  EXPECT_DOUBLE_EQ(n(1, 2), -0.2);
}

}  // namespace
}  // namespace irpos::body
