#include "irpos/body/quality.hpp"

#include <algorithm>
#include <cmath>

namespace irpos::body {

std::int8_t quality(const Eigen::Matrix3d& cov, double residual_px, const QualityParams& p) {
  const double trace = cov.trace();
  if (!std::isfinite(trace) || !std::isfinite(residual_px)) return 0;
  const double sigma = std::sqrt(std::max(0.0, trace) / 3.0);
  const double span = std::log(p.worst_sigma_m / p.best_sigma_m);
  const double by_sigma =
      std::clamp(std::log(p.worst_sigma_m / std::max(sigma, 1e-12)) / span, 0.0, 1.0);
  const double by_residual = std::clamp(
      (p.bad_residual_px - residual_px) / (p.bad_residual_px - p.good_residual_px), 0.0, 1.0);
  return static_cast<std::int8_t>(std::lround(100.0 * by_sigma * by_residual));
}

}  // namespace irpos::body
