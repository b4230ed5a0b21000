#include "irpos/vision/site.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "test_frames.hpp"
#include "test_poses.hpp"

namespace irpos::vision {
namespace {

LedSet setAt(int id, const Eigen::Vector3d& t, double yaw_deg = 0) {
  LedSet s;
  s.id = id;
  s.world_from_set.translation = t;
  s.world_from_set.rotation =
      Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180, Eigen::Vector3d::UnitZ());
  return s;
}

SiteMap twoSets() {
  return SiteMap{{setAt(1, {0, 0, 0}), setAt(2, {0, 4, 0})}};
}

// The one problem validate() finds, or "" / "several: ..." otherwise.
std::string only(const SiteMap& site) {
  const auto why = validate(site);
  if (why.size() == 1) return why.front();
  std::string all = why.empty() ? "" : "several:";
  for (const auto& w : why) all += " [" + w + "]";
  return all;
}

TEST(SiteMap, AValidMapHasNoProblems) {
  EXPECT_EQ(only(twoSets()), "");
  EXPECT_EQ(only(singleSetSite(VisionConfig{})), "");
}

TEST(SiteMap, EachMistakeIsNamedWithItsKey) {
  EXPECT_EQ(only(SiteMap{}), "sets: the site map needs at least one LED set");
  SiteMap m = twoSets();
  m.sets[1].id = 300;
  EXPECT_EQ(only(m), "sets[1].id: 300 is out of range 0..254");
  m = twoSets();
  m.sets[1].id = 1;
  EXPECT_EQ(only(m), "sets[1].id: 1 is already the id of sets[0]");
  m = twoSets();
  m.sets[0].world_from_set.translation.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(only(m), "sets[0].translation_m: must be finite");
  m = twoSets();
  m.sets[1].world_from_set.rotation.coeffs() *= 2.0;
  EXPECT_EQ(only(m), "sets[1]: the rotation must be a finite unit quaternion");
  m = twoSets();
  m.sets[1].world_from_set.rotation = Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitX());
  EXPECT_NE(only(m).find("sets[1]: the set is tilted 90 deg or more"), std::string::npos)
      << only(m);
  m = twoSets();
  m.sets[0].leds.front_m.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(only(m), "sets[0].leds.front_m: must be finite");
  m = twoSets();
  m.sets[1].leds.left_m = m.sets[1].leds.front_m + Eigen::Vector3d(0.01, 0, 0);
  EXPECT_NE(only(m).find("sets[1].leds.left_m: 0.01 m from front_m"), std::string::npos) << only(m);
  m = twoSets();
  m.sets[1].leds.front_m = {0, 0, 0};  // on the line between right and left
  EXPECT_EQ(only(m), "sets[1].leds: the three LEDs lie on one line (no pose can be resected)");
  m = twoSets();
  m.sets[1].world_from_set.translation = {0, 1.02, 0};  // its right LED on set 0's left one
  m.sets[1].leds.front_m = {0.5, 0, 0.3};               // another geometry: not a look-alike
  m.sets[1].leds.left_m = {0, 0.7, 0};
  EXPECT_NE(only(m).find("sets[1].leds."), std::string::npos) << only(m);
  EXPECT_NE(only(m).find(": overlaps sets[0].leds.left_m"), std::string::npos) << only(m);
  m = twoSets();
  m.sets[1].world_from_set.translation = {0.4, 0.3, 0.5};  // no LED overlaps, but 0.7 m apart
  EXPECT_NE(only(m).find("sets[1].translation_m: 0.707 m from sets[0], which has the same LED "
                         "geometry"),
            std::string::npos)
      << only(m);
  // Another geometry at the same distance is told apart by geometry: allowed.
  m.sets[1].leds.front_m = {0.5, 0, 0.4};
  EXPECT_EQ(only(m), "");
}

// A fix of a pose, for the rules.
Fix fixAt(const Eigen::Vector3d& p, std::int64_t stamp_ns, double yaw_deg = 0) {
  Fix f;
  f.status = FixStatus::Ok;
  f.position_m = p;
  f.orientation = Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180, Eigen::Vector3d::UnitZ());
  f.position_cov_m2 = Eigen::Matrix3d::Identity() * 1e-4;
  f.stamp_ns = stamp_ns;
  f.range_m = 4;
  return f;
}

constexpr std::int64_t kFrameNs = 16'666'667;

TEST(ResolveSite, OnePoseFromOneSetIsTheFix) {
  Fix other;
  other.status = FixStatus::Implausible;
  const std::vector<Fix> per{other, fixAt({4, 1, 0}, 0)};
  const SiteChoice c = resolveSite(per, std::nullopt, {}, {}, {});
  EXPECT_TRUE(c.identified);
  EXPECT_EQ(c.index, 1);
}

TEST(ResolveSite, TwoPosesWithoutContinuityAreNoFix) {
  const std::vector<Fix> per{fixAt({4, 1, 0}, 0), fixAt({4, 5, 0}, 0)};
  EXPECT_FALSE(resolveSite(per, std::nullopt, {}, {}, {}).identified);
  // A set whose own geometry fits two triples could be the one in view too.
  std::vector<Fix> amb{fixAt({4, 1, 0}, 0), fixAt({4, 5, 0}, 0)};
  amb[1].status = FixStatus::Ambiguous;
  EXPECT_FALSE(resolveSite(amb, std::nullopt, {}, {}, {}).identified);
}

TEST(ResolveSite, TwoSetsGivingOnePoseAreOneFixTheMorePreciseSet) {
  std::vector<Fix> per{fixAt({4, 1, 0}, 0), fixAt({4.01, 1, 0}, 0)};
  per[0].position_cov_m2 *= 4;
  const SiteChoice c = resolveSite(per, std::nullopt, {}, {}, {});
  EXPECT_TRUE(c.identified);
  EXPECT_EQ(c.index, 1);
  // The same position but another heading is another explanation, not the same pose.
  per[1].orientation = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(resolveSite(per, std::nullopt, {}, {}, {}).identified);
}

TEST(ResolveSite, ContinuityPicksTheSetThatContinuesTheLastFix) {
  const SiteTrack track{{4, 5.02, 0}, Eigen::Quaterniond::Identity(), 0, 1};
  const std::vector<Fix> per{fixAt({4, 1, 0}, kFrameNs), fixAt({4, 5, 0}, kFrameNs)};
  const SiteChoice c = resolveSite(per, track, {}, {}, {});
  EXPECT_TRUE(c.identified);
  EXPECT_EQ(c.index, 1);
  // After a loss of 0.3 s (longer than loss_timeout_s: a jump is no longer impossible) the set
  // that continues is still the one in view.
  const std::vector<Fix> after_loss{fixAt({4, 1, 0}, 18 * kFrameNs),
                                    fixAt({4, 5.5, 0}, 18 * kFrameNs)};
  const SiteChoice after = resolveSite(after_loss, track, {}, {}, {});
  EXPECT_TRUE(after.identified);
  EXPECT_EQ(after.index, 1);
  // Too long ago: continuity says nothing any more.
  const std::vector<Fix> late{fixAt({4, 1, 0}, 40 * kFrameNs), fixAt({4, 5, 0}, 40 * kFrameNs)};
  EXPECT_FALSE(resolveSite(late, track, {}, {}, {}).identified);
  // A pose at the track's position turned by 90 deg in one frame does not continue it.
  const std::vector<Fix> turned{fixAt({4, 5, 0}, kFrameNs, 90), fixAt({8, 1, 0}, kFrameNs)};
  EXPECT_TRUE(resolveSite(turned, track, {}, {}, {}).too_fast);
}

TEST(ResolveSite, APoseThatJumpsFromARecentFixIsNoCandidate) {
  // One frame after a fix at y = 2: set 1's own pipeline is AMBIGUOUS, set 2 puts the camera
  // 4 m away. That is too fast, not a second explanation: set 1's AMBIGUOUS is published.
  const SiteTrack track{{5, 2, 0}, Eigen::Quaterniond::Identity(), 0, 0};
  std::vector<Fix> per{fixAt({5, 2, 0}, kFrameNs), fixAt({5, 6, 0}, kFrameNs)};
  per[0].status = FixStatus::Ambiguous;
  SiteChoice c = resolveSite(per, track, {}, {}, {});
  EXPECT_TRUE(c.identified);
  EXPECT_FALSE(c.too_fast);
  EXPECT_EQ(c.index, 0);
  // Only the jump: it is published as too fast.
  per[0].status = FixStatus::NoTriplet;
  c = resolveSite(per, track, {}, {}, {});
  EXPECT_EQ(c.index, 0);  // the failure says more than a jump
  per.pop_back();
  per.push_back(fixAt({5, 6, 0}, kFrameNs));
  per[0] = fixAt({5, 6.1, 0}, kFrameNs);
  c = resolveSite(per, track, {}, {}, {});
  EXPECT_TRUE(c.too_fast);
}

TEST(ResolveSite, WithoutAnyFixTheMostInformativeFailureIsPublished) {
  std::vector<Fix> per(3);
  per[0].status = FixStatus::NoLeds;
  per[1].status = FixStatus::Implausible;
  per[2].status = FixStatus::NoTriplet;
  const SiteChoice c = resolveSite(per, std::nullopt, {}, {}, {});
  EXPECT_TRUE(c.identified);
  EXPECT_EQ(c.index, 1);
}

using testing::lookingAt;

// The LEDs of `set` as saturated spots, seen from world_from_camera.
cv::Mat render(const LedSet& set, const Pose& world_from_camera) {
  const CameraModel cam = CameraModel::reference();
  cv::Mat img = testing::darkFrame(cam.width_px, cam.height_px);
  const Pose camera_from_world = world_from_camera.inverse();
  for (const auto& led : set.leds.imageOrder()) {
    const Eigen::Vector3d p = camera_from_world * (set.world_from_set * led);
    if (const auto px = project(cam, p)) testing::addSpot(img, *px, 1.3, 40000.0 / p.squaredNorm());
  }
  return img;
}

VisionConfig volume(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  VisionConfig c;
  c.plausibility.volume_min_m = lo;
  c.plausibility.volume_max_m = hi;
  c.led_height_above_floor_m = 0;
  c.photometry.learn = false;
  return c;
}

TEST(SitePipeline, OneSetIsTodaysPipelineWithSetZero) {
  const VisionConfig config;
  Pipeline plain(config);
  SitePipeline site(config);
  const LedSet tripod = singleSetSite(config).sets.front();
  for (int i = 0; i < 5; ++i) {
    const cv::Mat frame = render(tripod, lookingAt({5, 1 + 0.02 * i, 0.3}, {0, 0, 0}));
    const FrameInfo info{static_cast<std::uint64_t>(i), i * kFrameNs};
    const Fix a = plain.process(frame, info);
    const Fix b = site.process(frame, info);
    ASSERT_TRUE(b.valid()) << b.detail;
    EXPECT_EQ(b.led_set, 0);
    EXPECT_EQ(a.position_m, b.position_m);
    EXPECT_EQ(a.orientation.coeffs(), b.orientation.coeffs());
    EXPECT_EQ(a.tracking, b.tracking);
  }
}

TEST(SitePipeline, SetsAtDifferentHeightsAreToldApartByTheVolume) {
  // The same geometry 2.4 m apart in height: the wrong set puts the camera 2.4 m higher or lower,
  // out of a 2 m high flight volume.
  const SiteMap site{{setAt(7, {0, 0, -0.9}), setAt(9, {0, 0, 1.5})}};
  SitePipeline p(volume({0.2, -10, -1.1}, {20, 10, 0.9}), site);
  for (const int k : {0, 1}) {
    p.reset();
    const cv::Mat frame =
        render(site.sets[k], lookingAt({5, 1, 0.3}, site.sets[k].world_from_set.translation));
    const Fix f = p.process(frame, {1, kFrameNs});
    ASSERT_TRUE(f.valid()) << f.detail;
    EXPECT_EQ(f.led_set, site.sets[k].id);
    EXPECT_NEAR(f.position_m.z(), 0.3, 0.05);
  }
}

TEST(SitePipeline, IdenticalSetsNeedContinuityElseNoFix) {
  // Set 2 is set 1 moved 4 m along y; the volume ends at y = -3: seen from (8, 0.5), set 2's LEDs
  // taken for set 1's put the camera at y = -3.5, outside, so the first fix is set 2's. Flying
  // on to y = 1.1, set 1 would put it at y = -2.9, inside: only continuity keeps set 2.
  const SiteMap site = twoSets();
  SitePipeline p(volume({0.2, -3, -1.2}, {20, 8, 1.8}), site);
  const Eigen::Vector3d target = site.sets[1].world_from_set.translation;
  Fix f;
  for (int i = 0; i <= 30; ++i) {
    const Eigen::Vector3d eye(8, 0.5 + 0.02 * i, 0.2);
    f = p.process(render(site.sets[1], lookingAt(eye, target)),
                  {static_cast<std::uint64_t>(i), i * kFrameNs});
    ASSERT_TRUE(f.valid()) << i << ": " << f.detail;
    EXPECT_EQ(f.led_set, 2) << i;
    EXPECT_NEAR(f.position_m.y(), eye.y(), 0.05) << i;
  }
  // The same frame without the track: either set fits; no fix, never a guess.
  p.reset();
  f = p.process(render(site.sets[1], lookingAt({8, 1.1, 0.2}, target)), {31, 31 * kFrameNs});
  EXPECT_EQ(f.status, FixStatus::Ambiguous);
  EXPECT_EQ(f.detail, kUnknownSetDetail);
  EXPECT_EQ(f.led_set, kNoLedSet);
}

TEST(SiteView, OnlySetsWithinTheViewAndTheTurnSinceTheLastFixMayBeInView) {
  // A camera at (5, 0, 0) looking along -x at the set at the origin; another set 10 m behind it.
  SiteTrack track;
  track.position_m = {5, 0, 0};
  track.orientation = lookingAt({5, 0, 0}, {0, 0, 0}).rotation;
  track.position_sigma_m = 0.01;
  const LedSet ahead = setAt(1, {0, 0, 0});
  const LedSet behind = setAt(2, {15, 0, 0}, 180);
  const LedSet aside = setAt(3, {5, 6, 0}, -90);  // 90 deg off the axis
  const double view = maxViewAngleRad(CameraModel::reference());
  std::printf("reference camera: widest ray %.1f deg off the axis\n",
              view * 180 / std::numbers::pi);
  EXPECT_GT(view, 0.8);  // 47.5 deg to the image's side edge, more to the corners
  EXPECT_LT(view, 1.3);
  const PlausibilityParams plausibility;
  const SiteParams params;
  const double frame = 1.0 / 60;
  EXPECT_TRUE(setMayBeInView(ahead, track, frame, view, plausibility, params));
  EXPECT_FALSE(setMayBeInView(behind, track, frame, view, plausibility, params));
  EXPECT_FALSE(setMayBeInView(aside, track, frame, view, plausibility, params));
  // A quarter of a second later the vehicle may have turned 90 deg: the side set may be in view.
  EXPECT_TRUE(setMayBeInView(aside, track, 0.25, view, plausibility, params));
  // Within reach of the set the direction says nothing.
  track.position_m = {15.5, 0, 0};
  EXPECT_TRUE(setMayBeInView(behind, track, frame, view, plausibility, params));
}

TEST(SitePipeline, ASetOutOfViewOfTheLastFixIsNotRunAndGivesNoCandidate) {
  // Set 2 stands 10 m behind a camera that looks at set 1: after the first fix its Pipeline does
  // not run, and the fixes stay set 1's. (Taken for set 2's, set 1's LEDs put the camera at
  // x = 10 m, outside the volume: the first fix is known without continuity.)
  const SiteMap site{{setAt(1, {0, 0, 0}), setAt(2, {15, 0, 0}, 180)}};
  SitePipeline p(volume({0.2, -10, -1.2}, {9.5, 10, 1.8}), site);
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d eye(5, 0.5 + 0.02 * i, 0.2);
    const Fix f = p.process(render(site.sets[0], lookingAt(eye, {0, 0, 0})),
                            {static_cast<std::uint64_t>(i), i * kFrameNs});
    ASSERT_TRUE(f.valid()) << i << ": " << f.detail;
    EXPECT_EQ(f.led_set, 1);
    EXPECT_TRUE(p.ranSet(0));
    EXPECT_EQ(p.ranSet(1), i == 0) << i << ": only without a last fix";
  }
  // After a loss longer than continuity_s every set runs again.
  const Fix f = p.process(render(site.sets[0], lookingAt({5, 0.6, 0.2}, {0, 0, 0})),
                          {9, 9 * kFrameNs + 600'000'000});
  EXPECT_TRUE(f.valid()) << f.detail;
  EXPECT_TRUE(p.ranSet(1));
}

TEST(SitePipeline, TheSetsShareOneFullFrameSearch) {
  // Two sets in one frame, no tracking: the threshold, blob and triplet stages run once (the
  // second set's Pipeline reads the first's), and the fix is what unshared Pipelines give.
  // Set 2 is set 1 lifted 1.5 m: taken for it, set 1's LEDs put the camera above the volume.
  VisionConfig config = volume({0.2, -10, -1.2}, {20, 10, 1.0});
  config.tracking.enabled = false;
  const SiteMap site{{setAt(1, {0, 0, 0}), setAt(2, {0, 0, 1.5})}};
  SitePipeline p(config, site);
  const cv::Mat frame = render(site.sets[0], lookingAt({5, 0.5, 0.2}, {0, 0, 0}));
  const Fix f = p.process(frame, {1, kFrameNs});
  ASSERT_TRUE(f.valid()) << f.detail;
  ASSERT_TRUE(p.ranSet(0) && p.ranSet(1));
  VisionConfig alone = config;
  alone.leds = site.sets[0].leds;
  alone.world_from_tripod = site.sets[0].world_from_set;
  Pipeline one(alone);
  const Fix g = one.process(frame, {1, kFrameNs});
  ASSERT_TRUE(g.valid()) << g.detail;
  EXPECT_EQ(f.position_m, g.position_m);
  EXPECT_EQ(f.orientation.coeffs(), g.orientation.coeffs());
  EXPECT_EQ(f.blob_count, g.blob_count);
  // The threshold stage's clock of both sets together is that of one search: the second set
  // spent nothing on it (a search costs microseconds, so this cannot pass by chance twice).
  SharedSearch shared;
  Pipeline a(alone), b(alone);
  a.shareSearch(&shared);
  b.shareSearch(&shared);
  shared.frame = 1;
  const Fix fa = a.process(frame, {1, kFrameNs});
  const Fix fb = b.process(frame, {1, kFrameNs});
  EXPECT_GT(fa.timings.threshold_us, 0);
  EXPECT_EQ(fb.timings.threshold_us, 0);
  EXPECT_EQ(fb.timings.blobs_us, 0);
  EXPECT_EQ(fa.position_m, fb.position_m);
  EXPECT_EQ(fb.position_m, g.position_m);
  // The next frame is searched anew.
  shared.frame = 2;
  EXPECT_GT(b.process(frame, {2, 2 * kFrameNs}).timings.threshold_us, 0);
}

}  // namespace
}  // namespace irpos::vision

namespace irpos::vision {
namespace {

// The hall's mast geometry (sim/scenario_site.cpp): B 0.4 m out on a 0.3 m mast, 0.6 m arms.
LedLayout mastLeds() {
  LedLayout l;
  l.right_m = {0, -0.6, 0};
  l.front_m = {0.4, 0, 0.3};
  l.left_m = {0, 0.6, 0};
  return l;
}

// A camera at `range_m` from the set's origin, `azimuth_deg` off its front axis and
// `elevation_deg` above its LED plane, looking at the origin.
Pose viewOf(const LedSet& set, double range_m, double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * std::numbers::pi / 180,
               el = elevation_deg * std::numbers::pi / 180;
  const Eigen::Vector3d in_set(range_m * std::cos(el) * std::cos(az),
                               range_m * std::cos(el) * std::sin(az), range_m * std::sin(el));
  return lookingAt(set.world_from_set * in_set, set.world_from_set.translation);
}

TEST(SiteTriplets, TheConfiguredGeometryKeepsTheConfiguredGates) {
  const TripletParams configured;
  EXPECT_EQ(setTripletParams(configured, LedLayout{}, LedLayout{}), configured);
  // The mast's front LED stands out of the line AC farther than the tripod's seen from the same
  // views: its offset gate is wider, its t gates (B nearer the middle than the tripod's) are not
  // narrowed (seen steeply from above and aside, its raised B moves along AC more than the
  // tripod's), and nothing else changes.
  const TripletParams mast = setTripletParams(configured, LedLayout{}, mastLeds());
  EXPECT_GT(mast.max_middle_offset, configured.max_middle_offset);
  EXPECT_LT(mast.max_middle_offset, 2 * configured.max_middle_offset);
  EXPECT_LE(mast.min_middle_t, configured.min_middle_t);
  EXPECT_GE(mast.max_middle_t, configured.max_middle_t);
  TripletParams back = mast;
  back.max_middle_offset = configured.max_middle_offset;
  back.min_middle_t = configured.min_middle_t;
  back.max_middle_t = configured.max_middle_t;
  EXPECT_EQ(back, configured);
  // A set whose front LED is farther out than the tripod's reaches nearer the ends of AC.
  LedLayout long_front;
  long_front.front_m = {0.7, 0, 0};
  const TripletParams far = setTripletParams(configured, LedLayout{}, long_front);
  EXPECT_LT(far.min_middle_t, configured.min_middle_t);
  EXPECT_GT(far.max_middle_t, configured.max_middle_t);
}

TEST(SitePipeline, AMastSeenFromBelowIsFoundWithItsOwnTripletGates) {
  // The mast high on a wall seen from 20 deg below its LED plane, 50 deg off its axis, at 4.3 m
  // (the hall's frames 584-597): its front LED lies 0.55 |AC| off the line AC, where the tripod's
  // gates refuse the triple (no fix from any set). A tripod elsewhere in the map keeps the
  // configured gates.
  LedSet mast = setAt(2, {0, 0, 2.6});
  mast.leds = mastLeds();
  const SiteMap site{{setAt(1, {0, 8, 0.5}, -90), mast}};
  VisionConfig config = volume({0.2, -10, 0.3}, {20, 10, 3.0});
  config.tracking.enabled = false;
  SitePipeline p(config, site);
  const Pose truth = viewOf(mast, 4.3, 50, -20);
  const Fix f = p.process(render(mast, truth), {1, kFrameNs});
  ASSERT_TRUE(f.valid()) << f.detail;
  EXPECT_EQ(f.led_set, 2);
  EXPECT_LT((f.position_m - truth.translation).norm(), 0.05);
}

}  // namespace
}  // namespace irpos::vision

namespace irpos::vision {
namespace {

TEST(SitePipeline, AnotherSetsLedsWhereThePosePutsThemConfirmIt) {
  // Two identical tripods 1.5 m apart side by side, both in view from 5 m: each triple alone
  // gives a plausible pose (the other 1.5 m aside), so one set's Pipeline alone is AMBIGUOUS and
  // then holds its fixes for RivalParams::ambiguity_memory_s. With the other set's LEDs known
  // (other_sets_world_m, as SitePipeline fills it) only the true pose puts them onto blobs of
  // the frame: confirmed, no ambiguity to remember.
  const LedSet one = setAt(1, {0, 0, 0}), two = setAt(2, {0, 1.5, 0});
  VisionConfig config = volume({0.2, -10, -1.2}, {20, 10, 1.8});
  config.tracking.enabled = false;
  const Pose truth = lookingAt({5, 0.75, 0.3}, {0, 0.75, 0});
  cv::Mat frame = render(one, truth);
  frame = cv::max(frame, render(two, truth));
  Pipeline alone(config);
  EXPECT_EQ(alone.process(frame, {1, kFrameNs}).status, FixStatus::Ambiguous);
  const auto leds = two.leds.imageOrder();
  config.other_sets_world_m.push_back(
      {two.world_from_set * leds[0], two.world_from_set * leds[1], two.world_from_set * leds[2]});
  Pipeline told(config);
  for (int i = 1; i <= 3; ++i) {
    const Fix f = told.process(frame, {static_cast<std::uint64_t>(i), i * kFrameNs});
    ASSERT_TRUE(f.valid()) << i << ": " << f.detail;
    EXPECT_LT((f.position_m - truth.translation).norm(), 0.02);
  }
}

}  // namespace
}  // namespace irpos::vision

namespace irpos::vision {
namespace {

TEST(SiteContinuation, TheSiteFixPredictsAnotherSetsLedsAndTheirImageMotion) {
  // A camera at (5, 1, 0.3) looking at a set at the origin: the set's LEDs are where the camera
  // model projects them, and a set behind the camera is not in the image.
  const CameraModel cam = CameraModel::reference();
  const LedSet ahead = setAt(1, {0, 0, 0});
  const Pose pose = lookingAt({5, 1, 0.3}, {0, 0, 0});
  SiteTrack track{pose.translation, pose.rotation, 7 * kFrameNs, 0, 0.01, 7};
  const auto f = predictedFix(ahead, track, cam);
  ASSERT_TRUE(f.has_value());
  const auto leds = ahead.leds.imageOrder();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto px = project(cam, pose.inverse() * leds[i]);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(cv::norm(f->image_points_px[i] - *px), 0, 1e-9) << i;
  }
  EXPECT_EQ(f->stamp_ns, track.stamp_ns);
  EXPECT_EQ(f->sequence, 7u);
  EXPECT_EQ(f->position_m, pose.translation);
  EXPECT_NEAR(f->range_m, pose.translation.norm(), 1e-12);
  EXPECT_FALSE(predictedFix(setAt(2, {10, 1, 0.3}, 180), track, cam).has_value());
  // Turned by 1 deg over two frames: the LEDs move by ~fx * 1 deg / 2 per frame.
  SiteTrack later = track;
  later.orientation =
      track.orientation * Eigen::AngleAxisd(std::numbers::pi / 180, Eigen::Vector3d::UnitY());
  later.sequence = 9;
  const double step = predictedImageStepPx(ahead, track, later, cam);
  EXPECT_NEAR(step, cam.fx_px * std::numbers::pi / 180 / 2, 0.1 * step);
  EXPECT_EQ(predictedImageStepPx(ahead, later, track, cam), 0);  // sequence not increasing
}

TEST(SitePipeline, ASetWithoutATrackOfItsOwnFollowsTheSiteFix) {
  // Two tripods 3 m apart, the second 1.5 m higher (either taken for the other is outside the
  // volume). The second set's LEDs are hidden for three frames, then on one frame they are where
  // a camera 1.5 m aside would see them (a ghost), then where they are. Alone, its Pipeline (no
  // track of its own) takes the ghost's pose; the site refuses it (it does not continue the site
  // fix), but that pose is its Pipeline's track now, and its true pose on the next frames is
  // "moved faster than max_speed_mps" until loss_timeout_s, then a new track to confirm (a set
  // at a hand-over lost frames this way). Following the site fix, the ghost is too fast for it,
  // and its true pose is a fix from the first frame on: the fixes are joint again at once.
  const LedSet one = setAt(1, {0, 0, 0}), two = setAt(2, {0, 3, 1.5});
  const SiteMap site{{one, two}};
  VisionConfig config = volume({0.2, -10, -0.5}, {20, 10, 1.0});
  // The ghost is a second explanation of the frame for the first set's full-frame audit (two
  // triples, AMBIGUOUS): no audit, the first set keeps its tracked fix throughout.
  config.tracking.audit_every_frames = 0;
  SitePipeline p(config, site);
  const auto truthAt = [](int i) { return lookingAt({6, 1.5 + 0.01 * i, 0.3}, {0, 1.5, 0.75}); };
  constexpr int kGhost = 3;
  for (int i = 0; i <= 9; ++i) {
    const Pose truth = truthAt(i);
    cv::Mat frame = render(one, truth);
    Pose seen = truth;
    if (i == kGhost) seen.translation.y() -= 1.5;
    if (i >= kGhost) frame = cv::max(frame, render(two, seen));
    const Fix f = p.process(frame, {static_cast<std::uint64_t>(i), i * kFrameNs});
    ASSERT_TRUE(f.valid()) << i << ": " << f.detail;
    EXPECT_LT((f.position_m - truth.translation).norm(), 0.05) << i;
    if (i <= kGhost) {
      EXPECT_EQ(f.led_set, 1) << i;
      EXPECT_EQ(f.leds_in_pose, 3) << i;
      continue;
    }
    EXPECT_TRUE(p.setResult(1).valid()) << i << ": " << p.setResult(1).detail;
    EXPECT_EQ(f.leds_in_pose, 6) << i;
  }
}

}  // namespace
}  // namespace irpos::vision
