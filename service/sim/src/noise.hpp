// Precomputed sensor noise: generating ~360k Gaussian numbers per frame would cap rendering near
// 100 frames/s, so a few noise frames are generated once per seed and each frame takes a
// deterministic, shifted view into one of them.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace irpos::sim {

class NoiseBank {
 public:
  NoiseBank(int width_px, int height_px, std::uint64_t seed);

  // Standard normal noise (CV_32F, width x height) for frame `index`: a view into the bank, no
  // copy. The same index always gives the same view; neighbouring indices differ.
  cv::Mat frame(std::uint64_t index) const;

 private:
  static constexpr int kFrames = 4;  // bank size
  static constexpr int kPadPx = 64;  // extra rows/columns: room for the per-frame offset
  std::vector<cv::Mat> bank_;        // kFrames noise frames, (height + pad) x (width + pad)
  int width_px_;                     // frame width, pixels
  int height_px_;                    // frame height, pixels
  std::uint64_t seed_;               // selects bank frame and offset with the index
};

}  // namespace irpos::sim
