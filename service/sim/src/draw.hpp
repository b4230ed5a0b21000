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

// Writes the noisy, clipped pixels of `rect`: out = pedestal + signal + sigma(signal) * noise,
// with sigma^2 = read_noise^2 + shot_gain * (pedestal + signal).
void composite(const cv::Mat& signal, const cv::Mat& noise, const cv::Rect& rect,
               double pedestal_dn, double read_noise_dn, double shot_gain, cv::Mat& out);

}  // namespace irpos::sim
