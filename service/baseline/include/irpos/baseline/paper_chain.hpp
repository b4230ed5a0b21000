// Baselines for the benchmarks and the accuracy comparison: the paper's processing chain as it
// describes it, built from stock OpenCV calls, and the same with cv::SimpleBlobDetector.
//   calcHist -> threshold -> findContours -> minEnclosingCircle -> radius triplet (sorted radii,
//   windows of three, smallest max deviation) -> order by x -> undistortPoints -> Newton.
// They give a position only (no orientation, covariance, tracking or plausibility). Not for use
// in the service: they exist to be measured against.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "irpos/vision/fix.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::baseline {

class PaperChain {
 public:
  explicit PaperChain(vision::VisionConfig config);
  vision::Fix process(const cv::Mat& gray, const vision::FrameInfo& info);

 private:
  vision::VisionConfig config_;
  cv::Mat hist_, binary_;
  std::vector<std::vector<cv::Point>> contours_;
};

class SimpleBlobChain {
 public:
  explicit SimpleBlobChain(vision::VisionConfig config);
  vision::Fix process(const cv::Mat& gray, const vision::FrameInfo& info);

 private:
  vision::VisionConfig config_;
  cv::Ptr<cv::SimpleBlobDetector> detector_;
  std::vector<cv::KeyPoint> keypoints_;
};

// The paper's triplet rule on (centre, radius) circles, then undistortion and Newton from the
// paper's start; shared by both chains.
struct Circle {
  cv::Point2d centre_px;  // circle centre, pixels
  double radius_px;       // circle radius, pixels
};
vision::Fix resectCircles(std::vector<Circle>& circles, const vision::VisionConfig& config,
                          vision::Fix fix);

}  // namespace irpos::baseline
