#include "noise.hpp"

#include "random.hpp"

namespace irpos::sim {

namespace {
constexpr std::uint64_t kNoiseStream = 0x6E6F697365ULL;  // "noise"
}

NoiseBank::NoiseBank(int width_px, int height_px, std::uint64_t seed)
    : width_px_(width_px), height_px_(height_px), seed_(seed) {
  // cv::RNG is a fixed multiply-with-carry generator: the same seed gives the same bank anywhere.
  cv::RNG rng(mix64(seed ^ kNoiseStream) | 1U);
  bank_.reserve(kFrames);
  for (int k = 0; k < kFrames; ++k) {
    cv::Mat m(height_px + kPadPx, width_px + kPadPx, CV_32F);
    rng.fill(m, cv::RNG::NORMAL, 0.0, 1.0);
    bank_.push_back(m);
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
