#include "irpos/vision/joint.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <vector>

#include "irpos/vision/pipeline.hpp"
#include "irpos/vision/site.hpp"
#include "test_poses.hpp"

namespace irpos::vision {
namespace {

using testing::lookingAt;

LedSet setAt(int id, const Eigen::Vector3d& t, double yaw_deg) {
  LedSet s;
  s.id = id;
  s.world_from_set.translation = t;
  s.world_from_set.rotation = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ());
  return s;
}

// Two tripods 3 m apart, both facing a camera 5 m out, both in view.
struct Scene {
  CameraModel camera = CameraModel::reference();
  SiteMap site{{setAt(1, {0, -1.5, 0.5}, 0), setAt(2, {0.3, 1.5, 1.0}, -10)}};
  Pose truth = lookingAt({5, 0.2, 1.4}, {0, 0, 0.8});

  std::vector<JointPoint> points(std::size_t set) const {
    std::vector<JointPoint> out;
    const Pose camera_from_world = truth.inverse();
    for (const auto& led : site.sets[set].leds.imageOrder()) {
      const Eigen::Vector3d w = site.sets[set].world_from_set * led;
      out.push_back({w, *project(camera, camera_from_world * w)});
    }
    return out;
  }
  std::vector<JointPoint> all() const {
    auto a = points(0);
    const auto b = points(1);
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }
};

double largestSigma(const Eigen::Matrix3d& cov) {
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues().maxCoeff());
}

TEST(JointSolve, ExactPointsGiveTheExactPose) {
  const Scene s;
  // From a start off by 5 cm and 1 deg, as a single-set pose may be.
  Pose start = s.truth;
  start.translation += Eigen::Vector3d(0.05, -0.03, 0.02);
  start.rotation = start.rotation * Eigen::AngleAxisd(0.017, Eigen::Vector3d(1, 2, 3).normalized());
  const auto all = s.all();
  const auto j = solveJoint(s.camera, all, start);
  ASSERT_TRUE(j.has_value());
  EXPECT_LT((j->world_from_camera.translation - s.truth.translation).norm(), 1e-9);
  EXPECT_LT(j->world_from_camera.rotation.angularDistance(s.truth.rotation), 1e-9);
  EXPECT_LT(j->residual_px, 1e-6);
  EXPECT_GT(j->iterations, 1);
}

TEST(JointSolve, ThreePointsAreNotEnough) {
  const Scene s;
  const auto three = s.points(0);
  EXPECT_FALSE(solveJoint(s.camera, three, s.truth).has_value());
}

TEST(JointSolve, AllPointsShrinkTheCovarianceAndTheError) {
  const Scene s;
  // The covariance of one set's three points is the single-set one (six equations, six
  // unknowns: the same first-order propagation); six points of two sets give less.
  const auto one = solveJoint(
      s.camera,
      [&] {
        auto p = s.points(0);
        p.push_back(s.points(1)[1]);  // four points: the least the joint solve takes
        return p;
      }(),
      s.truth);
  const auto two = solveJoint(s.camera, s.all(), s.truth);
  ASSERT_TRUE(one && two);
  EXPECT_LT(largestSigma(two->position_cov_m2), 0.8 * largestSigma(one->position_cov_m2));
  // And the errors of noisy centroids follow it: RMS over 200 draws of 0.05 px noise.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  double sq_one = 0, sq_two = 0;
  for (int n = 0; n < 200; ++n) {
    auto a = s.points(0), b = s.all();
    for (auto* v : {&a, &b}) {
      for (auto& p : *v) p.image_px += cv::Point2d(noise(rng), noise(rng));
    }
    // One set alone: its own exact P3P pose is what Gauss-Newton gives on three points with a
    // fourth of zero weight; use the same solver with the other set's middle LED, noisy too.
    a.push_back(b[4]);
    const auto ja = solveJoint(s.camera, a, s.truth), jb = solveJoint(s.camera, b, s.truth);
    ASSERT_TRUE(ja && jb);
    sq_one += (ja->world_from_camera.translation - s.truth.translation).squaredNorm();
    sq_two += (jb->world_from_camera.translation - s.truth.translation).squaredNorm();
  }
  EXPECT_LT(sq_two, 0.8 * sq_one);
}

// The site layer: two sets' valid fixes of one pose are joined; a second set whose triple does
// not fit the first pose is not.
Fix fixOf(const Scene& s, std::size_t set, const Pose& pose) {
  Fix f;
  f.status = FixStatus::Ok;
  f.position_m = pose.translation;
  f.orientation = pose.rotation;
  const auto pts = s.points(set);
  for (std::size_t i = 0; i < 3; ++i) f.image_points_px[i] = pts[i].image_px;
  f.position_cov_m2 = Eigen::Matrix3d::Identity() * 1e-4;
  f.led_set = static_cast<std::uint8_t>(s.site.sets[set].id);
  f.leds_in_pose = 3;
  return f;
}

VisionConfig wideVolume() {
  VisionConfig c;
  c.plausibility.volume_min_m = {-20, -20, -5};
  c.plausibility.volume_max_m = {20, 20, 10};
  return c;
}

TEST(JoinSets, TwoSetsOfOnePoseGiveTheJointFix) {
  const Scene s;
  Pose off = s.truth;
  off.translation += Eigen::Vector3d(0.02, 0.01, 0);
  const std::vector<Fix> per_set{fixOf(s, 0, off), fixOf(s, 1, s.truth)};
  const std::vector<int> same{0, 1};
  const auto j = joinSets(per_set[0], per_set, same, s.site, wideVolume(), SiteParams{});
  ASSERT_TRUE(j.has_value());
  EXPECT_EQ(j->led_set, 1);
  EXPECT_EQ(j->joint_led_set, 2);
  EXPECT_EQ(j->leds_in_pose, 6);
  EXPECT_LT((j->position_m - s.truth.translation).norm(), 1e-9);
}

TEST(JoinSets, ASecondSetThatDoesNotFitThePoseIsNotJoined) {
  const Scene s;
  std::vector<Fix> per_set{fixOf(s, 0, s.truth), fixOf(s, 1, s.truth)};
  const std::vector<int> same{0, 1};
  // Set 2's blobs 4 px off where the pose puts its LEDs (its own triple resects to a pose close
  // enough to pass samePose, but not to the points of set 1).
  for (auto& p : per_set[1].image_points_px) p += cv::Point2d(4, -3);
  EXPECT_FALSE(joinSets(per_set[0], per_set, same, s.site, wideVolume(), SiteParams{}));
  // A triple that takes one of set 1's blobs is a mixed explanation, never joined.
  per_set[1] = fixOf(s, 1, s.truth);
  per_set[1].image_points_px[0] = per_set[0].image_points_px[2];
  EXPECT_FALSE(joinSets(per_set[0], per_set, same, s.site, wideVolume(), SiteParams{}));
  // Nor is a set whose own pipeline gave no valid fix.
  per_set[1] = fixOf(s, 1, s.truth);
  per_set[1].status = FixStatus::Implausible;
  EXPECT_FALSE(joinSets(per_set[0], per_set, same, s.site, wideVolume(), SiteParams{}));
}

}  // namespace
}  // namespace irpos::vision
