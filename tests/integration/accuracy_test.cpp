// The product requirements, measured the way irpos-eval measures them (irpos_eval library) on
// the full simulator scenarios with the default seed and configuration (tracking on).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>

#include "evaluation.hpp"
#include "installation.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::integration {
namespace {

// With or without the flight controller's attitude (see installation.hpp).
enum class Attitude { None, Imu };

// The irpos pipeline as irpos-eval runs it: reset on frames that do not continue the last one,
// the installation's photometry learned on the calibration flight.
// max_ranked: vision::TripletParams::max_ranked (0: the default, off).
// stray_map_entries: vision::StrayMapParams::max_entries (-1: the default).
std::vector<eval::Row> evaluateScenario(const std::string& name, std::uint64_t seed = 1,
                                        Attitude attitude = Attitude::Imu, int max_ranked = 0,
                                        int stray_map_entries = -1) {
  vision::VisionConfig config;
  config.triplet.max_ranked = max_ranked;
  if (stray_map_entries >= 0) config.stray_map.max_entries = stray_map_entries;
  sim::SimConfig sim_config;
  sim_config.camera = config.camera;
  sim_config.seed = seed;
  const auto scenario = sim::makeScenario(name, sim_config);
  auto pipeline = std::make_shared<vision::Pipeline>(config);
  pipeline->setPhotometry(installationPhotometry());
  if (attitude == Attitude::Imu) pipeline->setAttitudeAlignment(installationAlignment());
  const eval::Processor process = [pipeline](const cv::Mat& m, const vision::FrameInfo& info,
                                             bool restart) {
    if (restart) pipeline->reset();
    return pipeline->process(m, info);
  };
  eval::Options options;
  options.world_from_tripod = config.world_from_tripod;
  options.imu_sigma_deg = attitude == Attitude::Imu ? kImuSigmaDeg : 0.0;
  const auto rows = eval::evaluate(*eval::simSource(*scenario), process, options);
  for (const eval::Row& r : rows) {
    std::printf(
        "accuracy seed %llu %s %-14s %5.1f m: frames %4zu valid_rate %.4f wrong %zu rms %.4f m "
        "(%.3f %%) max %.4f m\n",
        static_cast<unsigned long long>(seed), attitude == Attitude::Imu ? "imu" : "---",
        r.name.c_str(), r.distance_m, r.frames, r.valid_rate, r.wrong, r.rms_error_m,
        r.rms_error_pct, r.max_error_m);
  }
  std::fflush(stdout);
  return rows;
}

// All rows of a scenario pooled (the distance groups of distractors).
struct Totals {
  std::size_t frames = 0, expected = 0, valid = 0, wrong = 0, unreadable = 0;
  double validRate() const {
    return expected ? static_cast<double>(valid) / static_cast<double>(expected) : 0;
  }
};

Totals total(const std::vector<eval::Row>& rows) {
  Totals t;
  for (const eval::Row& r : rows) {
    t.frames += r.frames;
    t.expected += r.expected;
    t.valid += r.valid;
    t.wrong += r.wrong;
    t.unreadable += r.unreadable;
  }
  return t;
}

const eval::Row* group(const std::vector<eval::Row>& rows, double distance_m) {
  for (const eval::Row& r : rows) {
    if (r.distance_m == distance_m) return &r;
  }
  return nullptr;
}

// Issue #11 is open: where its targets are not met yet, the figures reached are held here as
// upper (wrong) or lower (valid) bounds, so that they can only get better; docs/accuracy.md has
// the tables. Target everywhere: 0 wrong, valid >= 0.99 (distance_sweep) / 0.999 (distractors).
// Measured with the attitude: the bounds with seeds 1 and 7 pooled.
std::size_t knownWrongWithImu(const std::string& scenario) {
  // One LED hidden and a stray within 0.3 m of it: the pose of the stray triple agrees with
  // the attitude corrected by the learned camera-to-IMU alignment to within its 2 deg gate and
  // its blob sizes to within the photometric gate; by every measure of one frame it is a frame
  // of three LEDs (docs/accuracy.md "A stray standing in for a hidden LED"). 79 before the
  // learned alignment (31 + 24 now).
  if (scenario == "stray_leds_hidden") return 55;
  // Seed 7, 4 m: one LED and two panes. 4 since 58cdbf8 (was 3): the 40 brightest candidates
  // add one such frame here and remove 99 wrong fixes on the independent renderer's frames and
  // 2 in occlusion_flight (docs/accuracy.md "Frames of an independent renderer"); 2 since the
  // learned alignment; 1 since the neighbour rivals.
  if (scenario == "window_panes") return 1;
  // Static strays beside each LED, with the stray map off (the default): 22 + 22, stand-ins for
  // the hidden LED of the snapshots (as stray_leds_hidden). 22 + 120 before the neighbour rivals
  // (docs/vision.md "Rivals"): seed 7's survey started on a wrong track (a stray 0.24 m in front
  // of the front LED) that passed every check.
  if (scenario == "stray_leds_static") return 44;
  return 0;
}

// Issue #11, mechanism 3: stray_leds_static's strays do not move, and its survey flight sees them
// with every LED in view. Without the learned map of static sources the stray beside a hidden LED
// stands in for it (22 wrong fixes at seed 1 with the attitude); with it, a pose that puts the
// mapped strays where no blob is gives no fix.
TEST(Accuracy, StrayLedsStaticTheMappedStraysStandInForNoLed) {
  const Totals without = total(evaluateScenario("stray_leds_static", 1, Attitude::Imu, 0, 0));
  EXPECT_GT(without.wrong, 0U) << "the scenario no longer shows the mechanism";
  const Totals with = total(evaluateScenario("stray_leds_static", 1, Attitude::Imu, 0, 32));
  EXPECT_EQ(with.wrong, 0U);
}

TEST(Accuracy, DistanceSweepRmsErrorAt10And15m) {
  const auto rows = evaluateScenario("distance_sweep");
  const eval::Row* at10 = group(rows, 10.0);
  const eval::Row* at15 = group(rows, 15.0);
  ASSERT_NE(at10, nullptr) << "no 10 m group";
  ASSERT_NE(at15, nullptr) << "no 15 m group";
  ASSERT_GT(at10->valid, 0U);
  ASSERT_GT(at15->valid, 0U);
  // Issue #11: over all frames where a fix is expected, off-axis views included.
  EXPECT_LE(at10->rms_error_pct, 0.25) << "RMS error at 10 m, % of range";
  EXPECT_LE(at15->rms_error_pct, 1.0) << "RMS error at 15 m, % of range";
  for (const eval::Row& r : rows) {
    // Not met yet at 1 m (95.6 %: TripletParams::outer_close_range_gain took it from 60 %), 2 m
    // and 4 m (98.4 %, 98.3 %). 1 m and 15 m lost a frame or two of 150 to the learned LED shape
    // (was 96 %, 99 %): the price of 30 fewer wrong fixes on the independent renderer's frames
    // (docs/accuracy.md "The LED blob's learned shape").
    const double known = r.distance_m <= 1.0    ? 0.95
                         : r.distance_m <= 4.0  ? 0.98
                         : r.distance_m <= 10.0 ? 0.99
                                                : 0.985;
    EXPECT_GE(r.valid_rate, known) << r.distance_m << " m";
    EXPECT_EQ(r.wrong, 0U) << r.distance_m << " m";
  }
}

// Issue #11: no wrong fix on any scenario, at two seeds, with the vehicle's attitude.
TEST(Accuracy, NoScenarioEverGivesAWrongFix) {
  for (const std::string& name : sim::scenarioNames()) {
    std::size_t wrong = 0;
    for (const std::uint64_t seed : {1ULL, 7ULL}) {
      const Totals t = total(evaluateScenario(name, seed));
      wrong += t.wrong;
      EXPECT_EQ(t.unreadable, 0U) << name << " seed " << seed;
    }
    EXPECT_LE(wrong, knownWrongWithImu(name)) << name << ", seeds 1 and 7";
  }
}

// The opt-in rule for pane grids (docs/vision.md, "Every rival resected"): with the rivals of the
// chosen triple resected down to rank 128, window_panes' one-LED-and-two-panes fixes (seed 7, 4 m)
// become AMBIGUOUS (off by default: it costs the sunny lab's valid fixes, docs/accuracy.md).
TEST(Accuracy, EveryRivalResectedWindowPanesGivesNoWrongFix) {
  for (const std::uint64_t seed : {1ULL, 7ULL}) {
    const Totals t = total(evaluateScenario("window_panes", seed, Attitude::Imu, 128));
    EXPECT_EQ(t.wrong, 0U) << "seed " << seed;
  }
}

// Without the attitude (no flight-controller link): the scenarios whose look-alikes only the
// attitude tells apart still give wrong fixes (docs/accuracy.md); every other one gives none.
// stray_leds_hidden 83 and stray_leds 2 before the photometric spread check
// (docs/accuracy.md "The three blobs' sizes relative to each other").
TEST(Accuracy, WithoutTheAttitudeOnlyTheLookAlikeScenariosGiveWrongFixes) {
  const std::map<std::string, std::size_t> known{
      {"stray_leds", 1}, {"stray_leds_hidden", 60}, {"stray_leds_static", 3}};
  for (const std::string& name : sim::scenarioNames()) {
    const Totals t = total(evaluateScenario(name, 1, Attitude::None));
    const auto k = known.find(name);
    EXPECT_LE(t.wrong, k == known.end() ? 0 : k->second) << name;
  }
}

TEST(Accuracy, DistractorsValidAndNeverWrong) {
  const Totals t = total(evaluateScenario("distractors"));
  std::printf("accuracy distractors total: expected %zu valid %zu valid_rate %.4f wrong %zu\n",
              t.expected, t.valid, t.validRate(), t.wrong);
  ASSERT_GT(t.expected, 0U);
  EXPECT_EQ(t.unreadable, 0U);
  EXPECT_GE(t.validRate(), 0.999);
  EXPECT_EQ(t.wrong, 0U);
}

TEST(Accuracy, OcclusionNeverWrong) {
  const Totals t = total(evaluateScenario("occlusion"));
  std::printf("accuracy occlusion total: frames %zu expected %zu valid %zu wrong %zu\n", t.frames,
              t.expected, t.valid, t.wrong);
  ASSERT_GT(t.frames, 0U);
  ASSERT_GT(t.valid, 0U);  // a pipeline that never fixes is never wrong either
  EXPECT_EQ(t.wrong, 0U);
}

TEST(Accuracy, FigureEightValidRateAndRmsError) {
  const auto rows = evaluateScenario("figure_eight");
  ASSERT_EQ(rows.size(), 1U);
  const eval::Row& r = rows.front();
  ASSERT_GT(r.expected, 0U);
  EXPECT_GE(r.valid_rate, 0.99);
  EXPECT_LE(r.rms_error_pct, 1.0);
}

}  // namespace
}  // namespace irpos::integration
