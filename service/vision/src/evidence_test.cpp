#include "irpos/vision/evidence.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

namespace irpos::vision {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::int64_t kMs = 1'000'000;

// world_from_camera of a camera looking along world +x (horizontal), upright, then pitched up by
// pitch_deg and rolled about its optical axis by roll_deg.
Eigen::Quaterniond camera(double roll_deg, double pitch_deg) {
  Eigen::Matrix3d level;  // columns: camera x, y, z in the world
  level.col(0) = Eigen::Vector3d(0, -1, 0);
  level.col(1) = Eigen::Vector3d(0, 0, -1);
  level.col(2) = Eigen::Vector3d(1, 0, 0);
  const Eigen::Quaterniond pitch(Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ()));
  return Eigen::Quaterniond(level) * pitch * roll;
}

TEST(Evidence, RollAndPitchOfTheCamera) {
  EXPECT_NEAR(cameraRollDeg(camera(0, 0)), 0, 1e-9);
  EXPECT_NEAR(cameraPitchDeg(camera(0, 0)), 0, 1e-9);
  EXPECT_NEAR(cameraPitchDeg(camera(0, 20)), 20, 1e-9);
  EXPECT_NEAR(std::abs(cameraRollDeg(camera(30, 0))), 30, 1e-9);
  EXPECT_NEAR(std::abs(cameraRollDeg(camera(30, 15))), 30, 1e-6);
  EXPECT_NEAR(std::abs(cameraRollDeg(camera(180, 0))), 180, 1e-9);
}

TEST(Evidence, RollPitchBounds) {
  OrientationPrior prior;
  EXPECT_FALSE(checkOrientation(camera(80, 60), 0, std::nullopt, prior));  // defaults: no bound
  prior.max_abs_roll_deg = 30;
  prior.max_abs_pitch_deg = 45;
  EXPECT_FALSE(checkOrientation(camera(25, 40), 0, std::nullopt, prior));
  EXPECT_TRUE(checkOrientation(camera(35, 0), 0, std::nullopt, prior));
  EXPECT_TRUE(checkOrientation(camera(0, 50), 0, std::nullopt, prior));
}

TEST(Evidence, AttitudeConfirmsOrRejectsAPose) {
  const OrientationPrior prior;
  const Eigen::Quaterniond truth = camera(10, 5);
  AttitudeObservation imu;
  imu.gravity_camera = truth.conjugate() * Eigen::Vector3d(0, 0, -1);
  imu.stamp_ns = 100 * kMs;
  imu.sigma_rad = 1 * kDeg;
  EXPECT_NEAR(attitudeErrorDeg(truth, imu), 0, 1e-6);
  EXPECT_FALSE(checkOrientation(truth, 110 * kMs, imu, prior));
  EXPECT_NEAR(attitudeErrorDeg(camera(20, 5), imu), 10, 0.1);
  // A wrong triple's pose is tilted against gravity: 10 deg > max(4 sigma, 3 deg).
  EXPECT_TRUE(checkOrientation(camera(20, 5), 110 * kMs, imu, prior));
  // Within the gate: 2 deg < 4 deg.
  EXPECT_FALSE(checkOrientation(camera(12, 5), 110 * kMs, imu, prior));
  // A stale attitude says nothing.
  EXPECT_FALSE(attitudeCurrent(imu, 200 * kMs, prior));
  EXPECT_FALSE(checkOrientation(camera(20, 5), 200 * kMs, imu, prior));
  imu.gravity_camera = Eigen::Vector3d::Zero();
  EXPECT_FALSE(attitudeCurrent(imu, 100 * kMs, prior));
}

// A mounting error of 1 deg about the camera's x axis, learned from fixes at varied attitudes with
// 0.5 deg of IMU noise: the rotation comes back, the spread is the noise, and the corrected
// attitude is gated at 4 sigma of it instead of the 3 deg mounting floor.
TEST(Evidence, AttitudeAlignmentLearnsTheMountingAndTightensTheGate) {
  OrientationPrior prior;
  const Eigen::AngleAxisd mount(1.0 * kDeg, Eigen::Vector3d::UnitX());
  AttitudeAlignment alignment;
  std::uint64_t state = 12345;
  const auto gauss = [&state] {  // Box-Muller on a small LCG: deterministic noise
    const auto u = [&state] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return (static_cast<double>(state >> 11) + 0.5) / 9007199254740992.0;
    };
    return std::sqrt(-2 * std::log(u())) * std::cos(2 * std::numbers::pi * u());
  };
  for (int i = 0; i < 400; ++i) {
    const Eigen::Quaterniond pose = camera(12.0 * std::sin(0.1 * i), 10.0 * std::cos(0.07 * i));
    const Eigen::Vector3d g = pose.conjugate() * Eigen::Vector3d(0, 0, -1);
    const Eigen::Vector3d imu = Eigen::AngleAxisd(0.5 * kDeg * gauss(), Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(0.5 * kDeg * gauss(), Eigen::Vector3d::UnitZ()) *
                                (mount * g);
    EXPECT_EQ(alignment.ready(prior), i >= prior.alignment_min_fixes);
    alignment.add(g, imu);
  }
  const Eigen::Vector3d w = alignment.rotationRad() / kDeg;
  EXPECT_NEAR(w.x(), -1.0, 0.1);
  EXPECT_NEAR(w.y(), 0.0, 0.1);
  EXPECT_NEAR(w.z(), 0.0, 0.1);
  EXPECT_NEAR(alignment.sigmaRad() / kDeg, 0.5, 0.05);

  // A pose 2.6 deg off the true attitude (a look-alike triple, wrong mostly in range): inside
  // the 3 deg floor of the raw attitude, outside 4 sigma (2 deg) of the aligned one.
  const Eigen::Quaterniond truth = camera(4, 3);
  AttitudeObservation raw;
  raw.gravity_camera = mount * (truth.conjugate() * Eigen::Vector3d(0, 0, -1));
  raw.stamp_ns = 100 * kMs;
  raw.sigma_rad = 0.5 * kDeg;
  // Of the two poses pitched 2.6 deg either way, the one the mounting error brings closer to the
  // raw attitude (1.6 deg off it).
  const Eigen::Quaterniond up = camera(4, 5.6), down = camera(4, 0.4);
  const Eigen::Quaterniond wrong =
      attitudeErrorDeg(up, raw) < attitudeErrorDeg(down, raw) ? up : down;
  EXPECT_NEAR(attitudeErrorDeg(wrong, raw), 1.6, 0.05);
  EXPECT_FALSE(checkOrientation(wrong, 100 * kMs, raw, prior));
  const AttitudeObservation aligned = alignment.correct(raw);
  EXPECT_TRUE(aligned.aligned);
  EXPECT_LT(attitudeErrorDeg(truth, aligned), 0.15);
  EXPECT_FALSE(checkOrientation(truth, 100 * kMs, aligned, prior));
  EXPECT_TRUE(checkOrientation(wrong, 100 * kMs, aligned, prior));
  // The pose's own uncertainty widens the aligned gate: 1 deg in quadrature gives 4.5 deg.
  EXPECT_FALSE(checkOrientation(wrong, 100 * kMs, aligned, prior, 1.0 * kDeg));
  // Nothing learned: the attitude is passed through unchanged, the mounting floor still applies.
  const AttitudeObservation none = AttitudeAlignment{}.correct(raw);
  EXPECT_FALSE(none.aligned);
  EXPECT_NEAR(attitudeErrorDeg(truth, none), attitudeErrorDeg(truth, raw), 1e-9);

  // The pipeline's rule in one call: the right pose is accepted; the one only the aligned gate
  // refuses is a rival only; one outside the raw floor too, or outside a bound, is refused.
  const auto verdict = [&](const Eigen::Quaterniond& q, const OrientationPrior& pr,
                           const std::optional<AttitudeObservation>& r) {
    return checkOrientation(q, 100 * kMs, aligned, r, pr, 0.0);
  };
  EXPECT_EQ(verdict(truth, prior, raw).verdict, OrientationVerdict::Accepted);
  EXPECT_FALSE(verdict(truth, prior, raw).why);
  EXPECT_EQ(verdict(wrong, prior, raw).verdict, OrientationVerdict::RivalOnly);
  EXPECT_TRUE(verdict(wrong, prior, raw).why);
  // Without the raw attitude there is no floor to fall back on.
  EXPECT_EQ(verdict(wrong, prior, std::nullopt).verdict, OrientationVerdict::Refused);
  // 5 deg off: outside the raw attitude's 3 deg floor as well.
  EXPECT_EQ(verdict(camera(4, 8), prior, raw).verdict, OrientationVerdict::Refused);
  // A roll bound refuses whatever the attitude says.
  OrientationPrior bounded = prior;
  bounded.max_abs_roll_deg = 2;
  EXPECT_EQ(verdict(wrong, bounded, raw).verdict, OrientationVerdict::Refused);
  // An attitude that is not aligned is its own floor: nothing is a rival only.
  EXPECT_EQ(checkOrientation(wrong, 100 * kMs, raw, raw, prior, 0.0).verdict,
            OrientationVerdict::Accepted);
  EXPECT_EQ(checkOrientation(camera(4, 8), 100 * kMs, raw, raw, prior, 0.0).verdict,
            OrientationVerdict::Refused);

  // A calibration restored from its state is the same calibration (the solved rotation and
  // spread are kept with it, not recomputed per frame).
  const auto restored = AttitudeAlignment::fromState(alignment.state());
  ASSERT_TRUE(restored.has_value());
  EXPECT_EQ(restored->rotationRad(), alignment.rotationRad());
  EXPECT_EQ(restored->sigmaRad(), alignment.sigmaRad());
  EXPECT_EQ(restored->correct(raw).gravity_camera, aligned.gravity_camera);
}

RivalEvidence rival(double x, double cost, bool track = false, bool attitude = false) {
  RivalEvidence r;
  r.position_m = {x, 0, 0};
  r.range_m = x;
  r.cost = cost;
  r.agrees_with_track = track;
  r.agrees_with_attitude = attitude;
  return r;
}

TEST(Evidence, SamePoseScalesWithRange) {
  const RivalParams p;
  EXPECT_TRUE(samePose({10, 0, 0}, {10.5, 0, 0}, 10, p));   // 0.5 <= 0.1 + 0.5
  EXPECT_FALSE(samePose({10, 0, 0}, {10.7, 0, 0}, 10, p));  // 0.7 > 0.6
  EXPECT_FALSE(samePose({2, 0, 0}, {2.3, 0, 0}, 2, p));     // 0.3 > 0.2
}

TEST(Evidence, RivalsResolvedByEvidence) {
  RivalParams p;
  p.evidence_margin = 0.1;
  p.prefer_track = true;
  const std::vector<RivalEvidence> one{rival(5, 0.1)};
  EXPECT_EQ(resolveRivals(one, p).index, 0);
  EXPECT_FALSE(resolveRivals(one, p).ambiguous);
  // Same pose (a blob swapped): not a rival.
  const std::vector<RivalEvidence> same{rival(5, 0.1), rival(5.05, 0.11)};
  EXPECT_FALSE(resolveRivals(same, p).ambiguous);
  // Different poses, equally supported: ambiguous.
  const std::vector<RivalEvidence> tie{rival(5, 0.10), rival(7, 0.15)};
  EXPECT_TRUE(resolveRivals(tie, p).ambiguous);
  // Clearly better supported: it wins.
  const std::vector<RivalEvidence> clear{rival(5, 0.30), rival(7, 0.05)};
  EXPECT_TRUE(resolveRivals(clear, RivalParams{}).ambiguous);  // default: any rival is ambiguous
  EXPECT_EQ(resolveRivals(clear, p).index, 1);
  EXPECT_FALSE(resolveRivals(clear, p).ambiguous);
  // The recent track decides a tie.
  const std::vector<RivalEvidence> tracked{rival(5, 0.10), rival(7, 0.12, true)};
  EXPECT_EQ(resolveRivals(tracked, p).index, 1);
  EXPECT_FALSE(resolveRivals(tracked, p).ambiguous);
  // Two on the track with different poses: still ambiguous.
  const std::vector<RivalEvidence> both{rival(5, 0.10, true), rival(7, 0.12, true)};
  EXPECT_TRUE(resolveRivals(both, p).ambiguous);
  // The attitude outranks the track.
  const std::vector<RivalEvidence> gravity{rival(5, 0.10, true), rival(7, 0.12, false, true)};
  EXPECT_EQ(resolveRivals(gravity, p).index, 1);
  EXPECT_TRUE(resolveRivals({}, p).index < 0);
}

// A rival outside the aligned attitude gate only (RivalEvidence::publishable false) is never
// chosen, but a different pose of it still makes the frame ambiguous.
TEST(Evidence, UnpublishableRivalIsNeverChosenButStillARival) {
  const RivalParams p;
  std::vector<RivalEvidence> rivals{rival(5, 0.1, false, true), rival(8, 0.2, false, true)};
  rivals[0].publishable = false;
  const RivalChoice both = resolveRivals(rivals, p);
  EXPECT_EQ(both.index, 1);
  EXPECT_TRUE(both.ambiguous);
  rivals[1].publishable = false;
  EXPECT_EQ(resolveRivals(rivals, p).index, -1);
  rivals.pop_back();
  rivals.push_back(rival(5.05, 0.3, false, true));  // the same pose: not a rival
  const RivalChoice same = resolveRivals(rivals, p);
  EXPECT_EQ(same.index, 1);
  EXPECT_FALSE(same.ambiguous);
}

TEST(Evidence, AmbiguityIsRememberedForItsMemory) {
  RivalParams p;
  p.ambiguity_memory_s = 1.0;
  constexpr std::int64_t kS = 1'000'000'000;
  EXPECT_FALSE(ambiguityRemembered(std::nullopt, 5 * kS, p));
  EXPECT_TRUE(ambiguityRemembered(5 * kS, 5 * kS + kS / 30, p));
  EXPECT_TRUE(ambiguityRemembered(5 * kS, 6 * kS, p));
  EXPECT_FALSE(ambiguityRemembered(5 * kS, 6 * kS + 1, p));
  EXPECT_FALSE(ambiguityRemembered(5 * kS, 4 * kS, p)) << "a clock step back is another flight";
  p.ambiguity_memory_s = 0;
  EXPECT_FALSE(ambiguityRemembered(5 * kS, 5 * kS + kS / 30, p));
}

// A later pose is held only within reach of a remembered explanation: max_speed * dt from it,
// plus the noise of both and the samePose allowance.
TEST(Evidence, AmbiguityMemoryHoldsOnlyPosesAnExplanationCanHaveBecome) {
  RivalParams p;
  p.ambiguity_memory_s = 1.0;
  constexpr std::int64_t kS = 1'000'000'000;
  constexpr double kSpeed = 8.0;
  AmbiguityMemory m;
  const std::vector<AmbiguityMemory::Explanation> rivals{{{4, 0, 0}, 0.01, 4},
                                                         {{8, 2, 0}, 0.01, 8}};
  m.remember(5 * kS, rivals, p);
  // 0.1 s later: reach 0.8 + 4 * 0.014 + 0.1 + 0.05 * range.
  EXPECT_TRUE(m.holds({{4.9, 0, 0}, 0.01, 4.9}, 5 * kS + kS / 10, kSpeed, p));
  EXPECT_TRUE(m.holds({{8, 3.1, 0}, 0.01, 8.5}, 5 * kS + kS / 10, kSpeed, p));
  EXPECT_FALSE(m.holds({{5.5, -1, 0}, 0.01, 5.6}, 5 * kS + kS / 10, kSpeed, p));
  // Noisier poses reach farther.
  EXPECT_TRUE(m.holds({{5.5, -1, 0}, 0.2, 5.6}, 5 * kS + kS / 10, kSpeed, p));
  // The reach grows with the time since; the memory still ends.
  EXPECT_TRUE(m.holds({{5.5, -1, 0}, 0.01, 5.6}, 5 * kS + kS / 5, kSpeed, p));
  EXPECT_FALSE(m.holds({{4, 0, 0}, 0.01, 4}, 6 * kS + 1, kSpeed, p));
  EXPECT_FALSE(m.holds({{4, 0, 0}, 0.01, 4}, 4 * kS, kSpeed, p)) << "a clock step back";
  EXPECT_EQ(m.latestNs(), 5 * kS);
  // A frame whose poses are not known holds every pose.
  m.remember(5 * kS + kS / 10, {}, p);
  EXPECT_TRUE(m.holds({{-3, 7, 0}, 0.01, 7.6}, 5 * kS + kS / 5, kSpeed, p));
  m.reset();
  EXPECT_FALSE(m.holds({{4, 0, 0}, 0.01, 4}, 5 * kS + kS / 10, kSpeed, p));
  EXPECT_FALSE(m.latestNs());
}

TEST(Evidence, ValidateNamesBadParameters) {
  OrientationPrior prior;
  prior.max_abs_pitch_deg = 120;
  EXPECT_NE(validate(prior).find("max_abs_pitch_deg"), std::string::npos);
  RivalParams rivals;
  rivals.evidence_margin = -1;
  EXPECT_NE(validate(rivals).find("evidence_margin"), std::string::npos);
  rivals = RivalParams{};
  rivals.ambiguity_memory_s = -1;
  EXPECT_NE(validate(rivals).find("ambiguity_memory_s"), std::string::npos);
  prior = OrientationPrior{};
  prior.alignment_min_fixes = 3;
  EXPECT_NE(validate(prior).find("alignment_min_fixes"), std::string::npos);
}

}  // namespace
}  // namespace irpos::vision
