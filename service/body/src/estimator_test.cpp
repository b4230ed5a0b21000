#include "irpos/body/estimator.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace irpos::body {
namespace {

constexpr std::int64_t kFrameNs = 16'666'667;  // 60 fps

EstimatorParams offsetMounting() {
  EstimatorParams p;
  p.mounting.body_from_camera = {bodyFromCameraRpy({0, 20, 0}), {0.12, 0, -0.05}};
  return p;
}

// The camera fix of a body at `position` facing world +y (yaw 90), frame `i`.
vision::Fix fixAt(const EstimatorParams& p, const Eigen::Vector3d& position, std::int64_t i,
                  vision::FixStatus status = vision::FixStatus::Ok) {
  const vision::Pose body{
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ())),
      position};
  const vision::Pose cam = body * p.mounting.body_from_camera;
  vision::Fix f;
  f.status = status;
  f.sequence = static_cast<std::uint64_t>(i);
  f.stamp_ns = i * kFrameNs;
  f.position_m = cam.translation;
  f.orientation = cam.rotation;
  f.position_cov_m2 = Eigen::Matrix3d::Identity() * 1e-4;
  f.residual_px = 0.3;
  return f;
}

TEST(BodyEstimator, ThePublishedPositionIsTheRawFixNotSmoothed) {
  const EstimatorParams p = offsetMounting();
  BodyEstimator e(p);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.01);  // as the fixes' covariance says
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d noisy(2 + n(rng), 1 + n(rng), 1 + n(rng));
    const BodyEstimate b = e.update(fixAt(p, noisy, i));
    ASSERT_LT((b.pose.position_m - noisy).norm(), 1e-12) << i;
    EXPECT_EQ(b.frame_sequence, static_cast<std::uint64_t>(i));
    if (i == 0 || i >= 20) {
      EXPECT_EQ(b.velocity_valid, i >= 20) << i;  // once its sigma is small
    }
    EXPECT_GE(b.quality, 0);
  }
}

TEST(BodyEstimator, VelocityIsInTheWorldAndTurnedIntoTheBodyOnRequest) {
  const EstimatorParams p = offsetMounting();
  BodyEstimator e(p);
  BodyEstimate b;
  for (int i = 0; i < 120; ++i) {
    b = e.update(fixAt(p, Eigen::Vector3d(0, 1.5, 0) * (i * kFrameNs * 1e-9), i));
  }
  EXPECT_LT((b.velocity_mps - Eigen::Vector3d(0, 1.5, 0)).norm(), 1e-3) << b.velocity_mps;
  // The body faces world +y: the motion is straight ahead.
  EXPECT_LT((b.velocityInBody() - Eigen::Vector3d(1.5, 0, 0)).norm(), 1e-3);
  const Eigen::Matrix3d cb = b.velocityCovInBody();
  EXPECT_NEAR(cb(0, 0), b.velocity_cov(1, 1), 1e-15);
  EXPECT_NEAR(cb(1, 1), b.velocity_cov(0, 0), 1e-15);
}

TEST(BodyEstimator, InvalidFramesHaveNoQualityNorVelocityAndDoNotRestart) {
  const EstimatorParams p = offsetMounting();
  BodyEstimator e(p);
  for (int i = 0; i < 29; ++i) e.update(fixAt(p, {1, 1, 1}, i));
  ASSERT_TRUE(e.update(fixAt(p, {1, 1, 1}, 29)).velocity_valid);  // its sigma is small by now
  const BodyEstimate lost = e.update(fixAt(p, {1, 1, 1}, 30, vision::FixStatus::NoTriplet));
  EXPECT_FALSE(lost.valid());
  EXPECT_EQ(lost.quality, kInvalidQuality);
  EXPECT_FALSE(lost.velocity_valid);
  const BodyEstimate back = e.update(fixAt(p, {1, 1, 1}, 31));  // 33 ms later: the same track
  EXPECT_TRUE(back.velocity_valid);
  EXPECT_EQ(back.reset_counter, 0);
}

TEST(BodyEstimator, ResetCounterCountsEveryRestart) {
  const EstimatorParams p = offsetMounting();
  BodyEstimator e(p);
  std::int64_t i = 0;
  EXPECT_EQ(e.update(fixAt(p, {1, 1, 1}, i++)).reset_counter, 0);  // first start
  EXPECT_EQ(e.update(fixAt(p, {1, 1, 1}, i++)).reset_counter, 0);
  i += 60;  // 1 s without a fix
  BodyEstimate b = e.update(fixAt(p, {1, 1, 1}, i++));
  EXPECT_EQ(b.restart, Restart::Stale);
  EXPECT_EQ(b.reset_counter, 1);
  e.update(fixAt(p, {1, 1, 1}, i++));
  b = e.update(fixAt(p, {3, 1, 1}, i++));  // 2 m in one frame
  EXPECT_EQ(b.restart, Restart::Jump);
  EXPECT_EQ(b.reset_counter, 2);
  b = e.update(fixAt(p, {3, 1, 1}, i++), /*discontinuity=*/true);
  EXPECT_EQ(b.restart, Restart::Told);
  EXPECT_EQ(b.reset_counter, 3);
  EXPECT_FALSE(b.velocity_valid);
}

TEST(BodyEstimator, ResetCounterWrapsAt256) {
  const EstimatorParams p = offsetMounting();
  BodyEstimator e(p);
  BodyEstimate b;
  for (int k = 0; k <= 256; ++k) b = e.update(fixAt(p, {1, 1, 1}, k), true);
  EXPECT_EQ(b.reset_counter, 0);  // 256 restarts
}

}  // namespace
}  // namespace irpos::body
