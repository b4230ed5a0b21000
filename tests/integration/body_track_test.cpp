// irpos-eval's body figures (BodyTrack): the range limit counts only the frames within it, the
// velocity error is against the truth's central difference, and frames without a valid velocity
// are counted apart. Synthetic fixes, so the expected counts are known.
#include "body_track.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace irpos::eval {
namespace {

constexpr std::int64_t kFrameNs = 16'666'667;  // 60 fps

// Frame i of a camera flying along world x at 1 m/s; its fix off by `error_m` in y.
void addFrame(BodyTrack& track, std::size_t i, double range_m, double error_m) {
  const double t = static_cast<double>(i) * kFrameNs * 1e-9;
  FrameSample s;
  s.info = {i, static_cast<std::int64_t>(i) * kFrameNs};
  s.world_from_camera = vision::Pose{body::forwardLookingCamera(), {t, 0, 1}};
  vision::Fix fix;
  fix.status = vision::FixStatus::Ok;
  fix.sequence = i;
  fix.stamp_ns = s.info.stamp_ns;
  fix.position_m = s.world_from_camera->translation + Eigen::Vector3d(0, error_m, 0);
  fix.orientation = s.world_from_camera->rotation;
  fix.position_cov_m2 = Eigen::Matrix3d::Identity() * 1e-4;
  track.add(i, s, fix, range_m);
}

TEST(BodyTrack, TheRangeLimitCountsOnlyTheFramesWithinIt) {
  BodyTrack track{body::EstimatorParams{}};
  // 300 frames near (5 m) with exact fixes, then 300 far (10 m) whose fixes alternate by 2 cm.
  for (std::size_t i = 0; i < 600; ++i) {
    const bool far = i >= 300;
    addFrame(track, i, far ? 10.0 : 5.0, far ? ((i % 2) ? 0.02 : -0.02) : 0.0);
  }
  const BodyFigures all = track.figures().at(0);
  const BodyFigures near = track.figures(8).at(0);
  EXPECT_EQ(near.max_range_m, 8);
  EXPECT_EQ(all.max_range_m, 0);
  // Near: each of the 300 frames either has a valid velocity (all of those have both neighbours)
  // or not (the track's first ones, frame 0 among them); the far frames add 299 valid ones (the
  // last has no neighbour after).
  EXPECT_EQ(near.velocity_frames + near.velocity_invalid_frames, 300u);
  EXPECT_GT(near.velocity_invalid_frames, 0u) << "a track's first velocity is not valid";
  EXPECT_EQ(all.velocity_frames, near.velocity_frames + 299);
  EXPECT_LT(near.velocity_rms_mps, 0.05);
  EXPECT_GT(all.velocity_rms_mps, 2 * near.velocity_rms_mps) << "the far frames are noisier";
  EXPECT_LT(near.position_rms_m, 1e-9);
  EXPECT_NEAR(all.position_rms_m, 0.02 / std::sqrt(2.0), 1e-9);
  EXPECT_GT(near.velocity_nees, 0);
  EXPECT_EQ(all.restarts, 0u);
}

TEST(BodyTrack, FramesOfUnknownRangeDoNotCountUnderALimit) {
  BodyTrack track{body::EstimatorParams{}};
  for (std::size_t i = 0; i < 100; ++i) {
    FrameSample s;
    s.info = {i, static_cast<std::int64_t>(i) * kFrameNs};
    s.world_from_camera = vision::Pose{body::forwardLookingCamera(), {0, 0, 1}};
    vision::Fix fix;
    fix.status = vision::FixStatus::Ok;
    fix.stamp_ns = s.info.stamp_ns;
    fix.position_m = s.world_from_camera->translation;
    fix.orientation = s.world_from_camera->rotation;
    fix.position_cov_m2 = Eigen::Matrix3d::Identity() * 1e-4;
    track.add(i, s, fix, std::nullopt);
  }
  EXPECT_GT(track.figures().at(0).velocity_frames, 0u);
  EXPECT_EQ(track.figures(8).at(0).velocity_frames, 0u);
}

}  // namespace
}  // namespace irpos::eval
