// Precomputed sensor noise: generating ~360k Gaussian numbers per frame would cap rendering near
// 100 frames/s, so a few noise frames are generated once per seed and each frame takes a
// deterministic, shifted view into one of them. The sensor's fixed patterns (column offsets, dark
// offsets, hot pixels, gain variation) are generated once too: they are the same in every frame.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "irpos/sim/scenario.hpp"

namespace irpos::sim {

class NoiseBank {
 public:
  NoiseBank(int width_px, int height_px, std::uint64_t seed, const SensorConfig& sensor = {});

  // Standard normal noise (CV_32F, width x height) for frame `index`: a view into the bank, no
  // copy. The same index always gives the same view; neighbouring indices differ.
  cv::Mat frame(std::uint64_t index) const;

  // Fixed dark offset per pixel, DN (CV_32F): column offsets + DSNU + hot pixels (>= 255 - the
  // background for saturated ones). All zero when the sensor has no such defects.
  const cv::Mat& offset() const { return offset_; }
  // Fixed gain per pixel (CV_32F, around 1): PRNU. Empty when prnu is 0.
  const cv::Mat& gain() const { return gain_; }
  // Positions of the hot pixels (for tests and diagnostics).
  const std::vector<cv::Point>& hotPixels() const { return hot_; }

 private:
  static constexpr int kFrames = 4;  // bank size
  static constexpr int kPadPx = 64;  // extra rows/columns: room for the per-frame offset
  std::vector<cv::Mat> bank_;        // kFrames noise frames, (height + pad) x (width + pad)
  cv::Mat offset_;                   // fixed dark offset, DN, width x height
  cv::Mat gain_;                     // fixed gain (PRNU), width x height, or empty
  std::vector<cv::Point> hot_;       // hot pixel positions
  int width_px_;                     // frame width, pixels
  int height_px_;                    // frame height, pixels
  std::uint64_t seed_;               // selects bank frame and offset with the index
};

}  // namespace irpos::sim
