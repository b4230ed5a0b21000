#include "irpos/body/body_pose.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace irpos::body {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond yaw(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ()));
}

// A valid fix of a camera mounted by `m` on a body at `world_from_body`.
vision::Fix fixOf(const vision::Pose& world_from_body, const Mounting& m) {
  const vision::Pose world_from_camera = world_from_body * m.body_from_camera;
  vision::Fix f;
  f.status = vision::FixStatus::Ok;
  f.position_m = world_from_camera.translation;
  f.orientation = world_from_camera.rotation;
  f.position_cov_m2 = Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal();
  return f;
}

TEST(BodyPose, DefaultMountingLevelForwardCameraIsALevelBodyAtTheCamera) {
  vision::Fix f;
  f.position_m = {1, 2, 3};
  f.orientation = forwardLookingCamera();  // camera looks along world x, level
  const BodyPose b = bodyPose(f, Mounting{});
  EXPECT_LT((b.position_m - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT(b.orientation.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
}

TEST(BodyPose, OffsetCameraOnABodyFacingWorldY) {
  // Camera 20 cm ahead and 10 cm below the body origin; the body faces world +y (yaw 90).
  Mounting m;
  m.body_from_camera.translation = {0.2, 0, -0.1};
  vision::Fix f;
  f.position_m = {4, 1, 1.5};
  f.orientation = yaw(90) * forwardLookingCamera();
  const BodyPose b = bodyPose(f, m);
  // Body x is world y, so the camera is 0.2 m further along world y and 0.1 m lower.
  EXPECT_LT((b.position_m - Eigen::Vector3d(4, 0.8, 1.6)).norm(), 1e-12) << b.position_m;
  EXPECT_LT(b.orientation.angularDistance(yaw(90)), 1e-12);
}

TEST(BodyPose, PitchedDownCameraGivesTheLevelBodyBack) {
  Mounting m;
  m.body_from_camera = {bodyFromCameraRpy({5, 30, -10}), {0.1, -0.05, 0.02}};
  const vision::Pose body{yaw(-35) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()), {3, -1, 2}};
  const BodyPose b = bodyPose(fixOf(body, m), m);
  EXPECT_LT((b.position_m - body.translation).norm(), 1e-12);
  EXPECT_LT(b.orientation.angularDistance(body.rotation), 1e-12);
}

TEST(BodyPose, WithoutOrientationCovarianceThePositionBlockIsTheFixes) {
  Mounting m;
  m.body_from_camera.translation = {0.3, 0, 0};
  const vision::Fix f = fixOf({}, m);
  const BodyPose b = bodyPose(f, m);
  EXPECT_FALSE(b.orientation_covariance_known);
  EXPECT_EQ(Eigen::Matrix3d(b.covariance.topLeftCorner<3, 3>()), f.position_cov_m2);
  EXPECT_EQ(Eigen::Matrix3d(b.covariance.bottomRightCorner<3, 3>()),
            Eigen::Matrix3d::Identity() * kUnknownOrientationVariance);
  EXPECT_TRUE((b.covariance.topRightCorner<3, 3>().isZero()));
}

TEST(BodyPose, YawUncertaintySwingsTheLeverArmSideways) {
  // Camera 0.2 m ahead of the body origin, body level facing world x: a yaw error of sigma moves
  // the body origin along world y by 0.2 sigma.
  Mounting m;
  m.body_from_camera.translation = {0.2, 0, 0};
  const vision::Fix f = fixOf({}, m);
  const double s2 = 0.01;  // rad^2
  const BodyPose b = bodyPose(f, m, Eigen::Vector3d(0, 0, s2).asDiagonal().toDenseMatrix());
  EXPECT_TRUE(b.orientation_covariance_known);
  EXPECT_NEAR(b.covariance(0, 0), f.position_cov_m2(0, 0), 1e-15);
  EXPECT_NEAR(b.covariance(1, 1), f.position_cov_m2(1, 1) + 0.04 * s2, 1e-15);
  EXPECT_NEAR(b.covariance(2, 2), f.position_cov_m2(2, 2), 1e-15);
  EXPECT_NEAR(b.covariance(5, 5), s2, 1e-15);
  // Yaw + : the camera swings left, the body origin (behind it) swings right (-y).
  EXPECT_NEAR(b.covariance(1, 5), -0.2 * s2, 1e-15);
  EXPECT_NEAR(b.covariance(5, 1), -0.2 * s2, 1e-15);
}

TEST(BodyPose, CovarianceJacobianMatchesAFiniteDifference) {
  Mounting m;
  m.body_from_camera = {bodyFromCameraRpy({0, 20, 0}), {0.15, -0.04, 0.07}};
  const vision::Pose body{yaw(60) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()), {2, 1, 1}};
  vision::Fix f = fixOf(body, m);
  const BodyPose b = bodyPose(f, m, Eigen::Matrix3d::Identity());
  // With S = I, the cross block is the Jacobian d p_b / d theta (world-axis rotation error).
  const Eigen::Matrix3d j = b.covariance.topRightCorner<3, 3>();
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    vision::Fix g = f;
    g.orientation = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k)) * f.orientation;
    const Eigen::Vector3d d = (bodyPose(g, m).position_m - b.position_m) / h;
    EXPECT_LT((d - j.col(k)).norm(), 1e-6) << k << ": " << d.transpose();
  }
}

}  // namespace
}  // namespace irpos::body
