// Test helper: draws synthetic LED-like spots (saturated Gaussian cores) on a dark frame, without
// the simulator, so the unit tests of each stage know the exact answer.
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>

namespace irpos::vision::testing {

inline cv::Mat darkFrame(int width = 752, int height = 480, double level = 10, double noise = 2.0,
                         unsigned seed = 7) {
  cv::Mat img(height, width, CV_8UC1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(level, noise);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(n(rng));
    }
  }
  return img;
}

// Adds amplitude * exp(-r^2 / (2 sigma^2)) around `centre` (clipped to 255).
inline void addSpot(cv::Mat& img, cv::Point2d centre, double sigma, double amplitude) {
  const int reach =
      static_cast<int>(std::ceil(5 * sigma * std::sqrt(std::log(std::max(amplitude, 2.0)))));
  for (int y = static_cast<int>(centre.y) - reach; y <= static_cast<int>(centre.y) + reach; ++y) {
    for (int x = static_cast<int>(centre.x) - reach; x <= static_cast<int>(centre.x) + reach; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const double dx = x - centre.x;
      const double dy = y - centre.y;
      const double v = amplitude * std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
      auto& p = img.at<std::uint8_t>(y, x);
      p = cv::saturate_cast<std::uint8_t>(p + v);
    }
  }
}

}  // namespace irpos::vision::testing
