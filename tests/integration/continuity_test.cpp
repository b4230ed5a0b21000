// A pipeline that carries its last fix into an unrelated scene must not be led into a wrong fix:
// the golden frames are snapshots of different poses, fed here as one 60 fps sequence (as a
// replay that claims continuity would). Each frame may be rejected (too fast since the last
// fix), but a valid fix must be a right one.
#include <gtest/gtest.h>

#include "irpos/replay/replay.hpp"
#include "irpos/vision/pipeline.hpp"
#include "support.hpp"

namespace irpos::integration {
namespace {

TEST(Continuity, SceneJumpsNeverGiveAWrongFix) {
  const auto reader = replay::ReplayReader::open(goldenDir());
  vision::VisionConfig config;
  config.camera = reader.calibration().value();
  vision::Pipeline pipeline{config};
  int valid = 0;
  // Twice round, in both orders, so that every frame follows a different scene at least once.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < reader.size(); ++i) order.push_back(i);
  for (std::size_t i = reader.size(); i-- > 0;) order.push_back(i);
  std::int64_t stamp = 0;
  for (const std::size_t i : order) {
    const replay::ReplayFrame f = reader.read(i);
    ASSERT_TRUE(f.ok()) << *f.error;
    const vision::Fix fix = pipeline.process(f.image, {f.sequence, stamp});
    stamp += 16'666'667;
    if (!fix.valid()) continue;
    ++valid;
    const Eigen::Vector3d truth = f.truth->world_from_camera.translation;
    EXPECT_LT((fix.position_m - truth).norm(), 0.05 * truth.norm())
        << "frame " << i << ": a wrong fix after a scene jump";
  }
  // The first frame has nothing to carry over: it must be fixed.
  EXPECT_GE(valid, 1);
}

TEST(Continuity, IndependentSnapshotsAllFix) {
  // The same frames with the pipeline restarted each time (irpos-eval --independent).
  const auto reader = replay::ReplayReader::open(goldenDir());
  vision::VisionConfig config;
  config.camera = reader.calibration().value();
  vision::Pipeline pipeline{config};
  for (std::size_t i = 0; i < reader.size(); ++i) {
    pipeline.reset();
    const replay::ReplayFrame f = reader.read(i);
    const vision::Fix fix = pipeline.process(f.image, {f.sequence, f.stamp_ns});
    EXPECT_TRUE(fix.valid()) << "frame " << i << ": " << fix.detail;
  }
}

}  // namespace
}  // namespace irpos::integration
