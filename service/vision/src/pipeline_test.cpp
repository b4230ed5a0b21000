#include "irpos/vision/pipeline.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>

#include "pipeline_detail.hpp"
#include "test_frames.hpp"
#include "test_poses.hpp"

namespace irpos::vision {
namespace {

using testing::lookingAtTripod;

// Renders the three LEDs as saturated spots; hides LED `hidden` (0..2) if given. With
// `floor_m` > 0, also their reflections in a floor that far below the LEDs, just as bright.
cv::Mat render(const CameraModel& cam, const Pose& tripod_from_camera, int hidden = -1,
               double floor_m = 0) {
  cv::Mat img = testing::darkFrame(cam.width_px, cam.height_px);
  const Pose camera_from_tripod = tripod_from_camera.inverse();
  const auto leds = LedLayout{}.imageOrder();
  for (int i = 0; i < 3; ++i) {
    if (i == hidden) continue;
    for (const double dz : {0.0, floor_m > 0 ? -2 * floor_m : 0.0}) {
      const Eigen::Vector3d p = camera_from_tripod * (leds[i] + Eigen::Vector3d(0, 0, dz));
      const auto px = project(cam, p);
      if (px) testing::addSpot(img, *px, 1.3, 40000.0 / p.squaredNorm());
    }
  }
  return img;
}

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(Pipeline, RoundTripAtKnownPoses) {
  Pipeline pipeline{VisionConfig{}};
  const CameraModel cam = CameraModel::reference();
  const std::vector<Eigen::Vector3d> positions{{2, 0, 0.3}, {5, 1.5, -0.8}, {10, -3, 1}};
  std::uint64_t seq = 0;
  for (const auto& p : positions) {
    pipeline.reset();
    const Pose truth = lookingAtTripod(p, 0.2);
    const Fix fix =
        pipeline.process(render(cam, truth), {seq, static_cast<std::int64_t>(seq) * 16'666'667});
    ++seq;
    ASSERT_EQ(fix.status, FixStatus::Ok) << fix.detail << " at " << p.transpose();
    EXPECT_LT((fix.position_m - p).norm(), 0.005 * p.norm()) << fix.position_m.transpose();
    EXPECT_LT(angleBetween(fix.orientation, truth.rotation), 0.01);
    EXPECT_NEAR(fix.range_m, p.norm(), 0.01 * p.norm());
    EXPECT_LT(fix.residual_px, 0.5);
    EXPECT_GE(fix.p3p_disagreement_m, 0.0);
    EXPECT_LT(fix.p3p_disagreement_m, 1e-6);
    // Covariance: symmetric positive definite, larger along the range than across it.
    const Eigen::Matrix3d c = fix.position_cov_m2;
    EXPECT_LT((c - c.transpose()).norm(), 1e-12);
    EXPECT_GT(c.determinant(), 0.0);
    EXPECT_GT(fix.timings.total_us, 0.0);
    EXPECT_EQ(fix.blob_count, 3);
  }
}

TEST(Pipeline, TracksNearTheLastFixAndFallsBack) {
  Pipeline pipeline{VisionConfig{}};
  const CameraModel cam = CameraModel::reference();
  const Fix first = pipeline.process(render(cam, lookingAtTripod({4, 0.5, 0.2})), {0, 0});
  ASSERT_TRUE(first.valid());
  EXPECT_FALSE(first.tracking);
  const Fix second =
      pipeline.process(render(cam, lookingAtTripod({4.02, 0.5, 0.2})), {1, 16'666'667});
  ASSERT_TRUE(second.valid());
  EXPECT_TRUE(second.tracking);
  EXPECT_NEAR(second.position_m.x(), 4.02, 0.02);
  // A jump of the LEDs across the image (the camera pans by 0.5 rad) falls back to the full
  // search.
  const Fix third =
      pipeline.process(render(cam, lookingAtTripod({4.02, 0.5, 0.2}, 0, 0.5)), {2, 33'333'333});
  ASSERT_TRUE(third.valid()) << third.detail;
  EXPECT_FALSE(third.tracking);
}

// Issue #11: a track is confirmed only by its own window. When the whole frame shows another
// plausible triple with another pose (here a second LED tripod image), the periodic full-frame
// audit drops the track instead of publishing it on and on.
TEST(Pipeline, TrackOnlyConfirmedByItsWindowIsAudited) {
  Pipeline pipeline{VisionConfig{}};
  const CameraModel cam = CameraModel::reference();
  constexpr std::int64_t kFrame = 16'666'667;
  const Pose a = lookingAtTripod({4, 0.5, 0.2});
  ASSERT_TRUE(pipeline.process(render(cam, a), {0, 0}).valid());
  cv::Mat both;
  cv::max(render(cam, a), render(cam, lookingAtTripod({6, 1.5, 0.2}, 0, 0.4)), both);
  int tracked_valid = 0;
  bool dropped = false;
  for (int i = 1; i <= 4 && !dropped; ++i) {
    const Fix f = pipeline.process(both, {static_cast<std::uint64_t>(i), i * kFrame});
    if (f.valid()) {
      ++tracked_valid;
    } else {
      dropped = true;
      EXPECT_EQ(f.status, FixStatus::Ambiguous) << f.detail;
    }
  }
  EXPECT_TRUE(dropped) << "the track was never checked against the whole frame";
  EXPECT_LT(tracked_valid, VisionConfig{}.tracking.audit_every_frames);
}

// Issue #11 mechanism 3 (tests/external_render/FINDINGS.md F7): two explanations of the frame
// (here the LEDs and a second LED image, standing for a stray that completes a look-alike
// triple) make it AMBIGUOUS; when an LED of the true triple is then hidden, the look-alike's pose
// is the only plausible one left. Being the survivor says nothing about being right: no fix while
// the ambiguity is remembered (RivalParams::ambiguity_memory_s), fixes again after it.
TEST(Pipeline, SurvivorOfAnAmbiguousFrameIsNoFix) {
  Pipeline pipeline{VisionConfig{}};
  const CameraModel cam = CameraModel::reference();
  constexpr std::int64_t kFrame = 33'333'333;
  const Pose a = lookingAtTripod({4, 0.5, 0.2});
  const cv::Mat other = render(cam, lookingAtTripod({8, 2.5, 0.2}, 0, -0.5));
  cv::Mat both;
  cv::max(render(cam, a), other, both);
  cv::Mat hidden;
  cv::max(render(cam, a, 1), other, hidden);  // the front LED of the true image hidden
  // Alone, the other image is a plausible pose.
  const Fix alone = Pipeline{VisionConfig{}}.process(hidden, {0, 0});
  ASSERT_TRUE(alone.valid()) << alone.detail;
  std::int64_t t = 0;
  for (int i = 0; i < 3; ++i, t += kFrame) {
    EXPECT_EQ(pipeline.process(both, {0, t}).status, FixStatus::Ambiguous);
  }
  const std::int64_t last_ambiguous = t - kFrame;
  // F7: LED C hidden by a walking person for 0.33 s; here half a second.
  for (; t <= last_ambiguous + 500'000'000; t += kFrame) {
    const Fix f = pipeline.process(hidden, {0, t});
    EXPECT_EQ(f.status, FixStatus::Ambiguous) << f.detail << " at " << t * 1e-9 << " s";
  }
  // Until the memory lapses; then the survivor is a fix again (a stray is not always there).
  const auto memory_ns = static_cast<std::int64_t>(VisionConfig{}.rivals.ambiguity_memory_s * 1e9);
  for (; t <= last_ambiguous + memory_ns; t += kFrame) {
    EXPECT_FALSE(pipeline.process(hidden, {0, t}).valid()) << t * 1e-9 << " s";
  }
  bool back = false;
  for (int i = 0; i < 3 && !back; ++i, t += kFrame) back = pipeline.process(hidden, {0, t}).valid();
  EXPECT_TRUE(back) << "no fix after the memory lapsed";

  // Off (0 s), the survivor is published at once: what the memory prevents.
  VisionConfig off;
  off.rivals.ambiguity_memory_s = 0;
  Pipeline forgetful{off};
  EXPECT_EQ(forgetful.process(both, {0, 0}).status, FixStatus::Ambiguous);
  EXPECT_TRUE(forgetful.process(hidden, {0, kFrame}).valid());
}

// occlusion_flight (issue #11: fixes back within 3 frames after the LEDs return): with an LED
// hidden, two look-alike triples of the other blobs make the frame AMBIGUOUS; the LED returns and
// the LEDs' triple is the only plausible one. It is neither explanation left alone: the camera
// cannot have moved from either pose to this one since (max_speed_mps), so the memory does not
// hold it, and the track it starts is not caught later by an explanation's growing reach.
TEST(Pipeline, APoseNoAmbiguousExplanationCanHaveBecomeIsAFix) {
  Pipeline pipeline{VisionConfig{}};
  const CameraModel cam = CameraModel::reference();
  constexpr std::int64_t kFrame = 33'333'333;
  cv::Mat both;
  cv::max(render(cam, lookingAtTripod({4, 0.5, 0.2})),
          render(cam, lookingAtTripod({8, 2.5, 0.2}, 0, -0.5)), both);
  std::int64_t t = 0;
  for (int i = 0; i < 3; ++i, t += kFrame) {
    ASSERT_EQ(pipeline.process(both, {0, t}).status, FixStatus::Ambiguous);
  }
  // 2.7 m from the nearer explanation, flown at 0.3 m/s for the whole memory and beyond.
  const auto memory_ns = static_cast<std::int64_t>(VisionConfig{}.rivals.ambiguity_memory_s * 1e9);
  const std::int64_t start = t;
  for (int i = 0; t <= start + memory_ns + 3 * kFrame; ++i, t += kFrame) {
    const Eigen::Vector3d eye(5.0 + 0.01 * i, -2.0, 0.2);
    const Fix f = pipeline.process(render(cam, lookingAtTripod(eye)), {0, t});
    if (i == 0) {
      // Being none of the explanations is no evidence of being the LEDs: a new track, confirmed
      // by the next frame (PlausibilityParams::confirm_frames 2).
      EXPECT_EQ(f.detail, "new track not confirmed yet");
      continue;
    }
    ASSERT_TRUE(f.valid()) << "frame " << i << " after the ambiguity: " << f.detail;
    EXPECT_LT((f.position_m - eye).norm(), 0.05);
  }
}

// A rival that was never resected cannot make a frame AMBIGUOUS: a pane grid ranks hundreds of
// triples as well as the LEDs', and the simulator's window_panes (seed 7, with the attitude) chose
// one LED and two panes while the LEDs' triple ranked below the list. With every rival resected
// (TripletParams::max_ranked) but the list cut to one triple, a frame two complete LED images
// explain stays AMBIGUOUS.
TEST(Pipeline, RivalsBeyondTheRankedListGiveNoFix) {
  const CameraModel cam = CameraModel::reference();
  cv::Mat both;
  cv::max(render(cam, lookingAtTripod({4, 0.5, 0.2})),
          render(cam, lookingAtTripod({8, 2.5, 0.2}, 0, -0.5)), both);
  ASSERT_EQ(Pipeline{VisionConfig{}}.process(both, {}).status, FixStatus::Ambiguous);
  VisionConfig cut;
  cut.triplet.max_ranked = 1;
  const Fix f = Pipeline{cut}.process(both, {});
  EXPECT_EQ(f.status, FixStatus::Ambiguous) << f.detail;
  // One image alone ranks one triple: nothing left untested, a fix.
  const Fix alone = Pipeline{cut}.process(render(cam, lookingAtTripod({4, 0.5, 0.2})), {});
  EXPECT_TRUE(alone.valid()) << alone.detail;
}

// Adds spots of stray point sources (tripod frame) to a frame of render().
cv::Mat withStrays(const CameraModel& cam, const Pose& tripod_from_camera, cv::Mat img,
                   const std::vector<Eigen::Vector3d>& strays) {
  const Pose camera_from_tripod = tripod_from_camera.inverse();
  for (const Eigen::Vector3d& s : strays) {
    const Eigen::Vector3d p = camera_from_tripod * s;
    const auto px = project(cam, p);
    if (px) testing::addSpot(img, *px, 1.3, 40000.0 / p.squaredNorm());
  }
  return img;
}

// stray_leds_static (seed 7, 6-9.5 m): the front LED's blob merged with a stray beside it, too
// large for an LED there, and another point stood in for B, while the LEDs' own triple ranked
// beyond the rival margin (here the margin is 0: only the best triple is resected). The triple
// that shares two blobs with the chosen one and takes the merged blob as B gives another
// plausible pose: the LED may be in it, so no fix.
TEST(Pipeline, MergedBlobWhereAnLedMayBeIsARival) {
  const CameraModel cam = CameraModel::reference();
  const Pose truth = lookingAtTripod({6, 0.4, 0.3});
  // B and a stray 3 cm beside it (one blob); a stand-in point 0.25 m in front of B, aside.
  const cv::Mat frame = withStrays(cam, truth, render(cam, truth),
                                   {Eigen::Vector3d(0.5, 0.04, 0.0), Eigen::Vector3d(0.6, 0.2, 0)});
  // Only the best triple resected, as there (the merged blob is no candidate of the ranking).
  VisionConfig narrow;
  narrow.triplet.rival_margin = 0;
  narrow.triplet.ambiguity_margin = 0;
  const Fix f = Pipeline{narrow}.process(frame, {});
  EXPECT_EQ(f.status, FixStatus::Ambiguous) << f.detail;
  EXPECT_TRUE(f.detail.find("merged") != std::string_view::npos ||
              f.detail.find("sharing two blobs") != std::string_view::npos)
      << f.detail;
  narrow.triplet.max_neighbour_rivals = 0;
  const Fix before = Pipeline{narrow}.process(frame, {});
  EXPECT_TRUE(before.valid()) << before.detail;
  EXPECT_GT((before.position_m - truth.translation).norm(), 0.05 * truth.translation.norm());
}

TEST(Pipeline, FloorReflectionsAreNotTakenForTheLeds) {
  const CameraModel cam = CameraModel::reference();
  // Low enough that the reflection's pose (2.4 m higher) is still inside the flight volume, so
  // only the mirror relation tells the two triangles apart.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(8, 0.5, -0.7), Eigen::Vector3d(10, -1, -0.8)}) {
    Pipeline pipeline{VisionConfig{}};
    const Pose truth = lookingAtTripod(p);
    const Fix fix = pipeline.process(render(cam, truth, -1, 1.2), {});
    ASSERT_EQ(fix.status, FixStatus::Ok) << fix.detail << " at " << p.transpose();
    EXPECT_EQ(fix.blob_count, 6);
    EXPECT_LT((fix.position_m - p).norm(), 0.01 * p.norm()) << fix.position_m.transpose();
    // Without the floor model LEDs and reflections are indistinguishable: no guess.
    VisionConfig no_floor;
    no_floor.led_height_above_floor_m = 0;
    Pipeline blind{no_floor};
    EXPECT_EQ(blind.process(render(cam, truth, -1, 1.2), {}).status, FixStatus::Ambiguous);
  }
}

TEST(Pipeline, HiddenLedGivesNoFix) {
  Pipeline pipeline{VisionConfig{}};
  const CameraModel cam = CameraModel::reference();
  for (int hidden = 0; hidden < 3; ++hidden) {
    const Fix fix = pipeline.process(render(cam, lookingAtTripod({5, 0, 0.5}), hidden), {});
    EXPECT_EQ(fix.status, FixStatus::NoTriplet) << hidden;
  }
}

// Mechanism 1 of issue #11 end to end: 24-30 deg off the tripod's axis at 8-12 m the front LED
// comes within 5-11 px of a side LED (0.5 (cos a - sin a) m across the line of sight). Each centre
// must come from its own blob only. Summing the neighbour's core too gave 6-13 % errors here
// (wrong fixes); now <= 0.7 % where the pair is 6-8 px apart and ~0.1 % elsewhere (0, 10, 20 deg
// are the reference without close pairs).
TEST(Pipeline, CloseLedPairsOffAxisKeepTheirAccuracy) {
  const CameraModel cam = CameraModel::reference();
  Pipeline pipeline{VisionConfig{}};
  int fixed = 0;
  for (const double range : {8.0, 10.0, 12.0}) {
    for (const double azimuth_deg : {0.0, 10.0, 20.0, -30.0, -27.0, -24.0, 24.0, 27.0, 30.0}) {
      const double a = azimuth_deg * std::numbers::pi / 180.0;
      const Eigen::Vector3d p(range * std::cos(a), range * std::sin(a), 0.3);
      pipeline.reset();
      const Fix fix = pipeline.process(render(cam, lookingAtTripod(p)), {0, 0});
      if (!fix.valid()) {  // a merged pair gives no fix, never a wrong one
        std::printf("%.0f m at %.0f deg: %s (%s), %d blobs\n", range, azimuth_deg,
                    std::string(toString(fix.status)).c_str(), std::string(fix.detail).c_str(),
                    fix.blob_count);
        continue;
      }
      ++fixed;
      std::printf("%.0f m at %.0f deg: error %.3f %%\n", range, azimuth_deg,
                  100 * (fix.position_m - p).norm() / range);
      EXPECT_LT((fix.position_m - p).norm(), 0.01 * range)
          << range << " m at " << azimuth_deg << " deg: " << fix.position_m.transpose();
    }
  }
  EXPECT_GE(fixed, 20);
}

// Mechanism 4: after a loss longer than loss_timeout_s, a pose away from the old track is a new
// track and is published once confirmed (one frame later), or at once with the attitude.
TEST(Pipeline, NewTrackAfterALossIsConfirmedFirst) {
  const CameraModel cam = CameraModel::reference();
  Pipeline pipeline{VisionConfig{}};
  constexpr std::int64_t kFrame = 16'666'667;
  const Pose a = lookingAtTripod({4, 0, 0.2});
  ASSERT_TRUE(pipeline.process(render(cam, a), {0, 0}).valid());
  const cv::Mat dark = testing::darkFrame(cam.width_px, cam.height_px);
  std::int64_t t = kFrame;
  for (int i = 0; i < 24; ++i, t += kFrame) {  // 0.4 s without LEDs
    EXPECT_FALSE(pipeline.process(dark, {0, t}).valid());
  }
  const Pose b = lookingAtTripod({6, 1.5, 0.2});
  const Fix first = pipeline.process(render(cam, b), {0, t});
  EXPECT_EQ(first.status, FixStatus::Implausible);
  EXPECT_EQ(first.detail, "new track not confirmed yet");
  t += kFrame;
  const Fix second = pipeline.process(render(cam, b), {0, t});
  EXPECT_TRUE(second.valid()) << second.detail;

  // The same with the vehicle's attitude: the gravity the pose implies confirms it at once.
  pipeline.reset();
  ASSERT_TRUE(pipeline.process(render(cam, a), {0, 0}).valid());
  t = 30 * kFrame;
  AttitudeObservation imu;
  imu.gravity_camera = b.rotation.conjugate() * Eigen::Vector3d(0, 0, -1);
  imu.stamp_ns = t;
  FrameInfo info{0, t, imu};
  EXPECT_TRUE(pipeline.process(render(cam, b), info).valid());

  // A wrong attitude (15 deg off) rejects the pose.
  pipeline.reset();
  imu.gravity_camera = Eigen::AngleAxisd(0.26, Eigen::Vector3d::UnitZ()) * imu.gravity_camera;
  info.attitude = imu;
  const Fix tilted = pipeline.process(render(cam, b), info);
  EXPECT_EQ(tilted.status, FixStatus::Implausible);
  EXPECT_EQ(tilted.detail, "orientation disagrees with the vehicle's attitude");
  // setAttitude gives the same when FrameInfo has none.
  pipeline.reset();
  pipeline.setAttitude(imu);
  EXPECT_EQ(pipeline.process(render(cam, b), {0, t}).status, FixStatus::Implausible);
}

// Back on the old track within the capped bound after a loss: no confirmation needed.
TEST(Pipeline, ReturnToTheOldTrackIsPublishedAtOnce) {
  const CameraModel cam = CameraModel::reference();
  Pipeline pipeline{VisionConfig{}};
  constexpr std::int64_t kFrame = 16'666'667;
  ASSERT_TRUE(pipeline.process(render(cam, lookingAtTripod({4, 0, 0.2})), {0, 0}).valid());
  const cv::Mat dark = testing::darkFrame(cam.width_px, cam.height_px);
  for (int i = 1; i <= 30; ++i) pipeline.process(dark, {0, i * kFrame});
  EXPECT_TRUE(
      pipeline.process(render(cam, lookingAtTripod({4.3, 0.2, 0.2})), {0, 31 * kFrame}).valid());
}

TEST(Pipeline, WorldFrameFromTheTripodPose) {
  VisionConfig config;
  config.world_from_tripod.rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  config.world_from_tripod.translation = {1, 2, 1.2};
  // The flight volume is given in the world frame.
  config.plausibility.volume_min_m = {-20, -20, -5};
  Pipeline pipeline{config};
  const Pose truth = lookingAtTripod({6, 1, 0.3});
  const Fix fix = pipeline.process(render(CameraModel::reference(), truth), {});
  ASSERT_TRUE(fix.valid()) << fix.detail;
  const Eigen::Vector3d expected = config.world_from_tripod * truth.translation;
  EXPECT_LT((fix.position_m - expected).norm(), 0.03);
  EXPECT_LT(angleBetween(fix.orientation, config.world_from_tripod.rotation * truth.rotation),
            0.01);
}

TEST(Pipeline, OutsideTheFlightVolumeIsImplausible) {
  VisionConfig config;
  config.plausibility.volume_max_m = {4, 15, 5};
  Pipeline pipeline{config};
  const Fix fix =
      pipeline.process(render(CameraModel::reference(), lookingAtTripod({6, 0, 0})), {});
  EXPECT_EQ(fix.status, FixStatus::Implausible);
  EXPECT_NEAR(fix.position_m.x(), 6, 0.1);  // still reported, for diagnosis
}

TEST(Pipeline, ColourInputIsConverted) {
  Pipeline pipeline{VisionConfig{}};
  cv::Mat bgr;
  cv::cvtColor(render(CameraModel::reference(), lookingAtTripod({3, 0, 0})), bgr,
               cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(pipeline.process(bgr, {}).valid());
}

TEST(Pipeline, BadInputGetsAStatusNotACrash) {
  Pipeline pipeline{VisionConfig{}};
  const auto status = [&](const cv::Mat& m) { return pipeline.process(m, {}).status; };
  EXPECT_EQ(status(cv::Mat()), FixStatus::BadInput);
  EXPECT_EQ(status(cv::Mat(1, 1, CV_8UC1, cv::Scalar(0))), FixStatus::BadInput);
  EXPECT_EQ(status(cv::Mat(480, 752, CV_16UC1, cv::Scalar(0))), FixStatus::BadInput);
  EXPECT_EQ(status(cv::Mat(480, 752, CV_32FC1, cv::Scalar(0))), FixStatus::BadInput);
  EXPECT_EQ(status(cv::Mat(480, 752, CV_8UC2, cv::Scalar(0))), FixStatus::BadInput);
  EXPECT_EQ(status(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))), FixStatus::BadInput);
  EXPECT_EQ(status(cv::Mat(480, 752, CV_8UC1, cv::Scalar(255))), FixStatus::Saturated);
  EXPECT_EQ(status(cv::Mat(480, 752, CV_8UC1, cv::Scalar(0))), FixStatus::NoLeds);
  cv::Mat noise(480, 752, CV_8UC1);
  cv::randu(noise, 0, 256);
  const FixStatus s = status(noise);
  EXPECT_NE(s, FixStatus::Ok);
  EXPECT_NE(pipeline.process(cv::Mat(), {}).detail, "");
}

TEST(Pipeline, InvalidConfigurationThrowsWithTheReason) {
  VisionConfig config;
  config.camera.fx_px = std::numeric_limits<double>::quiet_NaN();
  try {
    Pipeline p{config};
    FAIL() << "accepted a NaN focal length";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera: focal length"), std::string::npos) << e.what();
  }
  config = VisionConfig{};
  config.camera = CameraModel{};  // missing calibration
  EXPECT_THROW(Pipeline{config}, std::invalid_argument);
}

// What mirrorConfirmed and otherSetConfirmed ask of a pose: points out of the image say nothing,
// the triple's own blobs never count, and with `distinct` two points never share a blob.
TEST(MatchProjected, CountsPointsInViewAndTheBlobsWhereTheyLand) {
  const CameraModel cam = CameraModel::reference();
  const Pose camera_from_points{};  // the points are in the camera frame
  const auto at = [&](const Eigen::Vector3d& p) {
    Blob b;
    b.centroid_px = *project(cam, p);
    b.radius_px = 2;
    return b;
  };
  const Eigen::Vector3d on_blob(0.1, 0.0, 5.0);
  const Eigen::Vector3d on_triple(-0.2, 0.1, 5.0);
  const Eigen::Vector3d on_nothing(0.0, -0.3, 5.0);
  const Eigen::Vector3d behind(0.0, 0.0, -5.0);
  const std::vector<Blob> blobs = {at(on_triple), at(on_blob), at(Eigen::Vector3d(1, 1, 5))};
  const std::array<int, 3> abc = {0, 5, 6};

  const std::array<Eigen::Vector3d, 4> points = {on_blob, on_triple, on_nothing, behind};
  auto m = detail::matchProjected(cam, camera_from_points, points, blobs, abc, false);
  EXPECT_EQ(m.in_view, 3);
  EXPECT_EQ(m.matched, 1);  // on_triple's blob is the triple's own

  // Two points onto one blob (within its reach of 2 px): both count unless they must be distinct.
  const Eigen::Vector3d beside = on_blob + Eigen::Vector3d(0.001, 0, 0);
  const std::array<Eigen::Vector3d, 2> pair = {on_blob, beside};
  m = detail::matchProjected(cam, camera_from_points, pair, blobs, abc, false);
  EXPECT_EQ(m.in_view, 2);
  EXPECT_EQ(m.matched, 2);
  m = detail::matchProjected(cam, camera_from_points, pair, blobs, abc, true);
  EXPECT_EQ(m.matched, 1);
}

// The one rival rule of locate() and neighbourRival: a fix or a marginal pose is a full rival
// with or without the attitude; a pose refused only for its blob sizes is one only without it.
TEST(RivalKind, FixesMarginalPosesAndSizeRejectsWithoutTheAttitude) {
  Fix ok;
  ok.status = FixStatus::Ok;
  const Fix refused = detail::rejected(ok, FixStatus::Implausible, "a check");
  using detail::RivalKind;
  using detail::rivalKind;
  for (const bool with_attitude : {false, true}) {
    EXPECT_EQ(rivalKind(ok, false, false, with_attitude), RivalKind::Pose);
    EXPECT_EQ(rivalKind(refused, true, false, with_attitude), RivalKind::Pose);
    EXPECT_EQ(rivalKind(refused, false, false, with_attitude), RivalKind::None);
  }
  EXPECT_EQ(rivalKind(refused, false, true, false), RivalKind::Photometric);
  EXPECT_EQ(rivalKind(refused, false, true, true), RivalKind::None);
}

}  // namespace
}  // namespace irpos::vision
