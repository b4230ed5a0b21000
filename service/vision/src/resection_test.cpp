#include "irpos/vision/resection.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "test_poses.hpp"

namespace irpos::vision {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

LedPoints defaultLeds() {
  return LedLayout{}.imageOrder();
}

using testing::lookingAt;

Bearings bearingsAt(const Pose& tripod_from_camera, const LedPoints& leds) {
  const Pose camera_from_tripod = tripod_from_camera.inverse();
  Bearings b;
  for (std::size_t i = 0; i < 3; ++i) b[i] = (camera_from_tripod * leds[i]).normalized();
  return b;
}

std::array<Eigen::Vector2d, 3> normalizedPoints(const Bearings& b) {
  std::array<Eigen::Vector2d, 3> xy;
  for (std::size_t i = 0; i < 3; ++i) xy[i] = {b[i].x() / b[i].z(), b[i].y() / b[i].z()};
  return xy;
}

double rotationAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.conjugate() * b).angle();
}

// Random admissible poses: 1..15 m in front, azimuth +-40 deg, height +-1.5 m, looking at a point
// near the tripod centre, roll +-80 deg.
class PoseSampler {
 public:
  explicit PoseSampler(unsigned seed) : rng_(seed) {}

  Pose operator()() {
    const LedPoints leds = defaultLeds();
    for (;;) {
      const double range = uniform(1.0, 15.0);
      const double azimuth = uniform(-40.0, 40.0) * kDeg;
      const Eigen::Vector3d centre(range * std::cos(azimuth), range * std::sin(azimuth),
                                   uniform(-1.5, 1.5));
      const Eigen::Vector3d target(uniform(-0.2, 0.2), uniform(-0.2, 0.2), uniform(-0.2, 0.2));
      const Pose pose = lookingAt(centre, target, uniform(-80.0, 80.0) * kDeg);
      // Close and steep, a large roll can swap A and C in the image; such poses are excluded by
      // the paper's constraints, so they are not round-trip cases.
      if (isAdmissible(pose, leds)) return pose;
    }
  }

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  double normal(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng_); }

 private:
  std::mt19937 rng_;
};

// ---------------------------------------------------------------------------------------------
// Angles

TEST(ResectionAngles, OnAxisLevelCameraHasZeroPhi3) {
  const LedPoints leds = defaultLeds();
  for (double d : {1.0, 3.0, 10.0}) {
    const Eigen::Vector3d n(d, 0, 0);
    const ResectionAngles at = anglesAtPosition(n, leds);
    // B lies in the plane N-A-C, so X = B: phi1 = A-N-C = 2 atan(0.5 / d), phi2 = A-N-B.
    EXPECT_NEAR(at.phi1_rad, 2 * std::atan(0.5 / d), 1e-15) << d;
    EXPECT_NEAR(at.phi2_rad, std::atan(0.5 / d), 1e-15) << d;
    EXPECT_NEAR(at.phi3_rad, 0.0, 1e-15) << d;

    const ResectionAngles from =
        anglesFromBearings(bearingsAt(lookingAt(n, Eigen::Vector3d::Zero()), leds));
    EXPECT_NEAR(from.phi1_rad, at.phi1_rad, 1e-15);
    EXPECT_NEAR(from.phi2_rad, at.phi2_rad, 1e-15);
    EXPECT_NEAR(from.phi3_rad, 0.0, 1e-15);
  }
}

// Central differences of the angles by each ray component: the reference the analytic
// derivatives are checked against (step relative to the ray's length).
AngleRayJacobian numericRayJacobian(const Bearings& rays) {
  AngleRayJacobian d;
  for (int r = 0; r < 3; ++r) {
    const double h = 1e-6 * rays[r].norm();
    for (int k = 0; k < 3; ++k) {
      Bearings lo = rays;
      Bearings hi = rays;
      lo[r][k] -= h;
      hi[r][k] += h;
      d.col(3 * r + k) =
          (anglesFromBearings(hi).vector() - anglesFromBearings(lo).vector()) / (2 * h);
    }
  }
  return d;
}

Eigen::Matrix3d numericPositionJacobian(const Eigen::Vector3d& n, const LedPoints& leds) {
  const double h = 1e-6;
  Eigen::Matrix3d j;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dn = Eigen::Vector3d::Zero();
    dn[k] = h;
    j.col(k) = (anglesAtPosition(n + dn, leds).vector() - anglesAtPosition(n - dn, leds).vector()) /
               (2 * h);
  }
  return j;
}

TEST(ResectionAngles, AnalyticRayJacobianMatchesCentralDifferences) {
  // Bearings of admissible poses, each ray scaled by its own factor (the angles do not depend on
  // the lengths, their derivatives do, as 1 / length), and B far off the plane as well.
  PoseSampler sample(11);
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    Bearings rays = bearingsAt(sample(), defaultLeds());
    for (auto& r : rays) r *= sample.uniform(0.2, 5.0);
    if (i % 5 == 0)
      rays[1] += rays[1].norm() * sample.uniform(-0.8, 0.8) * rays[0].cross(rays[2]).normalized();
    AngleRayJacobian analytic;
    const ResectionAngles angles = anglesFromRaysWithJacobian(rays[0], rays[1], rays[2], analytic);
    // The same angles as anglesFromBearings, bit for bit: Newton's iterates depend on them.
    EXPECT_EQ(angles.vector(), anglesFromBearings(rays).vector()) << i;
    const AngleRayJacobian numeric = numericRayJacobian(rays);
    const double error = (analytic - numeric).norm() / numeric.norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-6) << i << "\nanalytic\n" << analytic << "\nnumeric\n" << numeric;
  }
  std::printf("[ ray jacobian ] worst relative difference to central differences %.2g\n", worst);
}

TEST(ResectionAngles, AnalyticPositionJacobianMatchesCentralDifferences) {
  const LedPoints leds = defaultLeds();
  PoseSampler sample(12);
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    // Anywhere in front, also close to the tripod and far above or below it.
    const Eigen::Vector3d n(sample.uniform(0.3, 20.0), sample.uniform(-10.0, 10.0),
                            sample.uniform(-4.0, 4.0));
    Eigen::Matrix3d analytic;
    const ResectionAngles angles = anglesAtPositionWithJacobian(n, leds, analytic);
    EXPECT_EQ(angles.vector(), anglesAtPosition(n, leds).vector()) << i;
    const Eigen::Matrix3d numeric = numericPositionJacobian(n, leds);
    const double error = (analytic - numeric).norm() / numeric.norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-6) << i << " at " << n.transpose() << "\nanalytic\n"
                           << analytic << "\nnumeric\n"
                           << numeric;
  }
  std::printf("[ position jacobian ] worst relative difference to central differences %.2g\n",
              worst);
}

TEST(ResectionAngles, JacobiansAreNanWhereTheAnglesAreUndefined) {
  const LedPoints leds = defaultLeds();
  Eigen::Matrix3d d_n;
  // On the line through A and C.
  EXPECT_FALSE(anglesAtPositionWithJacobian({0, 2, 0}, leds, d_n).vector().allFinite());
  EXPECT_FALSE(d_n.allFinite());
  AngleRayJacobian d_rays;
  const Eigen::Vector3d a = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(anglesFromRaysWithJacobian(a, a, a, d_rays).vector().allFinite());
  EXPECT_FALSE(d_rays.allFinite());
}

TEST(ResectionAngles, Phi3SignAboveAndBelowKnownAnswer) {
  const LedPoints leds = defaultLeds();
  for (double d : {2.0, 6.0}) {
    for (double h : {0.3, 1.5}) {
      const ResectionAngles above = anglesAtPosition({d, 0, h}, leds);
      const ResectionAngles below = anglesAtPosition({d, 0, -h}, leds);
      // Plane N-A-C has normal (h, 0, -d); b = (0.5 - d, 0, -h): sin(phi3) = b.m / |b|.
      const double expected = std::asin(0.5 * h / std::hypot(h, d) / std::hypot(d - 0.5, h));
      EXPECT_GT(above.phi3_rad, 0);
      EXPECT_LT(below.phi3_rad, 0);
      EXPECT_NEAR(above.phi3_rad, expected, 1e-14);
      EXPECT_NEAR(below.phi3_rad, -expected, 1e-14);
      EXPECT_NEAR(above.phi1_rad, below.phi1_rad, 1e-15);
      EXPECT_NEAR(above.phi2_rad, below.phi2_rad, 1e-15);
      // phi2 and phi3 are the legs of the right spherical triangle A X B:
      // cos(A-N-B) = cos phi2 cos phi3.
      const Eigen::Vector3d n(d, 0, h);
      const Eigen::Vector3d a = leds[0] - n;
      const Eigen::Vector3d b = leds[1] - n;
      const double anb = std::atan2(a.cross(b).norm(), a.dot(b));
      EXPECT_NEAR(std::cos(anb), std::cos(above.phi2_rad) * std::cos(above.phi3_rad), 1e-14);
    }
  }
}

TEST(ResectionAngles, Phi2IsSignedAlongTheBaseArc) {
  const Eigen::Vector3d a = Eigen::Vector3d(-0.1, 0, 1).normalized();
  const Eigen::Vector3d c = Eigen::Vector3d(0.1, 0, 1).normalized();
  // The foot of B midway between A and C, beyond C, and beyond A.
  const ResectionAngles mid = anglesFromBearings({a, Eigen::Vector3d(0, 0.05, 1).normalized(), c});
  const ResectionAngles past_c =
      anglesFromBearings({a, Eigen::Vector3d(0.2, 0.05, 1).normalized(), c});
  const ResectionAngles past_a =
      anglesFromBearings({a, Eigen::Vector3d(-0.2, 0.05, 1).normalized(), c});
  EXPECT_NEAR(mid.phi1_rad, 2 * std::atan(0.1), 1e-15);
  EXPECT_NEAR(mid.phi2_rad, std::atan(0.1), 1e-15);
  EXPECT_NEAR(past_c.phi2_rad, std::atan(0.1) + std::atan(0.2), 1e-15);
  EXPECT_LT(past_a.phi2_rad, 0);
  EXPECT_NEAR(past_a.phi2_rad, std::atan(0.1) - std::atan(0.2), 1e-15);
}

// The paper's literal set (A-N-B, A-N-X, X-N-B) has a singular Jacobian everywhere; this one must
// be well conditioned, also at LED height (the default start) and far away.
TEST(ResectionAngles, JacobianHasFullRank) {
  const LedPoints leds = defaultLeds();
  const NewtonParams params;
  for (const Eigen::Vector3d& n :
       {params.default_start_m, Eigen::Vector3d(1, 0.5, -1), Eigen::Vector3d(15, 5, 1.5)}) {
    const NewtonResult r = resectNewton(anglesAtPosition(n, leds), leds, n, params);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(r.jacobian.transpose() * r.jacobian);
    const double cond = std::sqrt(eig.eigenvalues()[2] / eig.eigenvalues()[0]);
    EXPECT_LT(cond, 10.0) << n.transpose();
  }
}

TEST(ResectionAngles, BearingsAndPositionAgreeAtRandomPoses) {
  PoseSampler sample(1);
  const LedPoints leds = defaultLeds();
  for (int i = 0; i < 500; ++i) {
    const Pose pose = sample();
    const Eigen::Vector3d from = anglesFromBearings(bearingsAt(pose, leds)).vector();
    const Eigen::Vector3d at = anglesAtPosition(pose.translation, leds).vector();
    EXPECT_LT((from - at).cwiseAbs().maxCoeff(), 1e-13) << i;
  }
}

TEST(ResectionAngles, DegenerateGivesNonFinite) {
  const Eigen::Vector3d a = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(anglesFromBearings({a, a, a}).vector().allFinite());
  EXPECT_FALSE(
      anglesFromBearings({a, Eigen::Vector3d(0.1, 0, 1).normalized(), a}).vector().allFinite());
  EXPECT_FALSE(anglesFromBearings({Eigen::Vector3d(kNaN, 0, 1), a, Eigen::Vector3d::UnitX()})
                   .vector()
                   .allFinite());
  // Camera on the line through A and C.
  EXPECT_FALSE(anglesAtPosition({0, 2, 0}, defaultLeds()).vector().allFinite());
}

// ---------------------------------------------------------------------------------------------
// Newton

TEST(ResectionNewton, ConvergesFromNearStartAtRandomPoses) {
  PoseSampler sample(2);
  const LedPoints leds = defaultLeds();
  const NewtonParams params;
  constexpr int kPoses = 1000;
  int converged = 0;
  int max_iterations = 0;
  double worst_m = 0;
  for (int i = 0; i < kPoses; ++i) {
    const Pose pose = sample();
    const ResectionAngles measured = anglesFromBearings(bearingsAt(pose, leds));
    const Eigen::Vector3d start =
        pose.translation +
        Eigen::Vector3d(sample.normal(0.3), sample.normal(0.3), sample.normal(0.3));
    const NewtonResult r = resectNewton(measured, leds, start, params);
    EXPECT_TRUE(r.converged) << i << " at " << pose.translation.transpose();
    const double err = (r.position_m - pose.translation).norm();
    EXPECT_LT(err, 1e-6) << i << " at " << pose.translation.transpose();
    EXPECT_LE(r.iterations, params.max_iterations);
    EXPECT_LT(r.angle_error_rad, 1e-8);
    if (r.converged) ++converged;
    max_iterations = std::max(max_iterations, r.iterations);
    worst_m = std::max(worst_m, err);
  }
  const double rate = 100.0 * converged / kPoses;
  RecordProperty("near_start_convergence_percent", std::to_string(rate));
  std::printf("[ near start ] converged %.1f %% of %d, worst error %.3g m, max %d iterations\n",
              rate, kPoses, worst_m, max_iterations);
  EXPECT_EQ(converged, kPoses);
}

TEST(ResectionNewton, DefaultStartConvergesToTruthWhenItConverges) {
  PoseSampler sample(3);
  const LedPoints leds = defaultLeds();
  const NewtonParams params;
  constexpr int kPoses = 1000;
  int to_truth = 0;
  int elsewhere = 0;
  for (int i = 0; i < kPoses; ++i) {
    const Pose pose = sample();
    const ResectionAngles measured = anglesFromBearings(bearingsAt(pose, leds));
    const NewtonResult r = resectNewton(measured, leds, params.default_start_m, params);
    ASSERT_TRUE(r.position_m.allFinite());
    if (!r.converged) continue;
    // A converged result always reproduces the angles; it may still be another P3P root.
    EXPECT_LT(r.angle_error_rad, 1e-8);
    if ((r.position_m - pose.translation).norm() < 1e-6) {
      ++to_truth;
    } else {
      ++elsewhere;
    }
  }
  const double rate = 100.0 * to_truth / kPoses;
  RecordProperty("default_start_convergence_percent", std::to_string(rate));
  std::printf("[ default start ] converged to truth %.1f %%, to another root %.1f %% of %d\n", rate,
              100.0 * elsewhere / kPoses, kPoses);
  EXPECT_GE(rate, 95.0);
}

TEST(ResectionNewton, ExactStartConvergesImmediately) {
  const LedPoints leds = defaultLeds();
  const Eigen::Vector3d n(4, 1, 0.5);
  const NewtonResult r = resectNewton(anglesAtPosition(n, leds), leds, n, NewtonParams{});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.position_m, n);
  // The reported Jacobian is d phi / d n at the result.
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dn = Eigen::Vector3d::Zero();
    dn[k] = h;
    const Eigen::Vector3d col =
        (anglesAtPosition(n + dn, leds).vector() - anglesAtPosition(n - dn, leds).vector()) /
        (2 * h);
    // Analytic against central differences: the differences' rounding, ~1e-16 / h of the angles.
    EXPECT_LT((r.jacobian.col(k) - col).norm(), 1e-9 * col.norm());
  }
}

TEST(ResectionNewton, IterationBudgetIsRespected) {
  const LedPoints leds = defaultLeds();
  const ResectionAngles measured = anglesAtPosition({8, -2, 1}, leds);
  NewtonParams params;
  params.max_iterations = 2;
  const NewtonResult r = resectNewton(measured, leds, params.default_start_m, params);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_TRUE(r.position_m.allFinite());
  EXPECT_GT(r.angle_error_rad, 0);
}

TEST(ResectionNewton, DegenerateInputsDoNotConverge) {
  const LedPoints leds = defaultLeds();
  const NewtonParams params;
  const Eigen::Vector3d a = Eigen::Vector3d::UnitZ();
  // Coincident bearings: the angles are undefined.
  NewtonResult r =
      resectNewton(anglesFromBearings({a, a, a}), leds, params.default_start_m, params);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.position_m.allFinite());
  // NaN measurement, start and LEDs.
  r = resectNewton({kNaN, 0.1, 0.0}, leds, params.default_start_m, params);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.position_m.allFinite());
  const ResectionAngles good = anglesAtPosition({5, 0, 0.5}, leds);
  r = resectNewton(good, leds, Eigen::Vector3d(kNaN, 0, 0), params);
  EXPECT_FALSE(r.converged);
  LedPoints bad = leds;
  bad[1].x() = kNaN;
  r = resectNewton(good, bad, params.default_start_m, params);
  EXPECT_FALSE(r.converged);
  // Start on the line through A and C: the model angles are undefined there.
  r = resectNewton(good, leds, {0, 3, 0}, params);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.position_m.allFinite());
  // Coincident LEDs: the Jacobian is singular or the angles undefined everywhere.
  r = resectNewton(good, {leds[0], leds[0], leds[0]}, params.default_start_m, params);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.position_m.allFinite());
  // Impossible angles (A and C close together, B far above them) have no root.
  r = resectNewton({0.1, 0.05, 1.4}, leds, params.default_start_m, params);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.position_m.allFinite());
}

// ---------------------------------------------------------------------------------------------
// AP3P, admissibility and choice

TEST(ResectionAp3p, AdmissibleSolutionAgreesWithNewton) {
  PoseSampler sample(4);
  const LedPoints leds = defaultLeds();
  const NewtonParams params;
  for (int i = 0; i < 500; ++i) {
    const Pose pose = sample();
    const Bearings b = bearingsAt(pose, leds);
    const std::vector<CameraPoseSolution> solutions = solveAp3p(b, leds);
    ASSERT_FALSE(solutions.empty()) << i;
    EXPECT_LE(solutions.size(), 4u);
    const NewtonResult r = resectNewton(anglesFromBearings(b), leds,
                                        pose.translation + Eigen::Vector3d(0.1, -0.1, 0.1), params);
    ASSERT_TRUE(r.converged) << i;
    const std::optional<CameraPoseSolution> chosen = chooseSolution(solutions, r.position_m, leds);
    ASSERT_TRUE(chosen.has_value()) << i;
    EXPECT_LT((chosen->tripod_from_camera.translation - r.position_m).norm(), 1e-6)
        << i << " at " << pose.translation.transpose();
    EXPECT_LT(rotationAngle(chosen->tripod_from_camera.rotation, pose.rotation), 1e-6) << i;
  }
}

TEST(ResectionAp3p, EverySolutionReprojectsTheBearings) {
  const LedPoints leds = defaultLeds();
  const Pose pose = lookingAt({6, 2, 1}, {0.1, 0, 0}, 20 * kDeg);
  const Bearings b = bearingsAt(pose, leds);
  for (const CameraPoseSolution& s : solveAp3p(b, leds)) {
    const Bearings again = bearingsAt(s.tripod_from_camera, leds);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_LT((again[i] - b[i]).norm(), 1e-8);
  }
}

TEST(ResectionAp3p, DegenerateInputsGiveNoSolution) {
  const LedPoints leds = defaultLeds();
  const Bearings good = bearingsAt(lookingAt({5, 0, 0}, Eigen::Vector3d::Zero()), leds);
  Bearings behind = good;
  behind[1].z() = -behind[1].z();
  EXPECT_TRUE(solveAp3p(behind, leds).empty());
  Bearings sideways = good;
  sideways[0] = Eigen::Vector3d::UnitX();
  EXPECT_TRUE(solveAp3p(sideways, leds).empty());
  Bearings nan = good;
  nan[2].x() = kNaN;
  EXPECT_TRUE(solveAp3p(nan, leds).empty());
  // Coincident bearings must not crash; whatever comes back has to be finite.
  const Eigen::Vector3d a = Eigen::Vector3d::UnitZ();
  for (const CameraPoseSolution& s : solveAp3p({a, a, a}, leds)) {
    EXPECT_TRUE(s.tripod_from_camera.translation.allFinite());
  }
}

TEST(ResectionChoice, AdmissibilityConstraints) {
  const LedPoints leds = defaultLeds();
  EXPECT_TRUE(isAdmissible(lookingAt({5, 0, 0}, Eigen::Vector3d::Zero()), leds));
  EXPECT_TRUE(isAdmissible(lookingAt({5, 0, 0}, Eigen::Vector3d::Zero(), 85 * kDeg), leds));
  // Behind the tripod (looking at it from -x).
  EXPECT_FALSE(isAdmissible(lookingAt({-5, 0, 0}, Eigen::Vector3d::Zero()), leds));
  // In front but looking away.
  EXPECT_FALSE(isAdmissible(lookingAt({5, 0, 0}, {10, 0, 0}), leds));
  // Rolled beyond 90 deg: A and C swap in the image.
  EXPECT_FALSE(isAdmissible(lookingAt({5, 0, 0}, Eigen::Vector3d::Zero(), 95 * kDeg), leds));
  EXPECT_FALSE(isAdmissible(lookingAt({5, 0, 0}, Eigen::Vector3d::Zero(), 180 * kDeg), leds));
  // Non-finite pose.
  EXPECT_FALSE(isAdmissible(Pose{Eigen::Quaterniond::Identity(), {kNaN, 0, 0}}, leds));
}

TEST(ResectionChoice, FrontSideFollowsTheLayout) {
  // A layout whose front arm points along +y: A on +x, C on -x.
  const LedPoints rotated{Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0.5, 0),
                          Eigen::Vector3d(-0.5, 0, 0)};
  EXPECT_TRUE(isAdmissible(lookingAt({0, 5, 0}, Eigen::Vector3d::Zero()), rotated));
  EXPECT_FALSE(isAdmissible(lookingAt({5, 0, 0}, Eigen::Vector3d::Zero()), rotated));
  EXPECT_FALSE(isAdmissible(lookingAt({0, -5, 0}, Eigen::Vector3d::Zero()), rotated));
}

TEST(ResectionChoice, PicksNearestToPreviousElseMostFrontal) {
  const LedPoints leds = defaultLeds();
  const CameraPoseSolution frontal{lookingAt({6, 0.5, 0}, Eigen::Vector3d::Zero())};
  const CameraPoseSolution oblique{lookingAt({3, 3, 0.5}, Eigen::Vector3d::Zero())};
  const CameraPoseSolution behind{lookingAt({-4, 0, 0}, Eigen::Vector3d::Zero())};
  const std::vector<CameraPoseSolution> all{behind, oblique, frontal};

  std::optional<CameraPoseSolution> c = chooseSolution(all, std::nullopt, leds);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->tripod_from_camera.translation, frontal.tripod_from_camera.translation);

  c = chooseSolution(all, Eigen::Vector3d(3.2, 2.5, 0), leds);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->tripod_from_camera.translation, oblique.tripod_from_camera.translation);

  // The inadmissible one is never chosen, even when it is nearest.
  c = chooseSolution(all, Eigen::Vector3d(-4, 0, 0), leds);
  ASSERT_TRUE(c.has_value());
  EXPECT_NE(c->tripod_from_camera.translation, behind.tripod_from_camera.translation);

  EXPECT_FALSE(chooseSolution({behind}, std::nullopt, leds).has_value());
  EXPECT_FALSE(chooseSolution({}, std::nullopt, leds).has_value());
  // A NaN previous fix falls back to the frontal rule.
  c = chooseSolution(all, Eigen::Vector3d(kNaN, 0, 0), leds);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->tripod_from_camera.translation, frontal.tripod_from_camera.translation);
}

// ---------------------------------------------------------------------------------------------
// Orientation

TEST(ResectionOrientation, RecoversTrueRotation) {
  PoseSampler sample(5);
  const LedPoints leds = defaultLeds();
  for (int i = 0; i < 500; ++i) {
    const Pose pose = sample();
    const Eigen::Quaterniond q =
        orientationFromBearings(pose.translation, bearingsAt(pose, leds), leds);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT(rotationAngle(q, pose.rotation), 1e-9) << i;
  }
}

TEST(ResectionOrientation, DegenerateInputIsNonFinite) {
  const LedPoints leds = defaultLeds();
  const Pose pose = lookingAt({5, 0, 0}, Eigen::Vector3d::Zero());
  Bearings b = bearingsAt(pose, leds);
  b[0].y() = kNaN;
  EXPECT_FALSE(orientationFromBearings(pose.translation, b, leds).coeffs().allFinite());
  // Camera at an LED.
  EXPECT_FALSE(orientationFromBearings(leds[1], bearingsAt(pose, leds), leds).coeffs().allFinite());
}

// ---------------------------------------------------------------------------------------------
// Covariance

constexpr double kSigmaNormalized = 0.1 / 345.0;  // 0.1 px at f = 345 px

Eigen::Matrix<double, 6, 6> isotropicImageCov() {
  return Eigen::Matrix<double, 6, 6>::Identity() * kSigmaNormalized * kSigmaNormalized;
}

std::optional<Eigen::Matrix3d> covarianceAt(const Pose& pose) {
  const LedPoints leds = defaultLeds();
  return positionCovariance(normalizedPoints(bearingsAt(pose, leds)), isotropicImageCov(),
                            pose.translation, leds);
}

TEST(ResectionCovariance, SymmetricPositiveDefinite) {
  PoseSampler sample(6);
  for (int i = 0; i < 200; ++i) {
    const std::optional<Eigen::Matrix3d> cov = covarianceAt(sample());
    ASSERT_TRUE(cov.has_value()) << i;
    EXPECT_EQ(*cov, cov->transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(*cov);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0) << i;
  }
}

// The covariance with both Jacobians by central differences, as positionCovariance computed it
// before the analytic derivatives (issue #15).
Eigen::Matrix3d numericCovariance(const std::array<Eigen::Vector2d, 3>& xy,
                                  const Eigen::Matrix<double, 6, 6>& cov_xy,
                                  const Eigen::Vector3d& n, const LedPoints& leds) {
  const double h = 1e-6;
  Eigen::Matrix<double, 3, 6> g;
  for (int k = 0; k < 6; ++k) {
    std::array<Eigen::Vector2d, 3> lo = xy;
    std::array<Eigen::Vector2d, 3> hi = xy;
    lo[k / 2][k % 2] -= h;
    hi[k / 2][k % 2] += h;
    Bearings b_lo;
    Bearings b_hi;
    for (std::size_t i = 0; i < 3; ++i) {
      b_lo[i] = bearingFromNormalized(lo[i]);
      b_hi[i] = bearingFromNormalized(hi[i]);
    }
    g.col(k) = (anglesFromBearings(b_hi).vector() - anglesFromBearings(b_lo).vector()) / (2 * h);
  }
  const Eigen::Matrix<double, 3, 6> a = numericPositionJacobian(n, leds).partialPivLu().solve(g);
  return a * cov_xy * a.transpose();
}

TEST(ResectionCovariance, MatchesTheCentralDifferenceCovariance) {
  PoseSampler sample(13);
  const LedPoints leds = defaultLeds();
  double worst = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose pose = sample();
    const std::array<Eigen::Vector2d, 3> xy = normalizedPoints(bearingsAt(pose, leds));
    // Anisotropic and correlated image noise, as the undistortion's Jacobian makes it.
    Eigen::Matrix<double, 6, 6> l = Eigen::Matrix<double, 6, 6>::Zero();
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c <= r; ++c) l(r, c) = sample.uniform(-1.0, 1.0) * kSigmaNormalized;
      l(r, r) = sample.uniform(0.5, 2.0) * kSigmaNormalized;
    }
    const Eigen::Matrix<double, 6, 6> cov_xy = l * l.transpose();
    const std::optional<Eigen::Matrix3d> analytic =
        positionCovariance(xy, cov_xy, pose.translation, leds);
    ASSERT_TRUE(analytic.has_value()) << i;
    const Eigen::Matrix3d numeric = numericCovariance(xy, cov_xy, pose.translation, leds);
    const double error = (*analytic - numeric).norm() / numeric.norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-6) << i << " at " << pose.translation.transpose();
  }
  std::printf("[ covariance ] worst relative difference to central differences %.2g\n", worst);
}

TEST(ResectionCovariance, GrowsWithRange) {
  // Angles shrink as 1/range, their sensitivity to the range as 1/range^2: the dominant (range)
  // standard deviation grows ~ range^2, i.e. sqrt(trace) x4 from 5 m to 10 m.
  const std::optional<Eigen::Matrix3d> at5 =
      covarianceAt(lookingAt({5, 0, 0.5}, Eigen::Vector3d::Zero()));
  const std::optional<Eigen::Matrix3d> at10 =
      covarianceAt(lookingAt({10, 0, 1.0}, Eigen::Vector3d::Zero()));
  ASSERT_TRUE(at5.has_value());
  ASSERT_TRUE(at10.has_value());
  const double ratio = std::sqrt(at10->trace() / at5->trace());
  std::printf("[ covariance ] sigma at 5 m %.3g m, at 10 m %.3g m, ratio %.2f\n",
              std::sqrt(at5->trace()), std::sqrt(at10->trace()), ratio);
  EXPECT_GT(ratio, 4.0 / 2);
  EXPECT_LT(ratio, 4.0 * 2);
}

TEST(ResectionCovariance, MatchesMonteCarlo) {
  const LedPoints leds = defaultLeds();
  const NewtonParams params;
  for (const Pose& pose : {lookingAt({5, 1, 0.5}, Eigen::Vector3d::Zero(), 10 * kDeg),
                           lookingAt({10, -3, -1}, {0.1, 0, 0}, -30 * kDeg)}) {
    const std::array<Eigen::Vector2d, 3> xy = normalizedPoints(bearingsAt(pose, leds));
    const std::optional<Eigen::Matrix3d> predicted =
        positionCovariance(xy, isotropicImageCov(), pose.translation, leds);
    ASSERT_TRUE(predicted.has_value());

    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, kSigmaNormalized);
    constexpr int kSamples = 2000;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
    int used = 0;
    for (int s = 0; s < kSamples; ++s) {
      Bearings noisy;
      for (std::size_t i = 0; i < 3; ++i) {
        noisy[i] = bearingFromNormalized(xy[i] + Eigen::Vector2d(noise(rng), noise(rng)));
      }
      const NewtonResult r =
          resectNewton(anglesFromBearings(noisy), leds, pose.translation, params);
      ASSERT_TRUE(r.converged);
      sum += r.position_m;
      sum_sq += r.position_m * r.position_m.transpose();
      ++used;
    }
    const Eigen::Vector3d mean = sum / used;
    const Eigen::Matrix3d sample_cov = (sum_sq - used * mean * mean.transpose()) / (used - 1);
    const double ratio = sample_cov.trace() / predicted->trace();
    std::printf(
        "[ monte carlo ] %.1f m range: predicted trace %.3g m^2, sample %.3g m^2, ratio %.3f\n",
        pose.translation.norm(), predicted->trace(), sample_cov.trace(), ratio);
    EXPECT_GT(ratio, 0.75);
    EXPECT_LT(ratio, 1.25);
  }
}

TEST(ResectionCovariance, DegenerateInputsGiveNullopt) {
  const LedPoints leds = defaultLeds();
  const Pose pose = lookingAt({5, 0, 0}, Eigen::Vector3d::Zero());
  const std::array<Eigen::Vector2d, 3> xy = normalizedPoints(bearingsAt(pose, leds));
  // Position on the line through A and C: the model angles are undefined.
  EXPECT_FALSE(positionCovariance(xy, isotropicImageCov(), {0, 2, 0}, leds).has_value());
  // Coincident image points.
  EXPECT_FALSE(
      positionCovariance({xy[0], xy[0], xy[0]}, isotropicImageCov(), pose.translation, leds)
          .has_value());
  std::array<Eigen::Vector2d, 3> nan = xy;
  nan[1].x() = kNaN;
  EXPECT_FALSE(positionCovariance(nan, isotropicImageCov(), pose.translation, leds).has_value());
  Eigen::Matrix<double, 6, 6> bad_cov = isotropicImageCov();
  bad_cov(2, 3) = kNaN;
  EXPECT_FALSE(positionCovariance(xy, bad_cov, pose.translation, leds).has_value());
  // Coincident LEDs: J is singular.
  EXPECT_FALSE(
      positionCovariance(xy, isotropicImageCov(), pose.translation, {leds[0], leds[0], leds[0]})
          .has_value());
}

}  // namespace
}  // namespace irpos::vision
