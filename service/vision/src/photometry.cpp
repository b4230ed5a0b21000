#include "irpos/vision/photometry.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace irpos::vision {

namespace {

// Beyond this the beam is so oblique that the LED is hardly seen; also keeps ln(cos) finite.
constexpr double kMinCos = 0.05;
// Ridge on the normal equations: keeps the fit defined while the data spans few angles.
constexpr double kRidge = 1e-6;

// Knot k of the piecewise-linear range term sits at kFirstKnotM * kKnotRatio^k.
constexpr double kFirstKnotM = 0.5;
constexpr double kKnotRatio = 1.5;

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
  acc_.xtx += x * x.transpose();
  acc_.xty += x * y;
  acc_.yy += y * y;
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
  Eigen::Matrix<double, kTerms, kTerms> a = acc_.xtx;
  a.diagonal().array() += kRidge * std::max(1.0, a.trace());
  beta_ = a.ldlt().solve(acc_.xty);
  // Residual sum of squares from the accumulated sums: yy - 2 b'X'y + b'X'Xb.
  const double sse = acc_.yy - 2.0 * beta_.dot(acc_.xty) + beta_.dot(acc_.xtx * beta_);
  rms_ln_ = acc_.sightings > kTerms
                ? std::sqrt(std::max(0.0, sse) / static_cast<double>(acc_.sightings - kTerms))
                : 0.0;
  fitted_ = true;
}

double PhotometricModel::predictRadiusPx(double range_m, double cos_emission) const {
  refit();
  const double d = std::clamp(range_m, acc_.min_range_m, acc_.max_range_m);
  const double c = std::clamp(cos_emission, acc_.min_cos, 1.0);
  return std::exp(beta_.dot(features(d, c)));
}

double PhotometricModel::sigmaLn(const PhotometricParams& p) const {
  refit();
  return std::max(rms_ln_, p.min_sigma_ln);
}

std::optional<PhotometricModel> PhotometricModel::fromState(const State& s) {
  const bool finite = s.xtx.allFinite() && s.xty.allFinite() && std::isfinite(s.yy) &&
                      std::isfinite(s.min_range_m) && std::isfinite(s.max_range_m) &&
                      std::isfinite(s.min_cos);
  if (!finite || s.sightings < 0) return std::nullopt;
  if (s.sightings > 0 && !(s.min_range_m > 0 && s.max_range_m >= s.min_range_m &&
                           s.min_cos >= kMinCos && s.min_cos <= 1.0)) {
    return std::nullopt;
  }
  PhotometricModel m;
  m.acc_ = s;
  return m;
}

std::optional<std::string_view> checkPhotometry(const std::array<LedSighting, 3>& sightings,
                                                const PhotometricModel& model,
                                                const PhotometricParams& params) {
  if (!params.enabled || !model.ready(params)) return std::nullopt;
  const double gate = params.gate_sigmas * model.sigmaLn(params);
  for (const LedSighting& s : sightings) {
    if (!(s.radius_px > 0)) return "a blob has no size";
    const double excess = std::log(s.radius_px / model.predictRadiusPx(s.range_m, s.cos_emission));
    // Outside what was learned the model is clamped to its edge; the LED's true size lies beyond
    // it on one side only: smaller when farther or more oblique, larger when nearer.
    const bool farther = s.range_m > model.maxRangeM() || s.cos_emission < model.minCosEmission();
    const bool nearer = s.range_m < model.minRangeM();
    if (farther && nearer) continue;  // the two effects cancel to an unknown degree: no verdict
    if (excess > gate && !nearer) {
      return "a blob is larger than an LED at the pose's distance (learned photometry)";
    }
    if (excess < -gate && !farther) {
      return "a blob is smaller than an LED at the pose's distance (learned photometry)";
    }
  }
  return std::nullopt;
}

}  // namespace irpos::vision
