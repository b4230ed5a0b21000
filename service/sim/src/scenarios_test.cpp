#include "scenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "camera_pose.hpp"

namespace irpos::sim {
namespace {

// Camera centre in the tripod frame (world = tripod by default).
Eigen::Vector3d eye(const GroundTruth& t) {
  return t.world_from_camera.translation;
}

bool inside(const cv::Point2d& p, double margin) {
  return p.x >= margin && p.y >= margin && p.x <= 751 - margin && p.y <= 479 - margin;
}

TEST(Scenarios, NamesAndCounts) {
  const std::vector<std::pair<std::string, std::size_t>> expected{
      {"distance_sweep", 1200},   {"figure_eight", 3600},
      {"distractors", 600},       {"roll", 600},
      {"occlusion", 540},         {"window_panes", 600},
      {"stray_leds", 600},        {"stray_leds_hidden", 600},
      {"occlusion_flight", 1800}, {"calibration_flight", 3600},
      {"stray_leds_static", 1200}};
  ASSERT_EQ(scenarioNames().size(), expected.size());
  for (const auto& [name, count] : expected) {
    const auto s = makeScenario(name);
    EXPECT_EQ(s->name(), name);
    EXPECT_EQ(s->frameCount(), count) << name;
    EXPECT_THROW(s->truth(count), std::out_of_range);
    EXPECT_THROW(s->frame(count), std::out_of_range);
  }
}

TEST(Scenarios, UnknownNameListsKnownOnes) {
  try {
    makeScenario("loop_the_loop");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loop_the_loop"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("figure_eight"), std::string::npos);
  }
}

TEST(Scenarios, FrameTruthMatchesTruthAndTimestamps) {
  const auto s = makeScenario("figure_eight");
  const SimFrame f = s->frame(90);
  const GroundTruth t = s->truth(90);
  EXPECT_EQ(f.sequence, 90U);
  EXPECT_EQ(f.stamp_ns, 1'500'000'000);
  EXPECT_EQ(f.truth.world_from_camera.translation, t.world_from_camera.translation);
  EXPECT_EQ(f.truth.led_pixels_px, t.led_pixels_px);
}

// Every frame of every scenario: camera in front, fix_expected implies all LEDs visible; the
// scenarios without hidden LEDs keep all of them well inside the image.
TEST(Scenarios, VisibilityAndFixExpected) {
  for (const auto& name : scenarioNames()) {
    const auto s = makeScenario(name);
    std::size_t fixes = 0;
    for (std::size_t i = 0; i < s->frameCount(); ++i) {
      const GroundTruth t = s->truth(i);
      ASSERT_GT(eye(t).x(), 0.3) << name << " frame " << i;
      const bool all = t.led_visible[0] && t.led_visible[1] && t.led_visible[2];
      if (t.fix_expected) {
        ASSERT_TRUE(all) << name << " frame " << i;
      }
      fixes += t.fix_expected;
      if (name == "occlusion" || name == "occlusion_flight" || name == "stray_leds_hidden" ||
          name == "stray_leds_static") {
        continue;
      }
      for (const auto& p : t.led_pixels_px) ASSERT_TRUE(inside(p, 20)) << name << " frame " << i;
      // B between A and C along A -> C (distance_sweep: where a fix is expected); upright camera:
      // A left of C.
      if (name != "distance_sweep") {
        ASSERT_GE(ledGapPx(t.led_pixels_px), 3.0) << name << " frame " << i;
      } else if (t.fix_expected) {  // up close B may sit just inside the span, far above AC
        ASSERT_GT(ledGapPx(t.led_pixels_px), 0.0) << name << " frame " << i;
      }
      if (name != "roll") {
        ASSERT_LT(t.led_pixels_px[0].x, t.led_pixels_px[2].x) << name << " frame " << i;
      }
    }
    if (name == "distractors") {
      EXPECT_GE(fixes, s->frameCount() * 95 / 100) << name;
    } else if (name == "distance_sweep") {
      EXPECT_GE(fixes, s->frameCount() / 2) << name;  // views to +-45 deg: pairs merge
    } else if (name == "window_panes" || name == "stray_leds") {
      EXPECT_GE(fixes, s->frameCount() * 90 / 100) << name;
    } else if (name == "occlusion_flight") {
      EXPECT_GE(fixes, s->frameCount() * 60 / 100) << name;
    } else if (name == "stray_leds_hidden") {
      EXPECT_EQ(fixes, 0U) << name;
    } else if (name == "stray_leds_static") {
      // Only in the survey (the snapshots hide an LED each): most of it, the rest is frames
      // where a static stray stands beside an LED as a look-alike.
      EXPECT_GE(fixes, 600U * 25 / 100) << name;
      EXPECT_LE(fixes, 600U) << name;
    } else if (name != "occlusion") {
      EXPECT_EQ(fixes, s->frameCount()) << name;
    }
  }
}

TEST(Scenarios, OcclusionHidesOneLedAtATime) {
  const auto s = makeScenario("occlusion");
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth t = s->truth(i);
    const std::size_t phase = i % kOcclusionCycle, led = i / kOcclusionCycle;
    const bool hidden = phase >= kOcclusionHidden && phase < 2 * kOcclusionHidden;
    EXPECT_EQ(t.fix_expected, !hidden) << "frame " << i;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(t.led_visible[k], !(hidden && k == led)) << "frame " << i << " LED " << k;
    }
    EXPECT_GE(t.range_m, 2.9);
    EXPECT_LE(t.range_m, 6.1);
  }
}

TEST(Scenarios, DistanceGroups) {
  const auto sweep = makeScenario("distance_sweep");
  for (std::size_t i = 0; i < sweep->frameCount(); ++i) {
    const GroundTruth t = sweep->truth(i);
    EXPECT_EQ(t.group_distance_m, kSweepDistancesM[i / kSweepFramesPerDistance]);
    EXPECT_NEAR(t.range_m, t.group_distance_m, 1e-9);
    EXPECT_FALSE(t.continues_previous);
  }
  const auto d = makeScenario("distractors");
  for (std::size_t i = 0; i < d->frameCount(); ++i) {
    const GroundTruth t = d->truth(i);
    EXPECT_EQ(t.group_distance_m, kDistractorDistancesM[i / kDistractorFramesPerDistance]);
    EXPECT_FALSE(t.continues_previous);
  }
  EXPECT_EQ(makeScenario("roll")->truth(10).group_distance_m, 0.0);
  EXPECT_TRUE(makeScenario("roll")->truth(10).continues_previous);
}

// distance_sweep looks from up to +-45 deg off the tripod axis at every range: at 10-15 m the
// front LED comes within a few pixels of a side LED, and some pairs merge (no fix expected).
TEST(Scenarios, DistanceSweepHasCloseAndMergedPairs) {
  const auto s = makeScenario("distance_sweep");
  std::size_t close_expected = 0, merged = 0;
  double max_az = 0;
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth t = s->truth(i);
    const Eigen::Vector3d e = eye(t);
    max_az = std::max(max_az, std::abs(std::atan2(e.y(), e.x())));
    if (t.group_distance_m < 10) continue;
    const auto& p = t.led_pixels_px;
    const double nearest = std::min(cv::norm(p[0] - p[1]), cv::norm(p[1] - p[2]));
    close_expected += t.fix_expected && nearest < 8.0;
    merged += !t.fix_expected;
    // A merged pair is what makes a frame unexpected here (all LEDs are in view).
    if (!t.fix_expected) {
      EXPECT_LT(nearest, 8.0) << "frame " << i;
    }
  }
  EXPECT_GT(max_az, 44.0 * std::numbers::pi / 180);
  EXPECT_GE(close_expected, 20U);
  EXPECT_GE(merged, 60U);
}

TEST(Scenarios, WindowPanesShowManyLedSizedPanes) {
  const auto s = makeScenario("window_panes");
  const auto& table = dynamic_cast<const TableScenario&>(*s);
  EXPECT_EQ(table.scene().windows.size(), 25U);  // 4 x 4 and 3 x 3 panes
  std::size_t with_panes = 0;
  for (std::size_t i = 0; i < s->frameCount(); i += 10) {
    const GroundTruth t = s->truth(i);
    const ImageLights l = table.renderer().imageLights(t.world_from_camera, table.scene());
    int inside_image = 0;
    for (const auto& outline : l.windows) {
      if (outline.size() == 48 && inside(outline.front(), 0)) ++inside_image;
    }
    with_panes += inside_image >= 9;
    EXPECT_FALSE(t.continues_previous);
  }
  EXPECT_GE(with_panes, s->frameCount() / 10 * 9 / 10);
}

TEST(Scenarios, StrayLedsNearTheTripod) {
  const auto all = makeScenario("stray_leds");
  const auto hidden = makeScenario("stray_leds_hidden");
  for (std::size_t i = 0; i < all->frameCount(); ++i) {
    const GroundTruth t = all->truth(i);
    EXPECT_TRUE(t.led_visible[0] && t.led_visible[1] && t.led_visible[2]) << "frame " << i;
    const GroundTruth h = hidden->truth(i);
    const int n = h.led_visible[0] + h.led_visible[1] + h.led_visible[2];
    EXPECT_EQ(n, 2) << "frame " << i;
    EXPECT_FALSE(h.led_visible[i % 3]) << "frame " << i;
    EXPECT_FALSE(h.fix_expected) << "frame " << i;
  }
}

// stray_leds_static: a survey with every LED in view, then the snapshots of stray_leds with one
// LED hidden in each.
TEST(Scenarios, StrayLedsStaticSurveysThenHidesOneLedAFrame) {
  const auto s = makeScenario("stray_leds_static");
  const std::size_t survey = 600;  // kStraySurveyS at 60 fps
  ASSERT_EQ(s->frameCount(), survey + 600);
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth h = s->truth(i);
    const int n = h.led_visible[0] + h.led_visible[1] + h.led_visible[2];
    if (i < survey) {
      EXPECT_EQ(n, 3) << "frame " << i;
      EXPECT_TRUE(i == 0 || h.continues_previous) << "frame " << i;
      continue;
    }
    EXPECT_EQ(n, 2) << "frame " << i;
    EXPECT_FALSE(h.led_visible[(i - survey) % 3]) << "frame " << i;
    EXPECT_FALSE(h.fix_expected) << "frame " << i;
    EXPECT_FALSE(h.continues_previous) << "frame " << i;
  }
}

// The strays of stray_leds_static do not move (a real lab's): they are the scene's, one within
// 0.3 m (each axis) of each LED, the same in the survey, where every LED is seen, and in the
// snapshots, where one is hidden.
TEST(Scenarios, StrayLedsStaticHasStaticStraysBesideEachLed) {
  const SimConfig cfg;
  const Scene scene = strayHiddenScene(cfg);
  ASSERT_EQ(scene.strays.size(), 4U);
  const auto leds = cfg.leds.imageOrder();
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d d =
        cfg.world_from_tripod.inverse() * scene.strays[k].position_m - leds[k];
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.3) << "LED " << k;
    for (const auto& l : leds) {
      EXPECT_GT((cfg.world_from_tripod.inverse() * scene.strays[k].position_m - l).norm(), 0.2);
    }
  }
  const Renderer renderer(cfg);
  for (const FrameSpec& f : buildStrayLedsHidden(renderer, scene)) {
    EXPECT_TRUE(f.strays.empty());  // none of its own: only the scene's, static
  }
}

TEST(Scenarios, OcclusionFlightHidesOneOrTwoLedsForATenthToHalfASecond) {
  const auto s = makeScenario("occlusion_flight");
  std::size_t run = 0, events1 = 0, events2 = 0, expected = 0;
  int last_hidden = 0;
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth t = s->truth(i);
    EXPECT_TRUE(i == 0 || t.continues_previous);
    const int hidden = 3 - t.led_visible[0] - t.led_visible[1] - t.led_visible[2];
    if (hidden > 0) {
      EXPECT_FALSE(t.fix_expected) << "frame " << i;
      ++run;
      if (last_hidden == 0) (hidden == 1 ? events1 : events2) += 1;
    } else if (run > 0) {
      EXPECT_GE(run, 6U) << "frame " << i;
      EXPECT_LE(run, 30U) << "frame " << i;
      run = 0;
    }
    expected += t.fix_expected;
    last_hidden = hidden;
  }
  EXPECT_GE(events1, 9U);
  EXPECT_GE(events2, 9U);
  EXPECT_GE(expected, s->frameCount() * 6 / 10);
}

TEST(Scenarios, FigureEightSpeedAndPeriod) {
  const FigureEight f = figureEight();
  EXPECT_GT(f.period_s, 8.0);
  EXPECT_LT(f.period_s, 15.0);
  EXPECT_NEAR((f.position(f.period_s + 1.3) - f.position(1.3)).norm(), 0.0, 1e-9);
  const auto s = makeScenario("figure_eight");
  double path = 0, min_x = 1e9, max_x = -1e9;
  for (std::size_t i = 1; i < s->frameCount(); ++i) {
    const Eigen::Vector3d a = eye(s->truth(i - 1)), b = eye(s->truth(i));
    path += (b - a).norm();
    ASSERT_LT((b - a).norm() * 60.0, 3.5) << "frame " << i;  // smooth, no jumps
    min_x = std::min(min_x, b.x()), max_x = std::max(max_x, b.x());
    EXPECT_NEAR(b.z(), 0.3, 0.11);
  }
  const double duration = (s->frameCount() - 1) / 60.0;
  EXPECT_NEAR(path / duration, 2.0, 0.05);
  EXPECT_LT(min_x, 4.0 - 1.0);  // loops around the poles at x = 4 m and 9 m
  EXPECT_GT(max_x, 9.0 + 1.0);
  // Velocity is the derivative of position.
  const double t = 2.345, h = 1e-5;
  const Eigen::Vector3d fd = (f.position(t + h) - f.position(t - h)) / (2 * h);
  EXPECT_NEAR((fd - f.velocity(t)).norm(), 0.0, 1e-6);
}

TEST(Scenarios, RollSweepsPlusMinus80) {
  const auto s = makeScenario("roll");
  double lo = 1, hi = -1;
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth t = s->truth(i);
    // Camera x axis against the world vertical: sin(roll) for a near-level optical axis.
    const Eigen::Vector3d x = t.world_from_camera.rotation * Eigen::Vector3d::UnitX();
    const double s_roll = -x.z();
    lo = std::min(lo, s_roll), hi = std::max(hi, s_roll);
    EXPECT_GE(t.range_m, 1.99);
    EXPECT_LE(t.range_m, 8.01);
  }
  EXPECT_LT(lo, -std::sin(75.0 * std::numbers::pi / 180));
  EXPECT_GT(hi, std::sin(75.0 * std::numbers::pi / 180));
  EXPECT_GT(lo, -std::sin(85.0 * std::numbers::pi / 180));
}

}  // namespace
}  // namespace irpos::sim
