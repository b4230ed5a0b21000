#include "irpos/vision/evidence.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace irpos::vision {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace

std::string validate(const OrientationPrior& p) {
  std::ostringstream why;
  if (!(p.max_abs_roll_deg > 0 && p.max_abs_roll_deg <= 180)) {
    why << "max_abs_roll_deg must be in (0, 180]; ";
  }
  if (!(p.max_abs_pitch_deg > 0 && p.max_abs_pitch_deg <= 90)) {
    why << "max_abs_pitch_deg must be in (0, 90]; ";
  }
  if (!(p.attitude_gate_sigmas > 0)) why << "attitude_gate_sigmas must be > 0; ";
  if (!(p.attitude_min_gate_deg >= 0)) why << "attitude_min_gate_deg must be >= 0; ";
  if (!(p.max_attitude_age_s >= 0)) why << "max_attitude_age_s must be >= 0; ";
  if (p.alignment_min_fixes < 10) why << "alignment_min_fixes must be >= 10; ";
  return why.str();
}

double cameraRollDeg(const Eigen::Quaterniond& world_from_camera) {
  const Eigen::Vector3d right = world_from_camera * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d down = world_from_camera * Eigen::Vector3d::UnitY();
  return std::atan2(-right.z(), -down.z()) * kDegPerRad;
}

double cameraPitchDeg(const Eigen::Quaterniond& world_from_camera) {
  const Eigen::Vector3d axis = world_from_camera * Eigen::Vector3d::UnitZ();
  return std::asin(std::clamp(axis.z(), -1.0, 1.0)) * kDegPerRad;
}

double attitudeErrorDeg(const Eigen::Quaterniond& world_from_camera,
                        const AttitudeObservation& attitude) {
  const Eigen::Vector3d predicted = world_from_camera.conjugate() * Eigen::Vector3d(0, 0, -1);
  const double n = attitude.gravity_camera.norm();
  if (!(n > 0) || !std::isfinite(n)) return 180.0;
  const double c = std::clamp(predicted.dot(attitude.gravity_camera) / n, -1.0, 1.0);
  return std::acos(c) * kDegPerRad;
}

bool attitudeCurrent(const AttitudeObservation& attitude, std::int64_t stamp_ns,
                     const OrientationPrior& prior) {
  const double age_s = std::abs(static_cast<double>(stamp_ns - attitude.stamp_ns)) * 1e-9;
  return age_s <= prior.max_attitude_age_s && attitude.gravity_camera.allFinite() &&
         attitude.gravity_camera.norm() > 0 && std::isfinite(attitude.sigma_rad) &&
         attitude.sigma_rad >= 0;
}

std::optional<std::string_view> checkOrientation(const Eigen::Quaterniond& world_from_camera,
                                                 std::int64_t stamp_ns,
                                                 const std::optional<AttitudeObservation>& attitude,
                                                 const OrientationPrior& prior,
                                                 double pose_sigma_rad) {
  if (prior.max_abs_pitch_deg < 90 &&
      std::abs(cameraPitchDeg(world_from_camera)) > prior.max_abs_pitch_deg) {
    return "camera pitch outside the configured bound";
  }
  if (prior.max_abs_roll_deg < 180 &&
      std::abs(cameraRollDeg(world_from_camera)) > prior.max_abs_roll_deg) {
    return "camera roll outside the configured bound";
  }
  if (attitude && attitudeCurrent(*attitude, stamp_ns, prior)) {
    const double gate_deg =
        attitude->aligned ? prior.attitude_gate_sigmas *
                                std::hypot(attitude->sigma_rad, pose_sigma_rad) * kDegPerRad
                          : std::max(prior.attitude_gate_sigmas * attitude->sigma_rad * kDegPerRad,
                                     prior.attitude_min_gate_deg);
    if (attitudeErrorDeg(world_from_camera, *attitude) > gate_deg) {
      return "orientation disagrees with the vehicle's attitude";
    }
  }
  return std::nullopt;
}

OrientationCheck checkOrientation(const Eigen::Quaterniond& world_from_camera,
                                  std::int64_t stamp_ns,
                                  const std::optional<AttitudeObservation>& attitude,
                                  const std::optional<AttitudeObservation>& raw,
                                  const OrientationPrior& prior, double pose_sigma_rad) {
  const auto why = checkOrientation(world_from_camera, stamp_ns, attitude, prior, pose_sigma_rad);
  if (!why) return {};
  // The aligned gate is the tighter one; the raw attitude's floor is what held before the
  // alignment was learned. Between the two the pose is a rival, never a fix.
  if (attitude && attitude->aligned && raw && !raw->aligned &&
      !checkOrientation(world_from_camera, stamp_ns, raw, prior)) {
    return {OrientationVerdict::RivalOnly,
            "orientation disagrees with the vehicle's attitude (learned alignment)"};
  }
  return {OrientationVerdict::Refused, why};
}

void AttitudeAlignment::add(const Eigen::Vector3d& gravity_pose_camera,
                            const Eigen::Vector3d& gravity_imu_camera) {
  const Eigen::Vector3d g = gravity_imu_camera.normalized();
  const Eigen::Vector3d r = gravity_pose_camera.normalized() - g;
  if (!g.allFinite() || !r.allFinite()) return;
  // r = w x g = -[g]x w: normal equations of the small rotation w.
  s_.ata += Eigen::Matrix3d::Identity() - g * g.transpose();
  s_.atb += g.cross(r);
  s_.rr += r.squaredNorm();
  ++s_.fixes;
  solve();
}

void AttitudeAlignment::solve() {
  w_rad_ = Eigen::Vector3d::Zero();
  sigma_rad_ = 0;
  if (s_.fixes == 0) return;
  // Pseudo-inverse: the rotation about a gravity direction that never changed is not observable
  // (and does not move that gravity); it is left at 0.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s_.ata);
  const double top = eig.eigenvalues().maxCoeff();
  for (int i = 0; i < 3; ++i) {
    const double l = eig.eigenvalues()(i);
    if (l > 1e-3 * top)
      w_rad_ += eig.eigenvectors().col(i) * (eig.eigenvectors().col(i).dot(s_.atb) / l);
  }
  // What is left after the rotation, RMS per tangent axis (two per fix).
  const double ss = std::max(0.0, s_.rr - 2 * w_rad_.dot(s_.atb) + w_rad_.dot(s_.ata * w_rad_));
  sigma_rad_ = std::sqrt(ss / (2.0 * s_.fixes));
}

AttitudeObservation AttitudeAlignment::correct(const AttitudeObservation& attitude) const {
  AttitudeObservation a = attitude;
  if (s_.fixes == 0) return a;  // nothing learned: as given, under the mounting floor
  const Eigen::Vector3d& w = w_rad_;
  if (w.norm() > 0)
    a.gravity_camera = Eigen::AngleAxisd(w.norm(), w.normalized()) * a.gravity_camera;
  a.sigma_rad = std::max(a.sigma_rad, sigma_rad_);
  a.aligned = true;
  return a;
}

std::optional<AttitudeAlignment> AttitudeAlignment::fromState(const State& state) {
  if (state.fixes < 0 || !state.ata.allFinite() || !state.atb.allFinite() ||
      !std::isfinite(state.rr) || state.rr < 0) {
    return std::nullopt;
  }
  AttitudeAlignment a;
  a.s_ = state;
  a.solve();
  return a;
}

std::string validate(const RivalParams& p) {
  std::ostringstream why;
  if (!(p.same_pose_m >= 0 && p.same_pose_range_fraction >= 0)) {
    why << "same_pose_m and same_pose_range_fraction must be >= 0; ";
  }
  if (!(p.evidence_margin >= 0)) why << "evidence_margin must be >= 0; ";
  if (!(p.ambiguity_memory_s >= 0 && p.ambiguity_memory_s <= 10)) {
    why << "ambiguity_memory_s must be in [0, 10] s; ";
  }
  return why.str();
}

bool ambiguityRemembered(const std::optional<std::int64_t>& last_ambiguous_ns,
                         std::int64_t stamp_ns, const RivalParams& p) {
  if (!last_ambiguous_ns || p.ambiguity_memory_s <= 0) return false;
  const double dt = static_cast<double>(stamp_ns - *last_ambiguous_ns) * 1e-9;
  // A clock step back (a replay restarting) is another flight: nothing remembered.
  return dt >= 0 && dt <= p.ambiguity_memory_s;
}

bool samePose(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, double range_m,
              const RivalParams& p) {
  return (a_m - b_m).norm() <= p.same_pose_m + p.same_pose_range_fraction * range_m;
}

void AmbiguityMemory::remember(std::int64_t stamp_ns, std::span<const Explanation> poses,
                               const RivalParams& p) {
  // Entries older than the memory say nothing any more; newer ones are of another flight (a
  // clock step back).
  const auto memory_ns = static_cast<std::int64_t>(p.ambiguity_memory_s * 1e9);
  std::erase_if(entries_, [&](const Entry& e) {
    return e.stamp_ns > stamp_ns || stamp_ns - e.stamp_ns > memory_ns;
  });
  latest_ns_ = stamp_ns;
  if (poses.empty() || entries_.size() + poses.size() > kMaxEntries) {
    any_ns_ = stamp_ns;
    return;
  }
  for (const Explanation& x : poses) entries_.push_back({x, stamp_ns});
}

bool AmbiguityMemory::holds(const Explanation& pose, std::int64_t stamp_ns, double max_speed_mps,
                            const RivalParams& p) const {
  if (ambiguityRemembered(any_ns_, stamp_ns, p)) return true;
  for (const Entry& e : entries_) {
    if (!ambiguityRemembered(e.stamp_ns, stamp_ns, p)) continue;
    const double dt = static_cast<double>(stamp_ns - e.stamp_ns) * 1e-9;
    // Not capped at loss_timeout_s as the track's bound is: the question is not whether to
    // continue a track but whether this pose can be that explanation moved, and the camera may
    // have moved that far. 4 sigma of the difference of two noisy poses, and the allowance within
    // which two poses are the same (samePose).
    const double reach = max_speed_mps * dt + 4.0 * std::hypot(pose.sigma_m, e.pose.sigma_m) +
                         p.same_pose_m +
                         p.same_pose_range_fraction * std::max(pose.range_m, e.pose.range_m);
    if ((pose.position_m - e.pose.position_m).norm() <= reach) return true;
  }
  return false;
}

void AmbiguityMemory::reset() {
  entries_.clear();
  any_ns_.reset();
  latest_ns_.reset();
}

RivalChoice resolveRivals(std::span<const RivalEvidence> rivals, const RivalParams& p) {
  RivalChoice choice;
  if (rivals.empty()) return choice;
  const bool any_attitude = std::any_of(
      rivals.begin(), rivals.end(), [](const RivalEvidence& r) { return r.agrees_with_attitude; });
  const auto counts = [&](const RivalEvidence& r) {
    return !any_attitude || r.agrees_with_attitude;
  };
  bool any_track = false;
  for (const RivalEvidence& r : rivals) {
    any_track = any_track || (p.prefer_track && counts(r) && r.agrees_with_track);
  }
  const auto eligible = [&](const RivalEvidence& r) {
    return counts(r) && (!any_track || r.agrees_with_track);
  };
  for (int i = 0; i < static_cast<int>(rivals.size()); ++i) {
    if (!eligible(rivals[i]) || !rivals[i].publishable) continue;
    if (choice.index < 0 || rivals[i].cost < rivals[choice.index].cost) choice.index = i;
  }
  if (choice.index < 0) return choice;
  const RivalEvidence& best = rivals[choice.index];
  for (int i = 0; i < static_cast<int>(rivals.size()); ++i) {
    if (i == choice.index || !eligible(rivals[i])) continue;
    if (rivals[i].cost - best.cost < p.evidence_margin &&
        !samePose(rivals[i].position_m, best.position_m, best.range_m, p)) {
      choice.ambiguous = true;
    }
  }
  return choice;
}

}  // namespace irpos::vision
