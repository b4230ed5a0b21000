// The checks that make a view set usable, cv::calibrateCamera, and the per-view errors.
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "irpos/calib/calibration.hpp"

namespace irpos::calib {
namespace {

constexpr int kCoverageGrid = 10;  // the image is split into 10 x 10 cells for coverage
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string percent(double fraction) {
  std::ostringstream s;
  s.precision(fraction < 0.1 ? 2 : 3);
  s << 100.0 * fraction << " %";
  return s.str();
}

// Fraction of the 10 x 10 image cells that the board (convex hull of its corners) covers at
// least half of in some view.
double coverage(const std::vector<View>& views, cv::Size size) {
  cv::Mat covered(size, CV_8UC1, cv::Scalar(0));
  for (const auto& v : views) {
    std::vector<cv::Point> hull;
    std::vector<cv::Point> pts;
    for (const auto& p : v.corners) pts.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::convexHull(pts, hull);
    cv::fillConvexPoly(covered, hull, cv::Scalar(255));
  }
  int cells = 0;
  for (int gy = 0; gy < kCoverageGrid; ++gy) {
    for (int gx = 0; gx < kCoverageGrid; ++gx) {
      const cv::Rect cell(gx * size.width / kCoverageGrid, gy * size.height / kCoverageGrid,
                          size.width / kCoverageGrid, size.height / kCoverageGrid);
      // A cell counts when the boards reached at least half of it.
      if (cv::countNonZero(covered(cell)) * 2 >= cell.area()) ++cells;
    }
  }
  return static_cast<double>(cells) / (kCoverageGrid * kCoverageGrid);
}

double boardFraction(const View& v, cv::Size size) {
  std::vector<cv::Point2f> hull;
  cv::convexHull(v.corners, hull);
  return cv::contourArea(hull) / static_cast<double>(size.area());
}

}  // namespace

CalibrationResult calibrate(const std::vector<View>& views, cv::Size image_size,
                            const BoardSpec& board, const CalibrationOptions& options) {
  const auto n = static_cast<int>(views.size());
  if (n < options.min_views) {
    throw CalibrationRejected("only " + std::to_string(n) + " view(s) with the board, at least " +
                              std::to_string(options.min_views) +
                              " are needed (--min-views): take more, with the board in every "
                              "part of the image and tilted");
  }
  if (image_size.empty()) throw CalibrationRejected("no image size: no image was readable");
  const auto expected = static_cast<std::size_t>(board.cols * board.rows);
  for (const auto& v : views) {
    if (v.corners.size() != expected) {
      throw std::invalid_argument(v.name + ": " + std::to_string(v.corners.size()) +
                                  " corners, the board has " + std::to_string(expected));
    }
  }
  CalibrationResult r;
  for (const auto& v : views) {
    r.max_board_fraction = std::max(r.max_board_fraction, boardFraction(v, image_size));
  }
  if (r.max_board_fraction < options.min_board_fraction) {
    throw CalibrationRejected("the board covers at most " + percent(r.max_board_fraction) +
                              " of the image in every view (at least " +
                              percent(options.min_board_fraction) +
                              " in one view needed): bring it closer to the camera");
  }
  r.coverage = coverage(views, image_size);
  if (r.coverage < options.min_coverage) {
    throw CalibrationRejected("the views reach only " + percent(r.coverage) +
                              " of the image (at least " + percent(options.min_coverage) +
                              " needed, --min-coverage): move the board into the corners and "
                              "along the edges, where the lens distorts most");
  }

  const std::vector<cv::Point3f> object = board.objectPoints();
  std::vector<std::vector<cv::Point3f>> object_points(views.size(), object);
  std::vector<std::vector<cv::Point2f>> image_points;
  for (const auto& v : views) image_points.push_back(v.corners);
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = options.fix_k3 ? cv::CALIB_FIX_K3 : 0;
  r.rms_px =
      cv::calibrateCamera(object_points, image_points, image_size, k, d, rvecs, tvecs, flags);

  // Board normals in the camera frame: if they all point the same way, the focal length and
  // the distance trade off against each other and the solution means nothing.
  std::vector<cv::Vec3d> normals;
  for (const auto& rv : rvecs) {
    cv::Matx33d rot;
    cv::Rodrigues(rv, rot);
    normals.emplace_back(rot(0, 2), rot(1, 2), rot(2, 2));
  }
  for (std::size_t i = 0; i < normals.size(); ++i) {
    for (std::size_t j = i + 1; j < normals.size(); ++j) {
      const double c = std::clamp(normals[i].dot(normals[j]), -1.0, 1.0);
      r.tilt_spread_deg = std::max(r.tilt_spread_deg, std::acos(c) * kRadToDeg);
    }
  }
  if (r.tilt_spread_deg < options.min_tilt_spread_deg) {
    std::ostringstream s;
    s.precision(3);
    s << "the views show the board in nearly the same orientation (board normals within "
      << r.tilt_spread_deg << " deg of each other, at least " << options.min_tilt_spread_deg
      << " deg needed, --min-tilt-deg): tilt the board by 20-40 deg to the left, right, up and "
         "down";
    throw CalibrationRejected(s.str());
  }

  for (std::size_t i = 0; i < views.size(); ++i) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object, rvecs[i], tvecs[i], k, d, projected);
    double sq = 0;
    for (std::size_t p = 0; p < projected.size(); ++p) {
      const cv::Point2f e = projected[p] - views[i].corners[p];
      sq += static_cast<double>(e.dot(e));
    }
    r.view_rms_px.push_back(std::sqrt(sq / static_cast<double>(projected.size())));
  }

  vision::CameraModel& cam = r.camera;
  cam.width_px = image_size.width;
  cam.height_px = image_size.height;
  cam.fx_px = k.at<double>(0, 0);
  cam.fy_px = k.at<double>(1, 1);
  cam.cx_px = k.at<double>(0, 2);
  cam.cy_px = k.at<double>(1, 2);
  cam.distortion.assign(d.begin<double>(), d.end<double>());
  if (const auto why = vision::validate(cam)) {
    throw CalibrationRejected("the solution is not a usable camera (" + *why +
                              "): take more views, tilted and reaching the image corners");
  }
  return r;
}

}  // namespace irpos::calib
