// Stage 1: the binarisation threshold from the histogram (the paper's rule, made cheap).
//
// The rule, as in the paper: the LEDs are the brightest objects, so their pixels form the peak at
// the bright end of the histogram, and the threshold is set below that peak.
//  1. background b = median of a sparse sample (every `sample_step`-th pixel of every
//     `sample_step`-th row): the LEDs cover far too few pixels to move it.
//  2. only pixels >= floor = b + min_contrast can belong to an LED; they are counted densely
//     (the scan skips dark 64-pixel blocks and 16-pixel stretches with SIMD, which is why this is
//     ~20x faster than a full cv::calcHist).
// Steps 1 and 2 share one sequential pass over the frame: it takes the sample rows' sample and
// every row's maximum (SIMD); only the rows whose maximum reaches the floor are then looked at
// again for their bright blocks. The result is the same as two separate passes, bit for bit.
//  3. peak P = the brightest level reached by at least `peak_pixels` pixels (found by bisection
//     on SIMD counts of the pixels >= a level: the level a histogram of them gives).
//  4. threshold T = max(floor, P - contrast_ratio * (P - b)): "just below the peak", at a fixed
//     fraction of the LED contrast so the blob edge sits at the same relative brightness at any
//     range (0.5: the half-maximum contour).
// No pixel at or above the floor, or fewer than `peak_pixels`: NoBrightPeak. More than
// `saturated_fraction` of the sample at >= 250: Saturated (a flash or a lens pointed at a lamp).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace irpos::vision {

struct ThresholdParams {
  int sample_step = 8;              // stride of the background sample, pixels (rows and columns)
  int min_contrast_dn = 40;         // an LED pixel is at least this far above the background, DN
  int peak_pixels = 6;              // pixels that must reach the peak level (noise is not a peak)
  double contrast_ratio = 0.5;      // threshold = peak - ratio * (peak - background), 0 < r < 1
  double saturated_fraction = 0.5;  // sample fraction >= 250 DN that makes a frame Saturated
};

enum class ThresholdStatus {
  Ok,            // threshold found
  NoBrightPeak,  // nothing bright enough to be an LED
  Saturated,     // the frame is mostly saturated
};

struct ThresholdResult {
  ThresholdStatus status = ThresholdStatus::NoBrightPeak;
  int threshold_dn = 255;  // pixels >= this are LED candidates (valid when Ok)
  int background_dn = 0;   // median background level
  int peak_dn = 0;         // the bright peak level P
  int bright_pixels = 0;   // pixels at or above the floor in the region
};

// A stretch [x0, x1) of row y (image coordinates) that holds a pixel at or above the floor.
struct BrightBlock {
  int y, x0, x1;
};

// `gray` must be CV_8UC1; `roi` is clipped to the image (an empty roi gives NoBrightPeak).
// With `bright_blocks`, the blocks of the dense pass are recorded (in row order) so that the blob
// stage need not scan the frame again.
ThresholdResult histogramThreshold(const cv::Mat& gray, const cv::Rect& roi,
                                   const ThresholdParams& params,
                                   std::vector<BrightBlock>* bright_blocks = nullptr);

// Why the parameters are unusable; empty if they are fine.
std::string validate(const ThresholdParams& params);

}  // namespace irpos::vision
