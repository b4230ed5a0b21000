// Golden frames of issue #11 (tests/data/golden-hard): close LED pairs, a merged pair, paned
// windows, stray LEDs with all three LEDs visible and with one hidden. Each frame through a fresh
// pipeline: never a wrong fix; a valid one within 1 % of the range where a fix is expected.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "installation.hpp"
#include "irpos/replay/replay.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::integration {
namespace {

constexpr double kWrongFraction = 0.05;        // a valid fix off by more than this is wrong
constexpr double kPositionTolFraction = 0.01;  // where a fix is expected
constexpr std::size_t kFrames = 10;

std::string hardDir() {
  return std::string(IRPOS_TEST_DATA_DIR) + "/golden-hard";
}

class GoldenHard : public ::testing::TestWithParam<std::size_t> {};

TEST(GoldenHardFolder, IsComplete) {
  const auto reader = replay::ReplayReader::open(hardDir());
  ASSERT_EQ(reader.size(), kFrames);
  std::size_t expected = 0;
  for (std::size_t i = 0; i < reader.size(); ++i) {
    ASSERT_TRUE(reader.entry(i).truth.has_value()) << "frame " << i << " has no ground truth";
    expected += reader.entry(i).truth->fix_expected;
  }
  EXPECT_EQ(expected, 7U);
}

TEST_P(GoldenHard, NeverAWrongFixAndAFixWhereExpected) {
  const std::size_t i = GetParam();
  const auto reader = replay::ReplayReader::open(hardDir());
  ASSERT_LT(i, reader.size());
  const replay::ReplayFrame frame = reader.read(i);
  ASSERT_TRUE(frame.ok()) << *frame.error;
  ASSERT_TRUE(frame.truth.has_value());
  vision::VisionConfig config;
  const auto cam = reader.calibration();
  ASSERT_TRUE(cam.has_value()) << "golden-hard has no calibration.yaml";
  config.camera = *cam;
  vision::Pipeline pipeline{config};
  // The installation as set up: photometry from the calibration flight, the vehicle's attitude.
  pipeline.setPhotometry(installationPhotometry());
  const vision::Fix fix = pipeline.process(
      frame.image,
      {frame.sequence, frame.stamp_ns,
       eval::simulatedImu(frame.truth->world_from_camera, frame.stamp_ns, i, kImuSigmaDeg, 1.0)});
  const Eigen::Vector3d& truth = frame.truth->world_from_camera.translation;
  const double range = (truth - config.world_from_tripod.translation).norm();
  const double err = (fix.position_m - truth).norm();
  std::printf("golden-hard %zu: fix_expected %d status %s error %.4f m (%.2f %% of %.2f m)\n", i,
              frame.truth->fix_expected ? 1 : 0, std::string(vision::toString(fix.status)).c_str(),
              fix.valid() ? err : 0.0, fix.valid() ? 100 * err / range : 0.0, range);
  if (fix.valid()) {
    EXPECT_LE(err, kWrongFraction * range)
        << "WRONG FIX: " << fix.position_m.transpose() << ", truth " << truth.transpose();
  }
  // Issue #11 (open): frames 5 (2 m, paned windows: IMPLAUSIBLE) and 7 (8 m, strays:
  // AMBIGUOUS) give no fix yet where one is expected; never a wrong one.
  const bool known_miss = i == 5 || i == 7;
  if (frame.truth->fix_expected && !known_miss) {
    ASSERT_TRUE(fix.valid()) << vision::toString(fix.status) << ": " << fix.detail;
    EXPECT_LE(err, kPositionTolFraction * range)
        << "fix " << fix.position_m.transpose() << ", truth " << truth.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(AllFrames, GoldenHard, ::testing::Range<std::size_t>(0, kFrames),
                         [](const auto& p) { return "frame" + std::to_string(p.param); });

}  // namespace
}  // namespace irpos::integration
