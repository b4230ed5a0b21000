// Several LED sets (issue #16) measured the way irpos-eval measures them: the site scenarios
// through vision::SitePipeline with the scenario's site map, flight volume and level-flight
// prior, the installation's photometry, no attitude, the vehicle body's filter over the fixes.
#include "irpos/vision/site.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "evaluation.hpp"
#include "installation.hpp"
#include "irpos/sim/scenario.hpp"

namespace irpos::integration {
namespace {

eval::Row evaluateSite(const std::string& name, std::uint64_t seed) {
  const sim::SiteSpec site = *sim::scenarioSite(name);
  vision::VisionConfig config;
  config.plausibility.volume_min_m = site.volume_min_m;
  config.plausibility.volume_max_m = site.volume_max_m;
  config.orientation.max_abs_roll_deg = site.max_abs_roll_deg;
  config.orientation.max_abs_pitch_deg = site.max_abs_pitch_deg;
  config.led_height_above_floor_m = 0;
  sim::SimConfig sim_config;
  sim_config.camera = config.camera;
  sim_config.seed = seed;
  const auto scenario = sim::makeScenario(name, sim_config);
  auto pipeline = std::make_shared<vision::SitePipeline>(config, site.map);
  pipeline->setPhotometry(installationPhotometry());
  const eval::Processor process = [pipeline](const cv::Mat& m, const vision::FrameInfo& info,
                                             bool restart) {
    if (restart) pipeline->reset();
    return pipeline->process(m, info);
  };
  eval::Options options;
  options.site = site.map;
  options.camera = config.camera;
  options.orientation = config.orientation;
  options.body = body::EstimatorParams{};
  // The published set's own pose, for the joint-vs-single-set figures.
  options.single_set_position = [pipeline](const vision::Fix& fix) {
    std::optional<Eigen::Vector3d> p;
    for (std::size_t k = 0; k < pipeline->site().sets.size(); ++k) {
      if (pipeline->site().sets[k].id == fix.led_set) p = pipeline->setResult(k).position_m;
    }
    return p;
  };
  const auto rows = eval::evaluate(*eval::simSource(*scenario), process, options);
  EXPECT_EQ(rows.size(), 1U);
  const eval::Row& r = rows.front();
  std::printf(
      "site seed %llu %-10s frames %zu expected %zu valid %zu wrong %zu identity %zu "
      "handovers %zu max_gap %zu max_jump %.4f m resets %zu joint %zu rms %.5f single %.5f\n",
      static_cast<unsigned long long>(seed), name.c_str(), r.frames, r.expected, r.valid, r.wrong,
      r.identity_errors.value_or(999), r.handover->handovers, r.handover->max_gap_frames,
      r.handover->max_jump_m, r.handover->resets.value_or(999), r.joint->frames, r.joint->rms_m,
      r.joint->single_set_rms_m);
  std::fflush(stdout);
  return r;
}

// Turning back and forth between a tripod and a mast whose views overlap: never a fix from the
// wrong set, no jump at a hand-over, and the targets: no hand-over losing more than one
// frame, no restart of the vehicle's filter at one. 12 frames lost at a hand-over and 2 filter
// restarts while the set coming into view had no track of its own (it took a mixed triple of
// both sets' LEDs, refused by the site, as its track); none since it follows the site fix
// (docs/vision.md, "Several LED sets", rule 0).
TEST(Sites, HandoverIsNeverWrongAndHeldToItsFigures) {
  const eval::Row r = evaluateSite("handover", 1);
  EXPECT_EQ(r.wrong, 0U);
  EXPECT_EQ(r.identity_errors, 0U);
  ASSERT_TRUE(r.handover);
  EXPECT_GE(r.handover->handovers, 6U);
  EXPECT_LT(r.handover->max_jump_m, 0.05);
  EXPECT_LE(r.handover->max_gap_frames, 1U);
  EXPECT_EQ(r.handover->resets, 0U);
  // 96.2 % before the ambiguity memory (449a9a9); 85.6 % with it, which held 1 s after the
  // mid-turn frames where the other set's LEDs were a rival triple; 97.5 % since another set's
  // LEDs where the pose puts them confirm it; 100 % since the sets follow the site fix.
  EXPECT_GE(r.valid_rate, 0.99);
  // Where both sets give one pose, it is solved from all six LEDs (docs/vision.md, rule 4): 35
  // such frames at seed 1 (5 before the sets followed the site fix), joint RMS 1.9 mm against
  // 4.9 mm of the single-set poses.
  ASSERT_TRUE(r.joint);
  EXPECT_GE(r.joint->frames, 30U);
  EXPECT_LT(r.joint->rms_m, 0.5 * r.joint->single_set_rms_m);
}

// Four sets of two geometries over a 30 x 15 m hall: never a fix from the wrong set. The
// issue's 99 % valid is not met yet (docs/accuracy.md, "Several LED sets", fifth part): the
// figures reached are held as bounds. 92.9 % and no joint fix while every set had the tripod's
// triplet gates, which refused the mast sets' own triples seen from below and aside; 96.4 %
// while the 23 frames beyond the level-flight prior's 35 deg pitch counted as "fix possible".
TEST(Sites, HallIsNeverWrongAndHeldToItsFigures) {
  const eval::Row r = evaluateSite("hall", 1);
  EXPECT_EQ(r.wrong, 0U);
  EXPECT_EQ(r.identity_errors, 0U);
  EXPECT_GE(r.valid_rate, 0.975);  // target 0.99
  EXPECT_EQ(r.beyond_attitude_bounds, 23U);
  ASSERT_TRUE(r.joint);
  EXPECT_GE(r.joint->frames, 150U);
  EXPECT_LT(r.joint->rms_m, 0.5 * r.joint->single_set_rms_m);
}

}  // namespace
}  // namespace irpos::integration

namespace irpos::integration {
namespace {

// Frames with a set in view (the truth expects a fix) whose camera is pitched up by `pitch_deg`.
class PitchedFrames final : public eval::FrameSource {
 public:
  explicit PitchedFrames(std::vector<double> pitch_deg) : pitch_deg_(std::move(pitch_deg)) {}
  const std::string& name() const override { return name_; }
  std::size_t size() const override { return pitch_deg_.size(); }
  eval::FrameSample get(std::size_t i) const override {
    eval::FrameSample s;
    s.image = cv::Mat(8, 8, CV_8UC1, cv::Scalar(0));
    s.info = {i, static_cast<std::int64_t>(i) * 16'666'667};
    // Looking along +x, the optical axis raised by the pitch, image rows level (x right, y down,
    // z the optical axis).
    const double p = pitch_deg_[i] * 3.14159265358979323846 / 180;
    const Eigen::Vector3d z(std::cos(p), 0, std::sin(p));
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Matrix3d r;
    r << x, z.cross(x), z;
    s.world_from_camera = vision::Pose{Eigen::Quaterniond(r), {5, 0, 1.5}};
    s.fix_expected = true;
    return s;
  }

 private:
  std::string name_ = "pitched";
  std::vector<double> pitch_deg_;
};

// "Fix possible" honours the pipeline's level-flight prior: a frame whose true pitch is beyond
// the configured bound is one every pose of which the pipeline refuses by design (the hall lap
// pitched the camera up to 47 deg against its own 35 deg bound, docs/accuracy.md), so it is
// counted apart, not as a frame where a fix was possible and none came.
TEST(Sites, FramesBeyondTheConfiguredAttitudeBoundsAreNoFixPossible) {
  const PitchedFrames frames({0, 20, 34, 36, 47, -40});
  const eval::Processor none = [](const cv::Mat&, const vision::FrameInfo& info, bool) {
    vision::Fix f;
    f.sequence = info.sequence;
    f.stamp_ns = info.stamp_ns;
    f.status = vision::FixStatus::Implausible;
    return f;
  };
  eval::Options options;
  options.orientation.max_abs_pitch_deg = 35;
  const auto rows = eval::evaluate(frames, none, options);
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows.front().expected, 3U);
  EXPECT_EQ(rows.front().beyond_attitude_bounds, 3U);
  EXPECT_EQ(rows.front().missed.begin()->second, 3U);
  // Without a bound (the default prior) every frame is one where a fix was possible.
  const auto unbounded = eval::evaluate(frames, none, eval::Options{});
  EXPECT_EQ(unbounded.front().expected, 6U);
  EXPECT_EQ(unbounded.front().beyond_attitude_bounds, 0U);
}

}  // namespace
}  // namespace irpos::integration
