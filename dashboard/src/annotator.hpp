// Draws what the pipeline saw onto a frame for the MJPEG stream: every blob (circle), the chosen
// triplet labelled R/F/L (A, B, C), and a text line with status, threshold, background, fps.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "irpos/vision/blobs.hpp"
#include "irpos/vision/fix.hpp"

namespace irpos::dashboard {

// The fix fields the drawing needs (copied with the frame, so the Fix is not kept).
struct Annotation {
  vision::FixStatus status = vision::FixStatus::NoLeds;  // the fix's status
  std::array<cv::Point2d, 3> image_points_px{};          // A, B, C (right, front, left), pixels
  int threshold_dn = 0;                                  // binarisation threshold used, DN
  int background_dn = 0;                                 // background level, DN
  std::uint64_t seq = 0;                                 // frame sequence number
  double fps = 0;                                        // processed frames per second
};

Annotation toAnnotation(const vision::Fix& fix, double fps);

// True when the fix's image points are a chosen triplet (a triple was selected).
bool hasTriplet(vision::FixStatus status);

// `image` (8-bit mono or BGR) -> `out` (BGR, same size) with the overlay. `out` is reused
// when it already has the size and type.
void annotate(const cv::Mat& image, const std::vector<vision::Blob>& blobs, const Annotation& info,
              cv::Mat& out);

}  // namespace irpos::dashboard
