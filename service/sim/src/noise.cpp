#include "noise.hpp"

#include "random.hpp"

namespace irpos::sim {

namespace {
constexpr std::uint64_t kNoiseStream = 0x6E6F697365ULL;    // "noise"
constexpr std::uint64_t kPatternStream = 0x6670617474ULL;  // "fpatt"
constexpr double kHotSaturatedDn = 400.0;                  // a saturated hot pixel's dark signal
}  // namespace

NoiseBank::NoiseBank(int width_px, int height_px, std::uint64_t seed, const SensorConfig& sensor)
    : width_px_(width_px), height_px_(height_px), seed_(seed) {
  // cv::RNG is a fixed multiply-with-carry generator: the same seed gives the same bank anywhere.
  cv::RNG rng(mix64(seed ^ kNoiseStream) | 1U);
  bank_.reserve(kFrames);
  for (int k = 0; k < kFrames; ++k) {
    cv::Mat m(height_px + kPadPx, width_px + kPadPx, CV_32F);
    rng.fill(m, cv::RNG::NORMAL, 0.0, 1.0);
    bank_.push_back(m);
  }

  // Fixed patterns: their own stream, so that switching one off leaves the others in place.
  cv::RNG fp(mix64(seed ^ kPatternStream) | 1U);
  offset_ = cv::Mat::zeros(height_px, width_px, CV_32F);
  cv::Mat column(1, width_px, CV_32F);
  fp.fill(column, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat dsnu(height_px, width_px, CV_32F);
  fp.fill(dsnu, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat prnu(height_px, width_px, CV_32F);
  fp.fill(prnu, cv::RNG::NORMAL, 0.0, 1.0);
  for (int y = 0; y < height_px; ++y) {
    float* o = offset_.ptr<float>(y);
    const float* d = dsnu.ptr<float>(y);
    const float* c = column.ptr<float>(0);
    for (int x = 0; x < width_px; ++x) {
      o[x] = static_cast<float>(sensor.column_offset_dn * static_cast<double>(c[x]) +
                                sensor.dsnu_dn * static_cast<double>(d[x]));
    }
  }
  if (sensor.prnu > 0) prnu.convertTo(gain_, CV_32F, sensor.prnu, 1.0);

  Rng hot(frameSeed(seed, kPatternStream, 1));
  const auto count = static_cast<std::size_t>(sensor.hot_pixel_fraction * width_px *
                                              static_cast<double>(height_px));
  for (std::size_t k = 0; k < count; ++k) {
    // One draw a statement (the order of a call's arguments is unspecified: GCC draws right to
    // left, clang left to right, and the frames would differ by compiler). y first: GCC's order.
    const double y = hot.uniform(0, height_px);
    const double x = hot.uniform(0, width_px);
    const cv::Point p(static_cast<int>(x), static_cast<int>(y));
    const bool saturated = hot.uniform() < sensor.hot_saturated_fraction;
    const double dn =
        saturated ? kHotSaturatedDn : hot.uniform(sensor.hot_min_dn, sensor.hot_max_dn);
    offset_.at<float>(p) += static_cast<float>(dn);
    hot_.push_back(p);
    if (hot.uniform() < sensor.hot_cluster_fraction && p.x + 1 < width_px) {
      const cv::Point q(p.x + 1, p.y);  // a cluster: the right neighbour, about half as hot
      offset_.at<float>(q) += static_cast<float>(0.5 * dn);
      hot_.push_back(q);
    }
  }
}

cv::Mat NoiseBank::frame(std::uint64_t index) const {
  const std::uint64_t h = frameSeed(seed_, kNoiseStream, index);
  const auto k = static_cast<std::size_t>(h % kFrames);
  const int ox = static_cast<int>((h >> 8U) % kPadPx);
  const int oy = static_cast<int>((h >> 24U) % kPadPx);
  return bank_[k](cv::Rect(ox, oy, width_px_, height_px_));
}

}  // namespace irpos::sim
