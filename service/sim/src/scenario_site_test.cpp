#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "irpos/sim/scenario.hpp"

namespace irpos::sim {
namespace {

// Heading of the optical axis about world z, radians.
double heading(const vision::Pose& p) {
  const Eigen::Vector3d z = p.rotation * Eigen::Vector3d::UnitZ();
  return std::atan2(z.y(), z.x());
}

TEST(SiteScenarios, MapsAreValidAndNamesAreKnown) {
  for (const auto& name : siteScenarioNames()) {
    const auto site = scenarioSite(name);
    ASSERT_TRUE(site) << name;
    EXPECT_TRUE(vision::validate(site->map).empty()) << name;
    EXPECT_EQ(makeScenario(name)->name(), name);
  }
  EXPECT_FALSE(scenarioSite("figure_eight"));
  EXPECT_EQ(scenarioSite("hall")->map.sets.size(), 4U);
}

TEST(SiteScenarios, HallVisitsEverySetAndTurnsThroughAFullCircle) {
  const auto s = makeScenario("hall");
  const auto site = *scenarioSite("hall");
  std::map<int, std::size_t> seen;
  std::size_t expected = 0, two = 0;
  double turned = 0;
  double last = heading(s->truth(0).world_from_camera);
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth t = s->truth(i);
    const Eigen::Vector3d& p = t.world_from_camera.translation;
    ASSERT_TRUE((p.array() >= site.volume_min_m.array()).all() &&
                (p.array() <= site.volume_max_m.array()).all())
        << i;
    EXPECT_EQ(t.fix_expected, !t.led_sets_in_view.empty()) << i;
    for (const int id : t.led_sets_in_view) ++seen[id];
    expected += t.fix_expected;
    two += t.led_sets_in_view.size() >= 2;
    const double h = heading(t.world_from_camera);
    turned += std::remainder(h - last, 2 * std::numbers::pi);
    last = h;
  }
  std::printf("hall: %zu frames, %zu with a fix possible, %zu with two sets in view\n",
              s->frameCount(), expected, two);
  for (const auto& set : site.map.sets) {
    EXPECT_GE(seen[set.id], s->frameCount() / 20) << "set " << set.id;
  }
  EXPECT_GE(std::abs(turned), 2 * std::numbers::pi - 0.1);
}

TEST(SiteScenarios, LookAlikeSeesOneTripodAtATimeAndBothInTurn) {
  const auto s = makeScenario("look_alike");
  std::map<int, std::size_t> seen;
  std::size_t none = 0;
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth t = s->truth(i);
    for (const int id : t.led_sets_in_view) ++seen[id];
    none += t.led_sets_in_view.empty();
  }
  EXPECT_GE(seen[1], s->frameCount() / 3);
  EXPECT_GE(seen[2], s->frameCount() / 6);
  EXPECT_GE(none, 30U);  // the second of turning away
}

TEST(SiteScenarios, HandoverTurnsBetweenTwoOverlappingSets) {
  // Every turn has frames with both sets in view; the holds see one set. The fix is possible on
  // (nearly) every frame, so a hand-over needs no gap.
  const auto s = makeScenario("handover");
  std::size_t both = 0, possible = 0, changes = 0;
  int last = 0;
  for (std::size_t i = 0; i < s->frameCount(); ++i) {
    const GroundTruth t = s->truth(i);
    possible += t.fix_expected;
    both += t.led_sets_in_view.size() == 2;
    if (t.led_sets_in_view.size() == 1) {
      if (last != 0 && last != t.led_sets_in_view.front()) ++changes;
      last = t.led_sets_in_view.front();
    }
  }
  std::printf("handover: %zu frames, %zu with a fix possible, %zu with both sets in view\n",
              s->frameCount(), possible, both);
  EXPECT_EQ(changes, 6U) << "six turns from one set to the other";
  EXPECT_GE(both, 6U * 5U) << "at least 5 frames with both in view per turn";
  EXPECT_GE(possible, s->frameCount() * 95 / 100);
}

TEST(SiteScenarios, FramesShowTheOtherSetsLeds) {
  // Frame 0 of the hall looks at set 1; whatever else is in view is drawn too. The image has
  // saturated LED cores, and the truth's LED pixels are among them.
  const auto s = makeScenario("hall");
  const SimFrame f = s->frame(0);
  ASSERT_FALSE(f.image.empty());
  ASSERT_TRUE(f.truth.fix_expected);
  for (const auto& p : f.truth.led_pixels_px) {
    EXPECT_GT(f.image.at<std::uint8_t>(static_cast<int>(std::lround(p.y)),
                                       static_cast<int>(std::lround(p.x))),
              200);
  }
}

}  // namespace
}  // namespace irpos::sim
