// Drawing primitives on a float signal image (DN above the background pedestal). Each returns
// the rectangle it touched (clipped to the image, possibly empty), so that only those pixels need
// compositing with noise.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace irpos::sim {

// Adds amp * exp(-r^2 / (2 sigma^2)) around `centre`, out to where it falls below 0.2 DN.
cv::Rect addGaussian(cv::Mat& signal, const cv::Point2d& centre, double amp, double sigma);

// Adds a disc of `radius` and level `peak` with a Gaussian-blurred edge of sigma `edge`.
cv::Rect addDisc(cv::Mat& signal, const cv::Point2d& centre, double radius, double peak,
                 double edge);

// Adds a filled polygon of level `level`, edge blurred with a Gaussian of sigma `edge`.
cv::Rect addPolygon(cv::Mat& signal, const std::vector<cv::Point2d>& outline, double level,
                    double edge);

// The sensor's fixed pattern for composite(): dark offset and gain (PRNU, may be empty) per pixel.
struct FixedPattern {
  const cv::Mat& offset_dn;  // CV_32F, added to every pixel, DN
  const cv::Mat& gain;       // CV_32F multiplying the signal, or empty (gain 1)
};

// Writes the noisy, clipped pixels of `rect`: out = pedestal + offset + gain * signal +
// sigma * noise, with sigma^2 = read_noise^2 + shot_gain * (pedestal + gain * signal).
void composite(const cv::Mat& signal, const cv::Mat& noise, const FixedPattern& pattern,
               const cv::Rect& rect, double pedestal_dn, double read_noise_dn, double shot_gain,
               cv::Mat& out);

}  // namespace irpos::sim

namespace irpos::sim {

// Adds an elliptical Gaussian: amp * exp(-(u^2 / 2 su^2 + v^2 / 2 sv^2)) with u along the unit
// direction (dir_x, dir_y) and v across it, out to where it falls below 0.2 DN.
cv::Rect addEllipticalGaussian(cv::Mat& signal, const cv::Point2d& centre, double amp, double su,
                               double sv, double dir_x, double dir_y);

// Adds a Moffat profile with beta = 1.5: amp * (1 + r^2 / alpha^2)^-1.5, out to 0.2 DN.
cv::Rect addMoffat(cv::Mat& signal, const cv::Point2d& centre, double amp, double alpha);

// Blooming: in every column of `rect`, the charge pedestal + signal above full_well_dn of each
// saturated run is capped, and `fraction` of its excess fills the pixels above and below the run
// to full well, half each way (clipped at the image edge). Appends the rectangles of the streaks
// beyond `rect` to `touched`.
void bloomColumns(cv::Mat& signal, const cv::Rect& rect, double pedestal_dn, double full_well_dn,
                  double fraction, std::vector<cv::Rect>& touched);

}  // namespace irpos::sim
