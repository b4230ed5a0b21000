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
  // The same on irradiance, which is what sets a blob's size (docs/vision.md, "Blob sizes and
  // irradiance"): for two LEDs of a triple whose blobs have areas a_i < a_j, the pose allows
  // a_i / a_j >= min(1, E_i / E_j) * min(1, (d_j / d_i)^2) (E: cos of the emission angle / d^2,
  // the Lambertian LED, at its least over no vignetting and cos^4 of the field angle; the second
  // factor: a resolved emitter's image shrinks with distance). A triple whose smaller blob falls
  // short of that by more than this factor is rejected: a small ceiling spot taken as the nearer,
  // more directly lit LED. Right fixes, simulator and independent renderer: <= 1.37. 0: off.
  double size_irradiance_ratio = 2.0;
  // Blob shape (docs/vision.md, "Two LEDs merged into one blob"): a blob's spread along the image
  // rows beyond its narrowest axis (cxx - lambda_min of its area covariance, px^2; 0 for a disc
  // and for a disc with a blooming streak down its column), less the smallest such spread of the
  // other two blobs (a motion blur stretches the three alike), must not exceed this times its
  // narrowest variance lambda_min. Two touching LED images merged along a direction within 60 deg
  // of the rows give >= 1 (4 cos^2 of that angle); right fixes, simulator and independent
  // renderer, fast turns and rolling shutter included: <= 0.78 but for one blob merged with a
  // hot pixel (1.19). 0: off.
  double max_row_stretch = 1.0;
  // Blobs smaller than this (pixels of area) have no measurable shape (TripletParams::
  // shape_min_area_px): max_row_stretch does not judge them.
  double stretch_min_area_px = 9.0;
};

std::string validate(const PlausibilityParams& params);

struct PreviousFix {
  Eigen::Vector3d position_m;  // world frame
  std::int64_t stamp_ns;       // capture time
};

struct PlausibilityInput {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // world frame
  std::int64_t stamp_ns = 0;                             // capture time
  double residual_px = 0;                                // RMS reprojection error, pixels
  double max_position_sigma_m = 0;         // sqrt of the largest covariance eigenvalue, metres
  std::array<double, 3> led_distance_m{};  // camera - LED distance of A, B, C by this pose
  std::array<double, 3> blob_radius_px{};  // radius of the blobs taken for A, B, C
  // Cosine of each LED's emission angle (beam axis to camera) by this pose (LedSighting).
  std::array<double, 3> led_cos_emission{1, 1, 1};
  // Cosine of the angle between the camera's optical axis and the ray to each LED by this pose.
  std::array<double, 3> led_field_cos{1, 1, 1};
  // Covariance of each blob's pixel area (Blob::area_cov_px2: xx, yy, xy), pixels^2.
  std::array<std::array<double, 3>, 3> blob_area_cov_px2{};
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

// The size-irradiance rule alone (PlausibilityParams::size_irradiance_ratio): over the pairs
// whose blob i is the smaller, the largest factor by which a_i / a_j falls short of the least
// the pose allows (areas with one pixel of quantisation in their favour). 0 when no pair has
// blobs of different sizes.
double sizeIrradianceExcess(const PlausibilityInput& candidate);

// The shape rule alone (PlausibilityParams::max_row_stretch): the largest row stretch of a blob
// beyond the other two's, in units of its narrowest variance; 0 when no blob is judged.
double rowStretchExcess(const PlausibilityInput& candidate, const PlausibilityParams& params);

// The two rules above (size_irradiance_ratio, max_row_stretch): nullopt if the blobs can be the
// LEDs where the pose puts them, otherwise why not (static text). Not part of checkPlausibility:
// like the learned photometry, a triple the size rule rejects still explains the frame (a rival
// in Pipeline), so that removing it never leaves a look-alike alone (docs/vision.md,
// "Plausibility").
std::optional<std::string_view> checkBlobEvidence(const PlausibilityInput& candidate,
                                                  const PlausibilityParams& params);

// nullopt if plausible, otherwise why not (static text). With `previous`, includes checkMotion.
std::optional<std::string_view> checkPlausibility(const PlausibilityInput& candidate,
                                                  const std::optional<PreviousFix>& previous,
                                                  const PlausibilityParams& params);

}  // namespace irpos::vision
