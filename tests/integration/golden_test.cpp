// Golden frames: six stored simulator frames (tests/data/golden) through a fresh pipeline each,
// checked against the exact LED pixels (expected.csv) and the camera pose (frames.csv).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <opencv2/core.hpp>

#include "irpos/replay/replay.hpp"
#include "irpos/vision/pipeline.hpp"
#include "support.hpp"

namespace irpos::integration {
namespace {

// Centroid vs the exact projected LED centre. Measured: 0.025-0.046 px per frame (worst frame 0,
// 2 m); a plain iterated, background-subtracted window centroid gets 0.002-0.054 px on the same
// frames, so 0.05 px is about what the noisy frames allow.
constexpr double kPixelTolPx = 0.05;
constexpr double kPositionTolFraction = 0.01;  // of the range
constexpr double kOrientationTolDeg = 0.5;

class Golden : public ::testing::Test {
 protected:
  void SetUp() override {
    reader_ = std::make_unique<replay::ReplayReader>(replay::ReplayReader::open(goldenDir()));
    expected_ = readExpected(goldenDir() + "/expected.csv");
    const auto cam = reader_->calibration();
    ASSERT_TRUE(cam.has_value()) << "golden folder has no calibration.yaml";
    config_.camera = *cam;
  }
  std::unique_ptr<replay::ReplayReader> reader_;
  std::vector<ExpectedRow> expected_;
  vision::VisionConfig config_;
};

TEST_F(Golden, FolderIsComplete) {
  EXPECT_EQ(reader_->size(), 6U);
  ASSERT_EQ(expected_.size(), reader_->size());
  for (std::size_t i = 0; i < reader_->size(); ++i) {
    EXPECT_EQ(expected_[i].sequence, reader_->entry(i).sequence);
    ASSERT_TRUE(reader_->entry(i).truth.has_value()) << "frame " << i << " has no ground truth";
    EXPECT_TRUE(reader_->entry(i).truth->fix_expected);
    EXPECT_TRUE(expected_[i].fix_expected);
    // The two ground truths agree on the range.
    EXPECT_NEAR(reader_->entry(i).truth->world_from_camera.translation.norm(), expected_[i].range_m,
                1e-9);
  }
  EXPECT_EQ(config_.camera.width_px, 752);
  EXPECT_EQ(config_.camera.height_px, 480);
}

class GoldenFrame : public Golden, public ::testing::WithParamInterface<std::size_t> {};

TEST_P(GoldenFrame, GivesTheExpectedFix) {
  const std::size_t i = GetParam();
  ASSERT_EQ(expected_.size(), reader_->size());
  ASSERT_LT(i, reader_->size());
  SCOPED_TRACE("golden frame " + std::to_string(i) + " (" + expected_[i].scenario + ")");
  const replay::ReplayFrame frame = reader_->read(i);
  ASSERT_TRUE(frame.ok()) << *frame.error;
  ASSERT_TRUE(frame.truth.has_value());

  vision::Pipeline pipeline{config_};
  const vision::Fix fix = pipeline.process(frame.image, {frame.sequence, frame.stamp_ns});
  ASSERT_EQ(fix.status, vision::FixStatus::Ok)
      << vision::toString(fix.status) << ": " << fix.detail;

  double worst_px = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const cv::Point2d d = fix.image_points_px[k] - expected_[i].led_px[k];
    const double err = std::hypot(d.x, d.y);
    worst_px = std::max(worst_px, err);
    EXPECT_LT(err, kPixelTolPx) << "LED "
                                << "ABC"[k] << " at (" << fix.image_points_px[k].x << ", "
                                << fix.image_points_px[k].y << "), expected ("
                                << expected_[i].led_px[k].x << ", " << expected_[i].led_px[k].y
                                << ")";
  }
  const vision::Pose& truth = frame.truth->world_from_camera;
  const double range = truth.translation.norm();
  const double pos_err = (fix.position_m - truth.translation).norm();
  EXPECT_LT(pos_err, kPositionTolFraction * range)
      << "fix " << fix.position_m.transpose() << ", truth " << truth.translation.transpose();
  const double rot_err = angleDeg(fix.orientation, truth.rotation);
  EXPECT_LT(rot_err, kOrientationTolDeg);
  EXPECT_NEAR(fix.range_m, range, kPositionTolFraction * range);
  std::printf(
      "golden %zu %-14s range %5.2f m: centroid err max %.4f px, position err %.4f m "
      "(%.3f %%), orientation err %.4f deg\n",
      i, expected_[i].scenario.c_str(), range, worst_px, pos_err, 100 * pos_err / range, rot_err);
}

INSTANTIATE_TEST_SUITE_P(AllFrames, GoldenFrame, ::testing::Range<std::size_t>(0, 6),
                         [](const auto& p) { return "frame" + std::to_string(p.param); });

// Colour input is converted: the same frame as BGR gives the same fix as mono.
TEST_F(Golden, BgrFrameGivesTheSameFix) {
  const replay::ReplayFrame frame = reader_->read(1);
  ASSERT_TRUE(frame.ok()) << *frame.error;
  cv::Mat bgr;
  cv::Mat channels[] = {frame.image, frame.image, frame.image};
  cv::merge(channels, 3, bgr);
  vision::Pipeline mono{config_}, colour{config_};
  const vision::Fix a = mono.process(frame.image, {frame.sequence, frame.stamp_ns});
  const vision::Fix b = colour.process(bgr, {frame.sequence, frame.stamp_ns});
  ASSERT_EQ(a.status, vision::FixStatus::Ok) << a.detail;
  ASSERT_EQ(b.status, vision::FixStatus::Ok) << b.detail;
  EXPECT_LT((a.position_m - b.position_m).norm(), 1e-9);
}

}  // namespace
}  // namespace irpos::integration
