// Stage 7: is the pose "probable and possible" (the paper)? A pose that fails is reported as
// Implausible, never as a fix.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace irpos::vision {

struct PlausibilityParams {
  // Flight volume, world frame. The default is a room with a 3 m ceiling, the LEDs 1.2 m above the
  // floor (the paper's Air Race hall is 5 x 10 x 3 m), up to 20 m in front of the tripod.
  Eigen::Vector3d volume_min_m{0.2, -20.0, -1.2};  // lower corner
  Eigen::Vector3d volume_max_m{20.0, 20.0, 1.8};   // upper corner
  double max_speed_mps = 8.0;  // faster than this against the last fix is implausible
  // A loss of the track longer than this (seconds) ends it: the motion bound stops growing at
  // max_speed_mps * loss_timeout_s (else, after 0.35 s, a wrong triple 1.7 m off fits), and a
  // fix outside it starts a new track that must be confirmed (confirm_frames).
  double loss_timeout_s = 0.1;
  // A new track is published after this many consecutive frames that agree with each other within
  // the motion bound (or at once when the vehicle's attitude confirms it). 1: at once.
  int confirm_frames = 2;
  double max_residual_px = 1.5;       // RMS reprojection error bound, pixels
  double max_position_sigma_m = 2.0;  // sqrt of the largest covariance eigenvalue bound, metres
  // An LED nearer to the camera by this factor than another must not look smaller: a blob's size
  // falls with distance. Rejects triples mixed up from LEDs and look-alikes, whose pose puts
  // equally sized blobs at very different distances. 0: off.
  double size_distance_ratio = 1.25;
};

std::string validate(const PlausibilityParams& params);

struct PreviousFix {
  Eigen::Vector3d position_m;  // world frame
  std::int64_t stamp_ns;       // capture time
};

struct PlausibilityInput {
  Eigen::Vector3d position_m;              // world frame
  std::int64_t stamp_ns;                   // capture time
  double residual_px;                      // RMS reprojection error
  double max_position_sigma_m;             // sqrt of the largest covariance eigenvalue
  std::array<double, 3> led_distance_m{};  // camera - LED distance of A, B, C by this pose
  std::array<double, 3> blob_radius_px{};  // radius of the blobs taken for A, B, C
};

// Whether the (world frame) position is finite and inside the flight volume.
bool insideVolume(const Eigen::Vector3d& position_m, const PlausibilityParams& params);

// How a pose relates to a previous fix of the track.
enum class TrackRelation {
  Continues,  // within the motion bound
  TooFast,    // outside it, and the track was seen within loss_timeout_s: implausible
  NewTrack,   // outside it after a longer loss (or a clock step back): a track to confirm
};

// Distance a pose may be from a fix dt seconds older: max_speed_mps * min(dt, loss_timeout_s)
// plus 4 sqrt(2) sigma (at 60 fps the noise of two fixes alone would look like speed), metres.
double motionBoundM(double dt_s, double max_position_sigma_m, const PlausibilityParams& params);

TrackRelation relateToTrack(const Eigen::Vector3d& position_m, std::int64_t stamp_ns,
                            double max_position_sigma_m, const PreviousFix& previous,
                            const PlausibilityParams& params);

// A new track while it is being confirmed.
struct TrackCandidate {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // its latest fix, world frame
  std::int64_t stamp_ns = 0;                             // that fix's capture time
  int frames = 0;                                        // consecutive consistent frames so far
};

// Adds a fix that does not continue the track: it extends `candidate` when it continues it
// (relateToTrack), otherwise starts a new one. True when the candidate has confirm_frames frames.
bool confirmNewTrack(std::optional<TrackCandidate>& candidate, const Eigen::Vector3d& position_m,
                     std::int64_t stamp_ns, double max_position_sigma_m,
                     const PlausibilityParams& params);

// The speed check alone: nullopt if `position_m` at `stamp_ns` is reachable from `previous`
// or starts a new track (relateToTrack), otherwise why not.
std::optional<std::string_view> checkMotion(const Eigen::Vector3d& position_m,
                                            std::int64_t stamp_ns, double max_position_sigma_m,
                                            const PreviousFix& previous,
                                            const PlausibilityParams& params);

// nullopt if plausible, otherwise why not (static text). With `previous`, includes checkMotion.
std::optional<std::string_view> checkPlausibility(const PlausibilityInput& candidate,
                                                  const std::optional<PreviousFix>& previous,
                                                  const PlausibilityParams& params);

}  // namespace irpos::vision
