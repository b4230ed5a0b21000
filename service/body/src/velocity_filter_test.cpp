#include "irpos/body/velocity_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace irpos::body {
namespace {

constexpr std::int64_t kFrameNs = 16'666'667;  // 60 fps

struct Track {
  std::mt19937 rng{7};
  std::normal_distribution<double> noise{0.0, 0.005};  // 5 mm per axis, as the sim's at 5 m
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 25e-6;

  Eigen::Vector3d measure(const Eigen::Vector3d& truth) {
    return truth + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  }
};

TEST(VelocityFilter, ConstantVelocityIsFoundWithAnHonestCovariance) {
  VelocityFilter f;
  Track t;
  const Eigen::Vector3d v(1.0, -0.5, 0.2);
  Restart first = f.update(t.measure({0, 0, 0}), t.cov, 0);
  EXPECT_EQ(first, Restart::First);
  EXPECT_FALSE(f.velocityValid());
  double worst_ratio = 0;
  double sq = 0;
  int n = 0;
  for (int i = 1; i <= 240; ++i) {
    const double ts = i * kFrameNs * 1e-9;
    ASSERT_EQ(f.update(t.measure(v * ts), t.cov, i * kFrameNs), Restart::None) << i;
    if (i >= 10) {
      EXPECT_TRUE(f.velocityValid()) << i;  // 1-sigma 0.1 m/s by then
    }
    if (i > 60) {  // after 1 s
      const Eigen::Vector3d err = f.velocity() - v;
      sq += err.squaredNorm();
      ++n;
      for (int k = 0; k < 3; ++k) {
        worst_ratio =
            std::max(worst_ratio, std::abs(err[k]) / std::sqrt(f.velocityCovariance()(k, k)));
      }
    }
  }
  EXPECT_LT(std::sqrt(sq / n), 0.1);
  EXPECT_LT(worst_ratio, 4.0);  // errors within 4 sigma: the covariance is not over-confident
  EXPECT_EQ(f.restarts(), 0u);
}

// Largest 1-sigma of the filter's velocity, m/s.
double largestSigma(const VelocityFilter& f) {
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(f.velocityCovariance())
                       .eigenvalues()
                       .maxCoeff());
}

TEST(VelocityFilter, TheVelocityIsValidOnlyOnceItsSigmaIsSmall) {
  // 2 cm per axis, as the sim's fixes say at 8-10 m: the first fixes of a track know the
  // velocity to about 1 m/s only, the steady state to 0.15 m/s.
  VelocityFilter f;
  std::mt19937 rng{3};
  std::normal_distribution<double> noise{0.0, 0.02};
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 4e-4;
  const Eigen::Vector3d v(2.0, 0, 0);
  int first_valid = -1;
  for (int i = 0; i < 120; ++i) {
    const Eigen::Vector3d p = v * (i * kFrameNs * 1e-9);
    f.update(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), cov, i * kFrameNs);
    const bool small = largestSigma(f) <= VelocityFilterParams{}.valid_sigma_mps;
    EXPECT_EQ(f.velocityValid(), i >= 1 && small) << i << ": sigma " << largestSigma(f);
    if (f.velocityValid() && first_valid < 0) first_valid = i;
    if (first_valid >= 0) {
      EXPECT_TRUE(f.velocityValid()) << i << ": valid stays valid";
    }
  }
  EXPECT_GE(first_valid, 3) << "not from the second fix: its 1-sigma is ~1 m/s";
  EXPECT_LE(first_valid, 15);
  EXPECT_LT(largestSigma(f), 0.2);
}

TEST(VelocityFilter, APoorlySeenTrackNeverHasAValidVelocity) {
  // 30 cm per axis: the steady-state 1-sigma stays near 0.6 m/s, above the 0.5 m/s asked.
  VelocityFilter f;
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 0.09;
  for (int i = 0; i < 600; ++i) {
    f.update({0, 0, 0}, cov, i * kFrameNs);
    ASSERT_FALSE(f.velocityValid()) << i << ": sigma " << largestSigma(f);
  }
  EXPECT_GT(largestSigma(f), 0.5);
}

TEST(VelocityFilter, AWiderLimitMakesTheSecondFixValid) {
  VelocityFilterParams p;
  p.valid_sigma_mps = 10;  // above the 3 m/s prior: two fixes are enough
  VelocityFilter f(p);
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 0.09;
  f.update({0, 0, 0}, cov, 0);
  EXPECT_FALSE(f.velocityValid());
  f.update({0, 0, 0}, cov, kFrameNs);
  EXPECT_TRUE(f.velocityValid());
}

TEST(VelocityFilter, TwoFixesMakeTheVelocityValid) {
  VelocityFilter f;
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 1e-6;
  f.update({0, 0, 0}, cov, 1'000'000'000);
  EXPECT_FALSE(f.velocityValid());
  f.update({0.02, 0, 0}, cov, 1'000'000'000 + 10'000'000);
  EXPECT_TRUE(f.velocityValid());
  EXPECT_GT(f.velocity().x(), 0.5);  // moving along +x
}

TEST(VelocityFilter, AGapLongerThanTheStaleTimeoutRestarts) {
  VelocityFilterParams p;
  p.stale_timeout_s = 0.5;
  VelocityFilter f(p);
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 1e-4;
  f.update({0, 0, 0}, cov, 0);
  f.update({0, 0, 0}, cov, kFrameNs);
  EXPECT_EQ(f.update({0, 0, 0}, cov, kFrameNs + 400'000'000), Restart::None);  // 0.4 s < 0.5 s
  EXPECT_EQ(f.update({0, 0, 0}, cov, kFrameNs + 1'000'000'000), Restart::Stale);
  EXPECT_EQ(f.restarts(), 1u);
  EXPECT_FALSE(f.velocityValid());
}

TEST(VelocityFilter, ASceneJumpOutsideTheGateRestarts) {
  VelocityFilter f;
  Track t;
  for (int i = 0; i < 60; ++i) f.update(t.measure({1, 2, 1}), t.cov, i * kFrameNs);
  EXPECT_EQ(f.update(t.measure({1, 2.5, 1}), t.cov, 60 * kFrameNs), Restart::Jump);  // 0.5 m
  EXPECT_EQ(f.restarts(), 1u);
  EXPECT_FALSE(f.velocityValid());
  EXPECT_LT((f.velocity()).norm(), 1e-12);  // the jump is not taken as a speed
  EXPECT_EQ(f.update(t.measure({1, 2.5, 1}), t.cov, 61 * kFrameNs), Restart::None);
}

TEST(VelocityFilter, NoiseOfTheCovarianceDoesNotTripTheGate) {
  VelocityFilter f;
  Track t;
  for (int i = 0; i < 3600; ++i) {
    ASSERT_NE(f.update(t.measure({3, 0, 1}), t.cov, i * kFrameNs), Restart::Jump) << i;
  }
}

TEST(VelocityFilter, ResetAndStampsThatDoNotAdvanceRestart) {
  VelocityFilter f;
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 1e-4;
  f.reset();  // before any fix: the first fix is still a start, not a restart
  EXPECT_EQ(f.update({0, 0, 0}, cov, 0), Restart::First);
  f.reset();
  EXPECT_EQ(f.update({0, 0, 0}, cov, kFrameNs), Restart::Told);
  EXPECT_EQ(f.update({0, 0, 0}, cov, kFrameNs), Restart::BadTime);
  EXPECT_EQ(f.update({0, 0, 0}, cov, 0), Restart::BadTime);
  EXPECT_EQ(f.restarts(), 3u);
}

TEST(VelocityFilter, NonFiniteFixRestartsInsteadOfPoisoningTheState) {
  VelocityFilter f;
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 1e-4;
  f.update({0, 0, 0}, cov, 0);
  EXPECT_EQ(f.update({std::nan(""), 0, 0}, cov, kFrameNs), Restart::Jump);
}

}  // namespace
}  // namespace irpos::body
