#include "irpos/baseline/paper_chain.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace irpos::baseline {

using vision::Fix;
using vision::FixStatus;

vision::Fix resectCircles(std::vector<Circle>& circles, const vision::VisionConfig& cfg, Fix fix) {
  std::erase_if(circles, [&](const Circle& c) {
    return c.radius_px < cfg.triplet.min_radius_px || c.radius_px > cfg.triplet.max_radius_px;
  });
  if (circles.size() < 3) {
    fix.status = FixStatus::NoTriplet;
    return fix;
  }
  // The paper: sort by radius, for every window of three the max deviation from its mean radius,
  // the smallest wins.
  std::sort(circles.begin(), circles.end(),
            [](const Circle& a, const Circle& b) { return a.radius_px < b.radius_px; });
  std::size_t best = 0;
  double best_dev = 1e300;
  for (std::size_t i = 0; i + 2 < circles.size(); ++i) {
    const double mean =
        (circles[i].radius_px + circles[i + 1].radius_px + circles[i + 2].radius_px) / 3;
    double dev = 0;
    for (std::size_t k = i; k < i + 3; ++k)
      dev = std::max(dev, std::abs(circles[k].radius_px - mean));
    if (dev < best_dev) {
      best_dev = dev;
      best = i;
    }
  }
  std::array<Circle, 3> abc{circles[best], circles[best + 1], circles[best + 2]};
  std::sort(abc.begin(), abc.end(),
            [](const Circle& a, const Circle& b) { return a.centre_px.x < b.centre_px.x; });
  for (int i = 0; i < 3; ++i) fix.image_points_px[i] = abc[i].centre_px;

  std::vector<cv::Point2d> raw{abc[0].centre_px, abc[1].centre_px, abc[2].centre_px};
  std::vector<cv::Point2d> und;
  cv::undistortPoints(raw, und, cfg.camera.cameraMatrix(), cfg.camera.distortion);
  vision::Bearings bearings;
  for (int i = 0; i < 3; ++i) bearings[i] = vision::bearingFromNormalized({und[i].x, und[i].y});
  const auto leds = cfg.leds.imageOrder();
  const vision::NewtonResult nr = vision::resectNewton(vision::anglesFromBearings(bearings), leds,
                                                       cfg.newton.default_start_m, cfg.newton);
  fix.newton_iterations = nr.iterations;
  if (!nr.converged) {
    fix.status = FixStatus::NoSolution;
    return fix;
  }
  fix.position_m = cfg.world_from_tripod * nr.position_m;
  fix.range_m = nr.position_m.norm();
  fix.status = FixStatus::Ok;
  return fix;
}

PaperChain::PaperChain(vision::VisionConfig config) : config_(std::move(config)) {}

Fix PaperChain::process(const cv::Mat& gray, const vision::FrameInfo& info) {
  Fix fix;
  fix.sequence = info.sequence;
  fix.stamp_ns = info.stamp_ns;
  const int channels[] = {0};
  const int bins[] = {256};
  const float range[] = {0, 256};
  const float* ranges[] = {range};
  cv::calcHist(&gray, 1, channels, cv::noArray(), hist_, 1, bins, ranges);
  // The threshold rule of the paper, on the full histogram: just below the bright peak.
  const double total = static_cast<double>(gray.total());
  double below = 0;
  int background = 0;
  for (; background < 255; ++background) {
    below += static_cast<double>(hist_.at<float>(background));
    if (2 * below >= total) break;
  }
  const int floor_dn = background + config_.threshold.min_contrast_dn;
  int peak = 255;
  double reached = 0;
  for (; peak >= floor_dn; --peak) {
    reached += static_cast<double>(hist_.at<float>(peak));
    if (reached >= config_.threshold.peak_pixels) break;
  }
  if (peak < floor_dn) {
    fix.status = FixStatus::NoLeds;
    return fix;
  }
  const int t = std::max(
      floor_dn,
      static_cast<int>(peak - config_.threshold.contrast_ratio * (peak - background) + 0.5));
  fix.threshold_dn = t;
  fix.background_dn = background;
  cv::threshold(gray, binary_, t - 1, 255, cv::THRESH_BINARY);
  cv::findContours(binary_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<Circle> circles;
  circles.reserve(contours_.size());
  for (const auto& c : contours_) {
    cv::Point2f centre;
    float radius = 0;
    cv::minEnclosingCircle(c, centre, radius);
    circles.push_back({centre, static_cast<double>(radius)});
  }
  fix.blob_count = static_cast<int>(circles.size());
  return resectCircles(circles, config_, fix);
}

SimpleBlobChain::SimpleBlobChain(vision::VisionConfig config) : config_(std::move(config)) {
  cv::SimpleBlobDetector::Params p;
  p.filterByColor = true;
  p.blobColor = 255;
  p.minThreshold = 60;
  p.maxThreshold = 250;
  p.thresholdStep = 20;
  p.filterByArea = true;
  p.minArea = 2;
  p.maxArea = 6000;
  p.filterByCircularity = false;
  p.filterByConvexity = false;
  p.filterByInertia = false;
  p.minDistBetweenBlobs = 3;
  detector_ = cv::SimpleBlobDetector::create(p);
}

Fix SimpleBlobChain::process(const cv::Mat& gray, const vision::FrameInfo& info) {
  Fix fix;
  fix.sequence = info.sequence;
  fix.stamp_ns = info.stamp_ns;
  detector_->detect(gray, keypoints_);
  std::vector<Circle> circles;
  circles.reserve(keypoints_.size());
  for (const auto& k : keypoints_) circles.push_back({k.pt, static_cast<double>(k.size) / 2.0});
  fix.blob_count = static_cast<int>(circles.size());
  return resectCircles(circles, config_, fix);
}

}  // namespace irpos::baseline
