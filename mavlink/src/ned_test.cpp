// Known answers for ENU/FLU -> NED/FRD: poses whose NED attitude a pilot can tell at a glance.
#include "irpos/mavlink/ned.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace irpos::mavlink {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, axis));
}

// Body FLU in world ENU facing north: body x (forward) on world y (north): yaw +90° about up.
BodySample facing(double yaw_enu_deg, const Eigen::Quaterniond& body_tilt = {1, 0, 0, 0}) {
  BodySample s;
  s.world_from_body = about(Eigen::Vector3d::UnitZ(), yaw_enu_deg) * body_tilt;
  return s;
}

void expectRpyDeg(const NedState& n, double roll, double pitch, double yaw) {
  EXPECT_NEAR(n.rpy.x() / kDeg, roll, 1e-9);
  EXPECT_NEAR(n.rpy.y() / kDeg, pitch, 1e-9);
  EXPECT_NEAR(n.rpy.z() / kDeg, yaw, 1e-9);
}

TEST(Ned, PositionSwapsNorthEastAndFlipsUp) {
  BodySample s = facing(0);
  s.position_enu = {1, 2, 3};  // 1 m east, 2 m north, 3 m up
  const NedState n = toNed(s);
  EXPECT_EQ(n.position, Eigen::Vector3d(2, 1, -3));
}

TEST(Ned, FacingNorthIsYawZero) {
  const NedState n = toNed(facing(90));
  expectRpyDeg(n, 0, 0, 0);
  EXPECT_NEAR(n.ned_from_frd.w(), 1, 1e-12);
}

TEST(Ned, FacingEastIsYawPlus90) {
  const NedState n = toNed(facing(0));
  expectRpyDeg(n, 0, 0, 90);
  EXPECT_NEAR(n.ned_from_frd.w(), std::cos(45 * kDeg), 1e-12);
  EXPECT_NEAR(n.ned_from_frd.z(), std::sin(45 * kDeg), 1e-12);  // about down: clockwise from above
}

TEST(Ned, FacingWestIsYawMinus90) {
  expectRpyDeg(toNed(facing(180)), 0, 0, -90);
}

TEST(Ned, NoseUpIsPositivePitch) {
  // FLU: nose up is a negative rotation about y (left): +y turns x towards -z.
  const NedState n = toNed(facing(0, about(Eigen::Vector3d::UnitY(), -10)));
  expectRpyDeg(n, 0, 10, 90);
}

TEST(Ned, RightWingDownIsPositiveRoll) {
  // FLU: right wing down is left wing up, a positive rotation about x (forward).
  const NedState n = toNed(facing(90, about(Eigen::Vector3d::UnitX(), 20)));
  expectRpyDeg(n, 20, 0, 0);
}

TEST(Ned, VelocityIsInTheBodyFrame) {
  BodySample s = facing(90);   // facing north
  s.velocity_enu = {1, 2, 3};  // 1 m/s east, 2 north, 3 up
  const NedState n = toNed(s);
  EXPECT_NEAR(n.velocity_body.x(), 2, 1e-12);   // forward = north
  EXPECT_NEAR(n.velocity_body.y(), 1, 1e-12);   // right = east
  EXPECT_NEAR(n.velocity_body.z(), -3, 1e-12);  // down
}

TEST(Ned, PoseCovarianceFollowsTheAxes) {
  BodySample s = facing(90);  // north: roll is about north, pitch about east
  Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> c(s.pose_covariance.data());
  c.diagonal() << 1, 4, 9, 0.04, 0.09, 0.01;  // E N U, about E N U
  c(0, 1) = c(1, 0) = 0.5;                    // east-north
  c(0, 2) = c(2, 0) = 0.3;                    // east-up
  const NedState n = toNed(s);
  const auto& p = n.pose_covariance;
  EXPECT_NEAR(p(0, 0), 4, 1e-12);  // north
  EXPECT_NEAR(p(1, 1), 1, 1e-12);  // east
  EXPECT_NEAR(p(2, 2), 9, 1e-12);
  EXPECT_NEAR(p(0, 1), 0.5, 1e-12);
  EXPECT_NEAR(p(1, 2), -0.3, 1e-12);  // east-down = -(east-up)
  EXPECT_NEAR(p(3, 3), 0.09, 1e-12);  // roll: about north
  EXPECT_NEAR(p(4, 4), 0.04, 1e-12);  // pitch: about east
  EXPECT_NEAR(p(5, 5), 0.01, 1e-12);  // yaw
  EXPECT_TRUE(p.isApprox(p.transpose()));

  const NedState east = toNed([&] {
    BodySample e = s;
    e.world_from_body = about(Eigen::Vector3d::UnitZ(), 0);
    return e;
  }());
  EXPECT_NEAR(east.pose_covariance(3, 3), 0.04, 1e-12);  // roll: about east now
  EXPECT_NEAR(east.pose_covariance(4, 4), 0.09, 1e-12);
}

TEST(Ned, VelocityCovarianceTurnsWithTheBody) {
  BodySample s = facing(90);
  s.velocity_covariance = {0.01, 0, 0, 0, 0.04, 0, 0, 0, 0.09};  // E N U
  const NedState n = toNed(s);
  EXPECT_NEAR(n.velocity_covariance(0, 0), 0.04, 1e-12);  // forward = north
  EXPECT_NEAR(n.velocity_covariance(1, 1), 0.01, 1e-12);  // right = east
  EXPECT_NEAR(n.velocity_covariance(2, 2), 0.09, 1e-12);
}

TEST(Ned, AttitudeCovarianceUnknownAtGimbalLock) {
  BodySample s = facing(0, about(Eigen::Vector3d::UnitY(), -90));  // nose straight up
  s.pose_covariance[0] = 1;
  const NedState n = toNed(s);
  EXPECT_NEAR(n.pose_covariance(0, 0), 0, 1e-12);  // position still known (north variance 0)
  EXPECT_TRUE(std::isnan(n.pose_covariance(3, 3)));
}

TEST(Ned, UpperTriangleIsRowMajor) {
  Eigen::Matrix<double, 6, 6> m;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) m(r, c) = 10 * r + c;
  }
  const std::array<float, 21> t = upperTriangle(m);
  EXPECT_EQ(t[0], 0);
  EXPECT_EQ(t[5], 5);
  EXPECT_EQ(t[6], 11);  // row 1 starts on the diagonal
  EXPECT_EQ(t[11], 22);
  EXPECT_EQ(t[15], 33);
  EXPECT_EQ(t[18], 44);
  EXPECT_EQ(t[20], 55);
}

}  // namespace
}  // namespace irpos::mavlink
