#include "irpos/vision/photometry.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace irpos::vision {

namespace {

// Beyond this the beam is so oblique that the LED is hardly seen; also keeps ln(cos) finite.
constexpr double kMinCos = 0.05;
// Ridge on the normal equations: keeps the fit defined while the data spans few angles.
constexpr double kRidge = 1e-6;
// A knot needs this much hat weight (sightings near it) for a spread of its own.
constexpr double kMinKnotWeight = 30;

// Knot k of the piecewise-linear range term sits at kFirstKnotM * kKnotRatio^k.
constexpr double kFirstKnotM = 0.5;
constexpr double kKnotRatio = 1.5;

// Shape knot k sits at kFirstShapeKnotPx * kShapeKnotRatio^k pixels of radius (1 to 44 px).
constexpr double kFirstShapeKnotPx = 1.0;
constexpr double kShapeKnotRatio = 1.25;
// A shape knot needs this much hat weight (blobs near it) to say what an LED looks like there:
// the spread is mostly the floor min_sigma_shape, and the mean of 4 blobs is known to a third of
// it.
constexpr double kMinShapeKnotWeight = 4;

// The two shape knots about radius r and their hat weights.
struct ShapeHat {
  int k;      // lower knot
  double w1;  // weight of knot k + 1 (knot k has 1 - w1)
};
ShapeHat shapeHat(double radius_px) {
  constexpr int n = PhotometricModel::kShapeKnots;
  const double u = std::clamp(
      std::log(std::max(radius_px, 1e-3) / kFirstShapeKnotPx) / std::log(kShapeKnotRatio), 0.0,
      static_cast<double>(n - 1));
  const int k = std::min(static_cast<int>(u), n - 2);
  return {k, u - k};
}

Eigen::Matrix<double, PhotometricModel::kTerms, 1> features(double range_m, double cos_emission) {
  constexpr int kKnots = PhotometricModel::kKnots;
  Eigen::Matrix<double, PhotometricModel::kTerms, 1> x;
  x.setZero();
  const double ld = std::log(std::max(range_m, 1e-3));
  const double u = std::clamp((ld - std::log(kFirstKnotM)) / std::log(kKnotRatio), 0.0,
                              static_cast<double>(kKnots - 1));
  const int k = std::min(static_cast<int>(u), kKnots - 2);
  x(k) = 1.0 - (u - k);
  x(k + 1) = u - k;
  const double lc = std::log(std::max(cos_emission, kMinCos));
  x(kKnots) = lc;
  x(kKnots + 1) = lc * ld;
  return x;
}

}  // namespace

std::string validate(const PhotometricParams& p) {
  std::ostringstream why;
  if (p.learn_after_frames < 1) why << "learn_after_frames must be >= 1; ";
  if (p.min_fixes < 10) why << "min_fixes must be >= 10; ";
  if (!(p.min_range_span >= 1)) why << "min_range_span must be >= 1; ";
  if (!(p.gate_sigmas > 0)) why << "gate_sigmas must be > 0; ";
  if (!(p.min_sigma_ln > 0)) why << "min_sigma_ln must be > 0; ";
  if (!(p.decisive_chi2 >= 0)) why << "decisive_chi2 must be >= 0; ";
  if (!(p.max_spread_chi2 >= 0)) why << "max_spread_chi2 must be >= 0 (0: off); ";
  if (!(p.led_axis_tripod.allFinite() && p.led_axis_tripod.norm() > 1e-9)) {
    why << "led_axis_tripod must be a finite non-zero vector; ";
  }
  return why.str();
}

std::array<LedSighting, 3> sightingsOf(const Eigen::Vector3d& camera_tripod_m,
                                       const std::array<Eigen::Vector3d, 3>& leds_tripod_m,
                                       const std::array<double, 3>& radius_px,
                                       const Eigen::Vector3d& led_axis_tripod) {
  const Eigen::Vector3d axis = led_axis_tripod.normalized();
  std::array<LedSighting, 3> out;
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d to_camera = camera_tripod_m - leds_tripod_m[i];
    out[i].range_m = to_camera.norm();
    out[i].cos_emission = out[i].range_m > 0 ? axis.dot(to_camera) / out[i].range_m : 0.0;
    out[i].radius_px = radius_px[i];
  }
  return out;
}

void PhotometricModel::add(const LedSighting& s) {
  if (!(s.range_m > 0) || !std::isfinite(s.range_m) || !(s.radius_px > 0) ||
      !std::isfinite(s.radius_px) || !(s.cos_emission >= kMinCos)) {
    return;
  }
  const auto x = features(s.range_m, s.cos_emission);
  const double y = std::log(s.radius_px);
  const auto accumulate = [&](Sums& sums, double w) {
    sums.xtx += w * x * x.transpose();
    sums.xty += w * x * y;
    sums.yy += w * y * y;
    sums.weight += w;
  };
  accumulate(acc_.all, 1.0);
  for (int k = 0; k < kKnots; ++k) {
    if (x(k) > 0) accumulate(acc_.knots[k], x(k));
  }
  if (acc_.sightings == 0) {
    acc_.min_range_m = acc_.max_range_m = s.range_m;
    acc_.min_cos = s.cos_emission;
  } else {
    acc_.min_range_m = std::min(acc_.min_range_m, s.range_m);
    acc_.max_range_m = std::max(acc_.max_range_m, s.range_m);
    acc_.min_cos = std::min(acc_.min_cos, s.cos_emission);
  }
  ++acc_.sightings;
  fitted_ = false;
}

bool PhotometricModel::ready(const PhotometricParams& p) const {
  return fixes() >= p.min_fixes && acc_.min_range_m > 0 &&
         acc_.max_range_m >= p.min_range_span * acc_.min_range_m;
}

void PhotometricModel::refit() const {
  if (fitted_) return;
  Eigen::Matrix<double, kTerms, kTerms> a = acc_.all.xtx;
  a.diagonal().array() += kRidge * std::max(1.0, a.trace());
  beta_ = a.ldlt().solve(acc_.all.xty);
  // Residual sums of squares from the accumulated sums: yy - 2 b'X'y + b'X'Xb.
  const auto sse = [&](const Sums& k) {
    return std::max(0.0, k.yy - 2.0 * beta_.dot(k.xty) + beta_.dot(k.xtx * beta_));
  };
  const double dof = std::max(1.0, acc_.all.weight - kTerms);
  const double global = std::sqrt(sse(acc_.all) / dof);
  for (int k = 0; k < kKnots; ++k) {
    // A knot with few sightings keeps the global spread rather than a noisy one of its own.
    const Sums& knot = acc_.knots[k];
    rms_ln_[k] = knot.weight >= kMinKnotWeight ? std::sqrt(sse(knot) / knot.weight) : global;
  }
  fitted_ = true;
}

double PhotometricModel::predictRadiusPx(double range_m, double cos_emission) const {
  refit();
  const double d = std::clamp(range_m, acc_.min_range_m, acc_.max_range_m);
  const double c = std::clamp(cos_emission, acc_.min_cos, 1.0);
  return std::exp(beta_.dot(features(d, c)));
}

double PhotometricModel::sigmaLn(double range_m, const PhotometricParams& p) const {
  refit();
  const double d = std::clamp(range_m, acc_.min_range_m, acc_.max_range_m);
  const auto x = features(d, 1.0);
  double sigma = 0;
  for (int k = 0; k < kKnots; ++k) sigma += x(k) * rms_ln_[k];
  return std::max(sigma, p.min_sigma_ln);
}

Eigen::Vector2d anisotropyOf(const std::array<double, 3>& c) {
  const double trace = c[0] + c[1];
  if (!(trace > 0)) return Eigen::Vector2d::Zero();
  return {(c[0] - c[1]) / trace, 2 * c[2] / trace};
}

void PhotometricModel::addShape(const BlobShape& b) {
  const Eigen::Vector2d a = anisotropyOf(b.area_cov_px2);
  if (!(b.radius_px > 0) || !std::isfinite(b.radius_px) || !a.allFinite()) return;
  ShapeSums& sh = acc_.shape;
  const ShapeHat h = shapeHat(b.radius_px);
  for (const auto& [k, w] : {std::pair{h.k, 1 - h.w1}, std::pair{h.k + 1, h.w1}}) {
    const auto i = static_cast<std::size_t>(k);
    sh.weight[i] += w;
    sh.ax[i] += w * a.x();
    sh.ay[i] += w * a.y();
    sh.aa[i] += w * a.squaredNorm();
  }
  sh.min_radius_px = sh.blobs == 0 ? b.radius_px : std::min(sh.min_radius_px, b.radius_px);
  sh.max_radius_px = std::max(sh.max_radius_px, b.radius_px);
  ++sh.blobs;
}

std::optional<PhotometricModel::ShapePrediction> PhotometricModel::predictShape(
    double radius_px, const PhotometricParams& p) const {
  const ShapeSums& sh = acc_.shape;
  if (sh.blobs < 3 * p.min_fixes) return std::nullopt;
  // Within a knot's step of the learned radii only: how a larger or smaller LED blooms is not
  // known.
  if (!(radius_px >= sh.min_radius_px / kShapeKnotRatio &&
        radius_px <= sh.max_radius_px * kShapeKnotRatio)) {
    return std::nullopt;
  }
  const ShapeHat h = shapeHat(std::clamp(radius_px, sh.min_radius_px, sh.max_radius_px));
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double var = 0;
  double used = 0;
  for (const auto& [k, w] : {std::pair{h.k, 1 - h.w1}, std::pair{h.k + 1, h.w1}}) {
    const auto i = static_cast<std::size_t>(k);
    if (sh.weight[i] < kMinShapeKnotWeight || w <= 0) continue;
    const Eigen::Vector2d m{sh.ax[i] / sh.weight[i], sh.ay[i] / sh.weight[i]};
    // Per component: half the mean squared distance from the knot's mean.
    const double v = std::max(0.0, 0.5 * (sh.aa[i] / sh.weight[i] - m.squaredNorm()));
    mean += w * m;
    var += w * v;
    used += w;
  }
  if (used <= 0) return std::nullopt;
  return ShapePrediction{mean / used, std::max(std::sqrt(var / used), p.min_sigma_shape)};
}

std::optional<PhotometricModel> PhotometricModel::fromState(const State& s) {
  bool finite =
      std::isfinite(s.min_range_m) && std::isfinite(s.max_range_m) && std::isfinite(s.min_cos);
  const auto usable = [](const Sums& k) {
    return k.xtx.allFinite() && k.xty.allFinite() && std::isfinite(k.yy) && k.weight >= 0 &&
           std::isfinite(k.weight);
  };
  finite = finite && usable(s.all);
  for (const Sums& k : s.knots) finite = finite && usable(k);
  if (!finite || s.sightings < 0) return std::nullopt;
  const ShapeSums& sh = s.shape;
  for (std::size_t i = 0; i < sh.weight.size(); ++i) {
    if (!(sh.weight[i] >= 0 && std::isfinite(sh.weight[i]) && std::isfinite(sh.ax[i]) &&
          std::isfinite(sh.ay[i]) && sh.aa[i] >= 0 && std::isfinite(sh.aa[i]))) {
      return std::nullopt;
    }
  }
  if (sh.blobs < 0 ||
      (sh.blobs > 0 && !(sh.min_radius_px > 0 && sh.max_radius_px >= sh.min_radius_px &&
                         std::isfinite(sh.max_radius_px)))) {
    return std::nullopt;
  }
  if (s.sightings > 0 && !(s.min_range_m > 0 && s.max_range_m >= s.min_range_m &&
                           s.min_cos >= kMinCos && s.min_cos <= 1.0)) {
    return std::nullopt;
  }
  PhotometricModel m;
  m.acc_ = s;
  return m;
}

namespace {

// ln(radius / model radius) and the 1-sigma it is judged by (model spread and the blob's own area
// quantisation in quadrature).
struct Excess {
  double ln;
  double sigma;
};

Excess excessOf(const LedSighting& s, const PhotometricModel& model,
                const PhotometricParams& params) {
  const double area_px = std::numbers::pi * s.radius_px * s.radius_px;
  const double quantisation = 0.5 / std::max(area_px, 1.0);
  return {std::log(s.radius_px / model.predictRadiusPx(s.range_m, s.cos_emission)),
          std::hypot(model.sigmaLn(s.range_m, params), quantisation)};
}

}  // namespace

std::optional<std::string_view> checkPhotometry(const std::array<LedSighting, 3>& sightings,
                                                const PhotometricModel& model,
                                                const PhotometricParams& params) {
  if (!params.enabled || !model.ready(params)) return std::nullopt;
  for (const LedSighting& s : sightings) {
    if (!(s.radius_px > 0)) return "a blob has no size";
    const Excess e = excessOf(s, model, params);
    const double gate = params.gate_sigmas * e.sigma;
    // Outside what was learned the model is clamped to its edge; the LED's true size lies beyond
    // it on one side only: smaller when farther or more oblique, larger when nearer.
    const bool farther = s.range_m > model.maxRangeM() || s.cos_emission < model.minCosEmission();
    const bool nearer = s.range_m < model.minRangeM();
    if (farther && nearer) continue;  // the two effects cancel to an unknown degree: no verdict
    if (e.ln > gate && !nearer) {
      return "a blob is larger than an LED at the pose's distance (learned photometry)";
    }
    if (e.ln < -gate && !farther) {
      return "a blob is smaller than an LED at the pose's distance (learned photometry)";
    }
  }
  return std::nullopt;
}

std::optional<double> photometricChi2(const std::array<LedSighting, 3>& sightings,
                                      const PhotometricModel& model,
                                      const PhotometricParams& params) {
  if (!params.enabled || !model.ready(params)) return std::nullopt;
  double chi2 = 0;
  for (const LedSighting& s : sightings) {
    const bool inside = s.range_m >= model.minRangeM() && s.range_m <= model.maxRangeM() &&
                        s.cos_emission >= model.minCosEmission();
    if (!inside || !(s.radius_px > 0)) continue;
    const Excess e = excessOf(s, model, params);
    chi2 += (e.ln / e.sigma) * (e.ln / e.sigma);
  }
  return chi2;
}

std::optional<PhotometricSpread> photometricSpread(const std::array<LedSighting, 3>& sightings,
                                                   const PhotometricModel& model,
                                                   const PhotometricParams& params) {
  if (!params.enabled || !model.ready(params)) return std::nullopt;
  std::array<double, 3> z{};
  std::array<double, 3> w{};
  int n = 0;
  double sum_w = 0;
  double sum_wz = 0;
  for (const LedSighting& s : sightings) {
    // Only where the model was learned: beyond it the check is one-sided (checkPhotometry).
    const bool inside = s.range_m >= model.minRangeM() && s.range_m <= model.maxRangeM() &&
                        s.cos_emission >= model.minCosEmission();
    if (!inside || !(s.radius_px > 0)) continue;
    const Excess e = excessOf(s, model, params);
    // The mean in ln radius, weighted by 1 / sigma^2; deviations then in each blob's sigma.
    z[n] = e.ln;
    w[n] = 1.0 / (e.sigma * e.sigma);
    sum_w += w[n];
    sum_wz += w[n] * e.ln;
    ++n;
  }
  PhotometricSpread out;
  if (n < 2) return out;
  const double mean = sum_wz / sum_w;
  for (int i = 0; i < n; ++i) out.chi2 += w[i] * (z[i] - mean) * (z[i] - mean);
  out.degrees_of_freedom = n - 1;
  return out;
}

std::optional<std::string_view> checkPhotometricSpread(const std::array<LedSighting, 3>& sightings,
                                                       const PhotometricModel& model,
                                                       const PhotometricParams& params) {
  if (!(params.max_spread_chi2 > 0)) return std::nullopt;
  const auto spread = photometricSpread(sightings, model, params);
  if (!spread || spread->degrees_of_freedom < 2 || spread->chi2 <= params.max_spread_chi2) {
    return std::nullopt;
  }
  return "the blobs' sizes disagree with each other at the pose's distances (learned photometry)";
}

std::optional<std::string_view> checkShape(const std::array<BlobShape, 3>& blobs,
                                           const PhotometricModel& model,
                                           const PhotometricParams& params, double blur_px) {
  if (!params.enabled || !params.shape) return std::nullopt;
  // Each blob's excess over the learned shape in pixels^2 (deviatoric part of the area
  // covariance less the learned one), and its 1-sigma.
  std::array<Eigen::Vector2d, 3> excess;
  std::array<double, 3> sigma{};
  std::array<bool, 3> judged{};
  Eigen::Vector2d shared = Eigen::Vector2d::Zero();
  double weights = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto predicted = model.predictShape(blobs[i].radius_px, params);
    if (!predicted) continue;
    const auto& c = blobs[i].area_cov_px2;
    const double half_trace = 0.5 * (c[0] + c[1]);
    if (!(half_trace > 0)) continue;
    excess[i] = (anisotropyOf(c) - predicted->anisotropy) * half_trace;
    sigma[i] = predicted->sigma * half_trace;
    judged[i] = true;
    const double w = 1.0 / (sigma[i] * sigma[i]);
    shared += w * excess[i];
    weights += w;
  }
  if (weights <= 0) return std::nullopt;
  shared /= weights;
  const double g = params.gate_sigmas;
  for (std::size_t i = 0; i < 3; ++i) {
    if (judged[i] && (excess[i] - shared).norm() > g * sigma[i]) {
      return "a blob's shape is not an LED's of its size";
    }
  }
  const double blur_allowance_px2 = blur_px * blur_px / 24.0;
  if (shared.norm() > g / std::sqrt(weights) + blur_allowance_px2) {
    return "the blobs are stretched alike beyond the track's motion blur";
  }
  return std::nullopt;
}

}  // namespace irpos::vision
