// Evidence that a resected triple is the LEDs, beyond a zero-residual resection (any three points
// resect to some pose): the camera's orientation against the configured roll/pitch bounds and the
// vehicle's own attitude, agreement with the track, and the rule that picks one of several
// plausible rival triples or calls the frame ambiguous. Each rule is a free function with its own
// unit tests (evidence_test.cpp); the pipeline only wires them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace irpos::vision {

// The vehicle's attitude for one frame, as the flight controller's IMU sees it: the direction of
// gravity in the camera optical frame (x right, y down, z forward). World z is up, so gravity is
// world -z. Not wired to DDS or the flight-controller link yet: set FrameInfo::attitude.
struct AttitudeObservation {
  Eigen::Vector3d gravity_camera = Eigen::Vector3d::UnitY();  // unit vector, camera frame
  std::int64_t stamp_ns = 0;  // when the IMU measured it, same clock as FrameInfo::stamp_ns
  double sigma_rad = 0.035;   // 1-sigma angular uncertainty of gravity_camera, radians
  // gravity_camera has been corrected by a learned camera-to-IMU alignment (AttitudeAlignment)
  // and sigma_rad covers what is left of the mounting error: the mounting floor of the gate
  // (OrientationPrior::attitude_min_gate_deg) does not apply.
  bool aligned = false;
};

struct OrientationPrior {
  // Camera roll about its optical axis (0: image rows horizontal) and pitch of the optical axis
  // above the horizon, bounds in degrees. 90 / 90: no bound beyond the paper's roll within +-90.
  double max_abs_roll_deg = 90.0;
  double max_abs_pitch_deg = 90.0;
  // The pose's gravity must lie within max(gate_sigmas * sigma, min_gate_deg) of the attitude.
  double attitude_gate_sigmas = 4.0;
  double attitude_min_gate_deg = 3.0;  // floor: the camera-to-IMU mounting is never exact, degrees
  double max_attitude_age_s = 0.05;    // an attitude older (or newer) than this says nothing, s
  // Learn the residual camera-to-IMU alignment from confirmed fixes (AttitudeAlignment) and, once
  // alignment_min_fixes are in, gate the corrected attitude at attitude_gate_sigmas of the learned
  // spread (and the pose's own uncertainty) instead of the mounting floor.
  bool learn_alignment = true;
  int alignment_min_fixes = 100;
};

// The camera-to-IMU mounting is never exact (a configured mounting is off by a degree or so), so
// the gravity the IMU gives in the camera frame differs from the true one by a fixed rotation.
// Learned from confirmed fixes as a small rotation w (least squares, g_pose = g_imu + w x g_imu;
// the rotation about gravity itself is not observable and not needed), like the photometry a
// per-installation calibration (Pipeline::reset keeps it). O(1) memory: normal equations.
class AttitudeAlignment {
 public:
  // One confirmed fix: the gravity its pose implies and the IMU's, both unit, camera frame.
  void add(const Eigen::Vector3d& gravity_pose_camera, const Eigen::Vector3d& gravity_imu_camera);
  int fixes() const { return s_.fixes; }
  bool ready(const OrientationPrior& prior) const { return s_.fixes >= prior.alignment_min_fixes; }
  // The learned rotation vector taking the IMU's gravity onto the poses', radians.
  Eigen::Vector3d rotationRad() const { return w_rad_; }
  // RMS per tangent axis of what is left after the correction (IMU noise, pose noise), radians.
  double sigmaRad() const { return sigma_rad_; }
  // The attitude with its gravity corrected and sigma_rad = max(its own, sigmaRad()), aligned
  // (unchanged while nothing is learned).
  AttitudeObservation correct(const AttitudeObservation& attitude) const;

  // The accumulated sums, for saving and loading a calibration (plain numbers, no format).
  struct State {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();  // sum of (I - g g^T) over the fixes
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();  // sum of g_imu x (g_pose - g_imu)
    double rr = 0;                                  // sum of |g_pose - g_imu|^2
    int fixes = 0;                                  // fixes added
  };
  const State& state() const { return s_; }
  // nullopt if the state is not usable (negative count, non-finite sums).
  static std::optional<AttitudeAlignment> fromState(const State& state);

 private:
  // Solves the normal equations for rotationRad() and sigmaRad(): once per fix added (or state
  // loaded), not on every frame that is corrected.
  void solve();
  State s_;
  Eigen::Vector3d w_rad_ = Eigen::Vector3d::Zero();  // the solved rotation vector, radians
  double sigma_rad_ = 0;                             // the residual spread after it, radians
};

std::string validate(const OrientationPrior& prior);

// Roll of the camera about its optical axis and pitch of the axis above the horizon, degrees,
// for the rotation world_from_camera (world z up).
double cameraRollDeg(const Eigen::Quaterniond& world_from_camera);
double cameraPitchDeg(const Eigen::Quaterniond& world_from_camera);

// Angle between the gravity the pose implies in the camera frame and the measured one, degrees.
double attitudeErrorDeg(const Eigen::Quaterniond& world_from_camera,
                        const AttitudeObservation& attitude);

// Whether an attitude taken at its stamp describes the frame at stamp_ns.
bool attitudeCurrent(const AttitudeObservation& attitude, std::int64_t stamp_ns,
                     const OrientationPrior& prior);

// nullopt if the orientation is within the roll/pitch bounds and (when a current attitude is
// given) agrees with it; otherwise why not (static text). pose_sigma_rad: the 1-sigma of the
// gravity the pose implies (~ position sigma / range: the camera must keep pointing at the
// LEDs), added in quadrature to an aligned attitude's sigma.
std::optional<std::string_view> checkOrientation(const Eigen::Quaterniond& world_from_camera,
                                                 std::int64_t stamp_ns,
                                                 const std::optional<AttitudeObservation>& attitude,
                                                 const OrientationPrior& prior,
                                                 double pose_sigma_rad = 0);

// What the orientation evidence says of a pose, given the attitude the gate sees (corrected by
// the learned alignment once it is ready) and the same attitude as the flight controller gave it.
enum class OrientationVerdict {
  Accepted,   // within the roll/pitch bounds and the gate of the attitude
  RivalOnly,  // outside the aligned attitude's gate, inside the raw attitude's mounting floor:
              // not a fix (the calibration says no), but it still explains the frame as a rival
  Refused,    // outside the bounds, or outside every gate: no explanation of the frame
};

struct OrientationCheck {
  OrientationVerdict verdict = OrientationVerdict::Accepted;
  std::optional<std::string_view> why;  // why not Accepted (static text); nullopt if Accepted
};

// The pipeline's orientation rule in one place: checkOrientation above against `attitude` (with
// pose_sigma_rad), and, when that is an aligned attitude and refuses the pose, against `raw` (the
// uncorrected attitude of the same frame, under its mounting floor): passing that one is
// RivalOnly (docs/vision.md, "learned camera-to-IMU alignment").
OrientationCheck checkOrientation(const Eigen::Quaterniond& world_from_camera,
                                  std::int64_t stamp_ns,
                                  const std::optional<AttitudeObservation>& attitude,
                                  const std::optional<AttitudeObservation>& raw,
                                  const OrientationPrior& prior, double pose_sigma_rad);

// When two poses are "the same" for the ambiguity rule: the triples that gave them are the LEDs
// with a blob swapped, not different explanations of the frame.
struct RivalParams {
  double same_pose_m = 0.1;                // two poses closer than this + ...
  double same_pose_range_fraction = 0.05;  // ... this fraction of the range are the same pose
  // A plausible rival whose evidence cost (triplet score) is within this of the best one's, with
  // a different pose, makes the frame Ambiguous; farther, the best wins. Default 10: any plausible
  // rival with another pose is Ambiguous (as before issue #11): on the sim's stray_leds_hidden and
  // occlusion_flight, choosing by a 0.1 score margin turned AMBIGUOUS frames into wrong fixes.
  double evidence_margin = 10.0;
  // Rivals that continue the recent track win over those that do not. Off by default: on
  // occlusion_flight it locked onto a wrong track (42 % wrong fixes instead of 5 %).
  bool prefer_track = false;
  // After a frame that two plausible poses explained (AMBIGUOUS), no fix for this long, seconds:
  // one of the two explanations vanishing (a person hides an LED of the true triple, or the
  // look-alike leaves the view) does not say which was right. 0: off.
  double ambiguity_memory_s = 1.0;
};

std::string validate(const RivalParams& params);

// Whether a frame at stamp_ns still falls under the ambiguity of the frame at last_ambiguous_ns
// (RivalParams::ambiguity_memory_s): any pose it gives may be the survivor of two explanations
// only one of which is the LEDs (issue #11 mechanism 3; tests/external_render/FINDINGS.md F7).
bool ambiguityRemembered(const std::optional<std::int64_t>& last_ambiguous_ns,
                         std::int64_t stamp_ns, const RivalParams& params);

bool samePose(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, double range_m,
              const RivalParams& params);

// The explanations of the recent AMBIGUOUS frames (RivalParams::ambiguity_memory_s), so that a
// later pose is held only if it may be one of them left alone. A survivor of an explanation is
// that explanation's triple continued: its pose moves with the camera, at most
// max_speed_mps * dt from where the ambiguous frame put it (plus both poses' noise and the
// samePose allowance). A pose farther than that from every remembered explanation is none of
// them: a triple that was no plausible explanation of those frames, typically the LEDs' own with
// a blob that was hidden then (occlusion_flight: an LED hidden, two look-alike triples of the
// other blobs make the frame AMBIGUOUS, the LED returns; docs/vision.md).
class AmbiguityMemory {
 public:
  // One plausible pose of an ambiguous frame.
  struct Explanation {
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // world frame
    double sigma_m = 0;                                    // its 1-sigma position error, metres
    double range_m = 0;                                    // distance to the tripod, metres
  };
  // The frame at stamp_ns was AMBIGUOUS between `poses`. Empty: its poses are not known, and every
  // pose is held for the memory (ambiguityRemembered), as without the poses.
  void remember(std::int64_t stamp_ns, std::span<const Explanation> poses, const RivalParams& p);
  // Whether a pose at stamp_ns may be the survivor of a remembered explanation (then no fix).
  bool holds(const Explanation& pose, std::int64_t stamp_ns, double max_speed_mps,
             const RivalParams& p) const;
  // The stamp of the latest remembered ambiguous frame, if any.
  std::optional<std::int64_t> latestNs() const { return latest_ns_; }
  void reset();

 private:
  struct Entry {
    Explanation pose;
    std::int64_t stamp_ns = 0;  // of the ambiguous frame
  };
  // More remembered explanations than this (a frame rate far above the simulator's 60 fps with
  // rivals in every frame) are not kept one by one: every pose is held instead (safe side).
  static constexpr std::size_t kMaxEntries = 4096;
  std::vector<Entry> entries_;
  std::optional<std::int64_t> any_ns_;     // a frame whose poses are not known: hold every pose
  std::optional<std::int64_t> latest_ns_;  // the latest remembered frame
};

// One plausible triple, as the rival rule sees it.
struct RivalEvidence {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // world frame
  double range_m = 0;                                    // distance to the tripod, metres
  double cost = 0;                    // triplet score + shape evidence, lower is better
  bool agrees_with_track = false;     // within the motion bound of a recent fix
  bool agrees_with_attitude = false;  // a current attitude was given and the pose matches it
  // false: a rival only, never the fix: the pose is outside the gate of the attitude corrected
  // by the learned alignment but inside the mounting floor of the raw one. A calibration may be
  // off; such a pose still explains the frame, so it keeps a different pose from being chosen.
  bool publishable = true;
};

struct RivalChoice {
  int index = -1;          // the chosen rival, -1 if none
  bool ambiguous = false;  // two different poses equally supported: no fix
};

// Picks one of the plausible rivals (best first by triplet score, as the pipeline resects them):
//  1. if some agree with a current attitude, only those count; then, if some agree with a
//     recent track, only those count (a wrong triple rarely matches gravity or continues the
//     track);
//  2. the lowest cost of the publishable ones wins unless a rival (publishable or not) with a
//     different pose (samePose) costs within evidence_margin of it: then Ambiguous. No
//     publishable rival: index -1.
RivalChoice resolveRivals(std::span<const RivalEvidence> rivals, const RivalParams& params);

}  // namespace irpos::vision
