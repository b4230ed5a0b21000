// Evidence that a triple of blobs is the LEDs (issue #11): each blob must have the size an LED
// has at the distance and emission angle the triple's own pose gives it. Any three points resect
// with zero residual, so geometry alone never rejects three window panes or a stray LED that
// completes two real ones; their blobs, though, are as large as LEDs at 2-4 m while the pose puts
// them at 7-18 m. How large an LED looks depends on the installation (LED power and beam, lens,
// exposure), so the relation is learned from confirmed fixes: a per-installation photometric
// calibration that persists across tracks (Pipeline::reset keeps it) and can be saved and loaded.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace irpos::vision {

struct PhotometricParams {
  bool enabled = true;  // check triples against the learned model once it is ready
  bool learn = true;    // learn from confirmed fixes (else only a model given to the pipeline)
  // A fix teaches the model only after its track has continued for this many frames: by then the
  // full-frame audit (TrackingParams::audit_every_frames) has confirmed it at least three times.
  int learn_after_frames = 10;
  int min_fixes = 100;  // fixes learned before the model is used
  // The learned ranges must span at least this ratio (max / min) before the model is used: a fit
  // over one distance says nothing about how the size falls with range.
  double min_range_span = 1.5;
  // A blob farther than this many learned standard deviations from the model's radius rejects
  // the triple (the spread of ln radius is measured on the learned fixes, floored by
  // min_sigma_ln).
  double gate_sigmas = 5.0;
  // Floor of the model's spread in ln radius. Each blob adds its own area quantisation in
  // quadrature: one pixel more or less of area a moves ln(radius) by 1 / (2a).
  double min_sigma_ln = 0.04;
  // Two labellings of the same blobs (triplet.hpp swappedLabelling): the one whose sum of
  // squared normalised excesses (photometricChi2) is lower by at least this wins; closer, the
  // frame is Ambiguous. 9: a 3-sigma difference.
  double decisive_chi2 = 9.0;
  // Direction of the LEDs' beam axis in the tripod frame (all three point into the flight area).
  Eigen::Vector3d led_axis_tripod = Eigen::Vector3d::UnitX();
  // Shape (checkShape): check each blob's shape against the learned shape of an LED's blob of
  // its radius, once ready (3 * min_fixes blobs learned).
  bool shape = true;
  // Floor of the learned spread of a blob's anisotropy (per component; anisotropy: see
  // checkShape). One calibration flight does not see every view: at 1 m and 45 deg off the axis
  // the simulator's LEDs bloom up to 0.25 more or less than its calibration flight's of the same
  // radius (5 sigma of 0.05), while a window pane is 0.3-0.6 away from an LED's shape.
  double min_sigma_shape = 0.05;
  // Spread check (checkPhotometricSpread): the part of the three blobs' excesses that they do not
  // share may have at most this chi^2 (in the sigmas above; 2 degrees of freedom, judged only
  // when all three blobs lie inside the learned range and angle). 13.8: the chi^2(2) quantile at
  // 1e-3, twice the largest of ~20 900 right fixes of the simulator (6.9, seeds 1 and 7:
  // docs/vision.md, "Learned photometry"). 0: off.
  double max_spread_chi2 = 13.8;
};

std::string validate(const PhotometricParams& params);

// One LED as a fix saw it: where the camera was relative to the LED and how large its blob was.
struct LedSighting {
  double range_m = 0;       // camera - LED distance, metres
  double cos_emission = 1;  // cosine of the angle between the LED's beam axis and the camera
  double radius_px = 0;     // radius of the LED's blob (Blob::radius_px), pixels
};

// The sightings of A, B, C that a pose implies: camera position in the tripod frame.
std::array<LedSighting, 3> sightingsOf(const Eigen::Vector3d& camera_tripod_m,
                                       const std::array<Eigen::Vector3d, 3>& leds_tripod_m,
                                       const std::array<double, 3>& radius_px,
                                       const Eigen::Vector3d& led_axis_tripod);

// One blob as the shape check sees it: its radius and the covariance of its pixel area.
struct BlobShape {
  double radius_px = 0;                         // Blob::radius_px, pixels
  std::array<double, 3> area_cov_px2{0, 0, 0};  // Blob::area_cov_px2: xx, yy, xy, pixels^2
};

// The anisotropy of a blob: ((cxx - cyy) / (cxx + cyy), 2 cxy / (cxx + cyy)) of its area
// covariance; 0 for a disc, (-0.5, 0) for an ellipse twice as tall as wide (a blooming streak
// along the columns), its length sqrt(1 - 4 det / trace^2) = (e^2 - 1) / (e^2 + 1) for
// elongation e. Scale-free, so it can be learned against the radius.
Eigen::Vector2d anisotropyOf(const std::array<double, 3>& area_cov_px2);

// The learned relation ln(blob radius) = f(ln range) + (a + b ln range) ln cos_emission: f is
// piecewise linear in ln range (knots every factor 1.5 from 0.5 m to 29 m), fitted by linear
// least squares. A saturated core's radius grows with the log of its brightness, which falls
// with 1/d^2 and the beam pattern, while the lens blur changes with range too; no closed law
// holds for every lens, so the shape over range is free. In ln radius the spread is about the
// same fraction of the size at every range (2-4 % on the simulator). O(1) memory: the normal
// equations are accumulated.
class PhotometricModel {
 public:
  static constexpr int kKnots = 11;
  static constexpr int kTerms = kKnots + 2;

  void add(const LedSighting& s);
  // Learns the shape of one LED's blob (checkShape).
  void addShape(const BlobShape& blob);
  // What an LED's blob of this radius looks like: the mean anisotropy of the learned blobs of
  // about that radius and its spread (per component, floored by params.min_sigma_shape).
  // nullopt: the shape is not learned yet (fewer than 3 * min_fixes blobs) or not near this
  // radius (more than a knot outside the learned radii).
  struct ShapePrediction {
    Eigen::Vector2d anisotropy = Eigen::Vector2d::Zero();  // mean, see anisotropyOf
    double sigma = 0;                                      // 1-sigma per component
  };
  std::optional<ShapePrediction> predictShape(double radius_px,
                                              const PhotometricParams& params) const;
  // Fixes (triples) added so far, sightings / 3.
  int fixes() const { return acc_.sightings / 3; }
  bool ready(const PhotometricParams& params) const;
  // The model's radius at (range, cos), with range and cos clamped to what was learned, pixels.
  double predictRadiusPx(double range_m, double cos_emission) const;
  // RMS of ln(radius) of the learned sightings about the model near this range (interpolated
  // between the knots' spreads), floored by params.min_sigma_ln.
  double sigmaLn(double range_m, const PhotometricParams& params) const;
  double minRangeM() const { return acc_.min_range_m; }
  double maxRangeM() const { return acc_.max_range_m; }
  double minCosEmission() const { return acc_.min_cos; }

  // The accumulated state, for saving and loading a calibration (plain numbers, no format).
  // Least-squares sums over the sightings, weighted by one knot's hat function (knot k's share of
  // each sighting): its residual spread is the model's spread at that range.
  struct Sums {
    Eigen::Matrix<double, kTerms, kTerms> xtx = Eigen::Matrix<double, kTerms, kTerms>::Zero();
    Eigen::Matrix<double, kTerms, 1> xty = Eigen::Matrix<double, kTerms, 1>::Zero();
    double yy = 0;      // sum of ln(radius)^2
    double weight = 0;  // sum of weights (sightings)
  };
  // Shape sums per knot of ln radius (knot k at kFirstShapeKnotPx * 1.25^k), each blob weighted
  // by its hat function: weight, sums of the anisotropy's components and of its squared length.
  static constexpr int kShapeKnots = 18;
  struct ShapeSums {
    std::array<double, kShapeKnots> weight{};
    std::array<double, kShapeKnots> ax{};
    std::array<double, kShapeKnots> ay{};
    std::array<double, kShapeKnots> aa{};
    int blobs = 0;             // blobs learned
    double min_radius_px = 0;  // learned radius span, pixels
    double max_radius_px = 0;
  };
  // The accumulated state, for saving and loading a calibration (plain numbers, no format).
  struct State {
    Sums all;                        // every sighting, weight 1
    std::array<Sums, kKnots> knots;  // per knot of the range term
    int sightings = 0;               // LEDs added
    double min_range_m = 0;          // learned range span, metres
    double max_range_m = 0;
    double min_cos = 1;  // most oblique view learned
    ShapeSums shape;     // the LED blobs' shape (checkShape)
  };
  const State& state() const { return acc_; }
  // nullopt and the model unchanged if the state is not usable (negative counts, NaN, bad span).
  static std::optional<PhotometricModel> fromState(const State& state);

 private:
  void refit() const;

  State acc_;
  mutable bool fitted_ = false;
  mutable Eigen::Matrix<double, kTerms, 1> beta_ = Eigen::Matrix<double, kTerms, 1>::Zero();
  mutable std::array<double, kKnots> rms_ln_{};  // RMS of ln(radius) about the fit, per knot
};

// Whether the three sightings (of a candidate pose) agree with the model. Outside the learned
// range or angle the check is one-sided: an LED farther (or more oblique) than any learned is
// at most as large as the model's largest there, a nearer one at least as large. nullopt: they
// agree (or the model is not ready); otherwise why not.
std::optional<std::string_view> checkPhotometry(const std::array<LedSighting, 3>& sightings,
                                                const PhotometricModel& model,
                                                const PhotometricParams& params);

// Whether the three blobs of a triple have an LED's shape. An LED's blob is the saturated core of
// a point's image: round, or stretched along the columns by blooming by as much as the learned
// blobs of its radius are, plus what all three share: the motion blur and the rolling shutter's
// shear of the frame (the image moves alike at the three LEDs). So each blob's excess over the
// learned shape, in pixels^2 ((anisotropy - mean) * trace / 2), is split into a part the three
// share (their weighted mean) and the rest; the rest must be within params.gate_sigmas of the
// learned spread, and the shared part within it too, plus what a motion blur of blur_px pixels
// gives (a streak of length L adds L^2 / 24 there): blur_px is the track's image motion per
// frame, which the exposure cannot exceed. A window pane is a rectangle, mostly wider than tall
// (while blooming makes an LED taller than wide) and of another aspect than its neighbours.
// Blobs of a radius the shape was not learned at are not judged. nullopt: they agree.
std::optional<std::string_view> checkShape(const std::array<BlobShape, 3>& blobs,
                                           const PhotometricModel& model,
                                           const PhotometricParams& params, double blur_px);

// Sum over the three sightings of (ln(radius / model radius) / gate sigma)^2, where gate sigma
// is the one checkPhotometry uses (without gate_sigmas); sightings outside the learned range
// count 0. nullopt when the model is not ready or the check is off.
std::optional<double> photometricChi2(const std::array<LedSighting, 3>& sightings,
                                      const PhotometricModel& model,
                                      const PhotometricParams& params);

// How far the three blobs' sizes disagree with each other at the pose's distances and angles:
// each blob's excess ln(radius / model radius) over its sigma (as photometricChi2), less the
// excesses' weighted mean, squared and summed over the blobs inside the learned range and angle.
// What all three share (an exposure or a background that grows every core alike, a bias of the
// model at that range) cancels; what is left is one blob unlike the other two where the pose
// puts them: a stray LED standing in for a hidden one, whose wrong pose gets the LEDs' relative
// distances wrong. degrees_of_freedom: blobs judged - 1 (0: nothing to compare).
struct PhotometricSpread {
  double chi2 = 0;             // sum of squared deviations from the weighted mean excess, sigma^2
  int degrees_of_freedom = 0;  // blobs inside the learned range and angle, less one
};
std::optional<PhotometricSpread> photometricSpread(const std::array<LedSighting, 3>& sightings,
                                                   const PhotometricModel& model,
                                                   const PhotometricParams& params);

// The spread check: nullopt when the spread's chi^2 is within params.max_spread_chi2, or the check
// is off, the model not ready, or a blob lies outside the learned range or angle (at that edge,
// 1 m and 45 deg off the axis, right triples' blobs differ by up to 12 sigma^2 from the model
// relative to each other); otherwise why not.
std::optional<std::string_view> checkPhotometricSpread(const std::array<LedSighting, 3>& sightings,
                                                       const PhotometricModel& model,
                                                       const PhotometricParams& params);

}  // namespace irpos::vision
