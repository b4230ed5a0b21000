#include "irpos/vision/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>
#include <sstream>
#include <stdexcept>

#include "irpos/common/excerpt.hpp"
#include "irpos/common/input_file.hpp"
#include "irpos/common/storage_scan.hpp"

namespace irpos::vision {

CameraModel CameraModel::reference() {
  CameraModel c;
  c.width_px = 752;
  c.height_px = 480;
  c.fx_px = 345.0;
  c.fy_px = 345.0;
  c.cx_px = 375.5;
  c.cy_px = 239.5;
  c.distortion = {-0.28, 0.08, 0.0, 0.0, 0.0};
  return c;
}

std::optional<std::string> validate(const CameraModel& c) {
  std::ostringstream why;
  if (c.width_px <= 0 || c.height_px <= 0) {
    why << "image size " << c.width_px << "x" << c.height_px << " is not positive";
  } else if (!(std::isfinite(c.fx_px) && std::isfinite(c.fy_px) && c.fx_px > 0 && c.fy_px > 0)) {
    why << "focal length (" << c.fx_px << ", " << c.fy_px << ") must be finite and positive";
  } else if (!(std::isfinite(c.cx_px) && std::isfinite(c.cy_px)) || c.cx_px < 0 || c.cy_px < 0 ||
             c.cx_px > c.width_px || c.cy_px > c.height_px) {
    why << "principal point (" << c.cx_px << ", " << c.cy_px << ") is outside the " << c.width_px
        << "x" << c.height_px << " image";
  } else if (const auto n = c.distortion.size(); n != 0 && n != 4 && n != 5 && n != 8) {
    why << "distortion has " << n << " coefficients; 0, 4, 5 or 8 are supported";
  } else {
    for (const double d : c.distortion) {
      if (!std::isfinite(d)) {
        why << "distortion coefficient " << d << " is not finite";
        break;
      }
    }
  }
  const std::string s = why.str();
  if (s.empty()) return std::nullopt;
  return s;
}

std::optional<cv::Point2d> project(const CameraModel& c, const Eigen::Vector3d& p) {
  if (!(p.z() > 1e-3)) return std::nullopt;
  const double x = p.x() / p.z();
  const double y = p.y() / p.z();
  // OpenCV's rational model: radial (k1..k6) and tangential (p1, p2).
  const auto k = [&](std::size_t i) { return i < c.distortion.size() ? c.distortion[i] : 0.0; };
  const double r2 = x * x + y * y;
  const double radial =
      (1 + r2 * (k(0) + r2 * (k(1) + r2 * k(4)))) / (1 + r2 * (k(5) + r2 * (k(6) + r2 * k(7))));
  const double xd = x * radial + 2 * k(2) * x * y + k(3) * (r2 + 2 * x * x);
  const double yd = y * radial + k(2) * (r2 + 2 * y * y) + 2 * k(3) * x * y;
  return cv::Point2d(c.fx_px * xd + c.cx_px, c.fy_px * yd + c.cy_px);
}

namespace {

// OpenCV's distortion of a normalised point (x, y) and its Jacobian d(xd, yd) / d(x, y).
struct Distorted {
  Eigen::Vector2d xy;
  Eigen::Matrix2d jacobian;
};

Distorted distortWithJacobian(const CameraModel& c, double x, double y) {
  const auto k = [&](std::size_t i) { return i < c.distortion.size() ? c.distortion[i] : 0.0; };
  const double k1 = k(0), k2 = k(1), p1 = k(2), p2 = k(3), k3 = k(4), k4 = k(5), k5 = k(6),
               k6 = k(7);
  const double r2 = x * x + y * y;
  const double num = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double den = 1 + r2 * (k4 + r2 * (k5 + r2 * k6));
  const double radial = num / den;
  // d radial / d r2, quotient rule.
  const double d_num = k1 + r2 * (2 * k2 + 3 * r2 * k3);
  const double d_den = k4 + r2 * (2 * k5 + 3 * r2 * k6);
  const double d_radial = (d_num * den - num * d_den) / (den * den);
  Distorted d;
  d.xy = {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
          y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
  // d r2 / dx = 2x, d r2 / dy = 2y.
  d.jacobian << radial + 2 * x * x * d_radial + 2 * p1 * y + 6 * p2 * x,
      2 * x * y * d_radial + 2 * p1 * x + 2 * p2 * y,
      2 * x * y * d_radial + 2 * p1 * x + 2 * p2 * y,
      radial + 2 * y * y * d_radial + 6 * p1 * y + 2 * p2 * x;
  return d;
}

// Newton steps before giving up: at most 6 are needed over the reference camera's image.
constexpr int kUndistortMaxSteps = 12;
// A step this small (normalised units, ~3e-10 px) leaves an error of its square: converged.
constexpr double kUndistortStepDone = 1e-12;

}  // namespace

UndistortedPoint undistortPoint(const CameraModel& c, const cv::Point2d& px) {
  const Eigen::Vector2d target((px.x - c.cx_px) / c.fx_px, (px.y - c.cy_px) / c.fy_px);
  const Eigen::Matrix2d d_target_d_px = Eigen::Vector2d(1.0 / c.fx_px, 1.0 / c.fy_px).asDiagonal();
  UndistortedPoint u;
  Eigen::Vector2d xy = target;  // the distortion is a small correction: start where it is none
  for (int i = 0; i < kUndistortMaxSteps && xy.allFinite(); ++i) {
    const Distorted d = distortWithJacobian(c, xy.x(), xy.y());
    const double det = d.jacobian.determinant();
    if (!(std::abs(det) > 1e-12)) break;  // the distortion folds over: no local inverse
    const Eigen::Vector2d step = d.jacobian.inverse() * (d.xy - target);
    xy -= step;
    if (step.norm() < kUndistortStepDone) {
      u.converged = xy.allFinite();
      break;
    }
  }
  if (!u.converged) {
    // OpenCV's answer, as before issue #15, so that such a calibration behaves as it always did.
    cv::Matx12d in(px.x, px.y);
    cv::Matx12d out;
    cv::Mat in_mat(1, 1, CV_64FC2, in.val), out_mat(1, 1, CV_64FC2, out.val);
    cv::undistortPoints(in_mat, out_mat, c.cameraMatrix(), c.distortion, cv::noArray(),
                        cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0));
    xy = {out.val[0], out.val[1]};
  }
  u.normalized = xy;
  // d(normalised)/d(pixel) = (d distorted / d normalised)^-1 d(distorted) / d(pixel).
  u.d_normalized_d_px = distortWithJacobian(c, xy.x(), xy.y()).jacobian.inverse() * d_target_d_px;
  return u;
}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& field, const std::string& what) {
  throw CalibrationError("calibration '" + path + "': field '" + field + "' " + what);
}

// Values a calibration matrix may have at most (the largest is ROS's 3x4 projection matrix).
constexpr long long kMaxMatrixValues = 64;

// A matrix stored either as an opencv-matrix (OpenCV FileStorage) or as ROS's {rows, cols, data}.
cv::Mat readMatrix(const cv::FileNode& node, const std::string& path, const std::string& field) {
  if (node.empty() || node.isNone()) fail(path, field, "is missing");
  cv::Mat m;
  try {
    if (!node["dt"].empty()) {
      // OpenCV allocates rows x cols before it reads the data: bound them first.
      const long long rows = static_cast<int>(node["rows"]);
      const long long cols = static_cast<int>(node["cols"]);
      if (rows <= 0 || cols <= 0 || rows * cols > kMaxMatrixValues) {
        fail(path, field,
             "has rows=" + std::to_string(rows) + ", cols=" + std::to_string(cols) +
                 "; a calibration matrix has 1.." + std::to_string(kMaxMatrixValues) + " values");
      }
      node >> m;
    } else if (node.isMap()) {
      const int rows = static_cast<int>(node["rows"]);
      const int cols = static_cast<int>(node["cols"]);
      std::vector<double> data;
      node["data"] >> data;
      if (rows <= 0 || cols <= 0 ||
          data.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
        fail(path, field,
             "has rows=" + std::to_string(rows) + ", cols=" + std::to_string(cols) + " but " +
                 std::to_string(data.size()) + " data values");
      }
      m = cv::Mat(rows, cols, CV_64F, data.data()).clone();
    } else if (node.isSeq()) {
      std::vector<double> data;
      node >> data;
      m = cv::Mat(data, true).reshape(1, 1);
    }
  } catch (const cv::Exception& e) {
    fail(path, field, std::string("cannot be read: ") + e.what());
  }
  if (m.empty()) fail(path, field, "is not a matrix");
  m.convertTo(m, CV_64F);
  return m;
}

int readPositiveInt(const cv::FileNode& node, const std::string& path, const std::string& field) {
  if (node.empty() || node.isNone()) fail(path, field, "is missing");
  if (!node.isInt()) fail(path, field, "is not an integer");
  const int v = static_cast<int>(node);
  if (v <= 0) fail(path, field, "must be positive, got " + std::to_string(v));
  return v;
}

}  // namespace

CameraModel loadCameraModel(const std::string& path) {
  std::string text;
  try {
    text = common::readInputFile(path, common::kMaxCalibrationBytes);
  } catch (const common::InputFileError& e) {
    throw CalibrationError("calibration '" + path + "': " + e.reason());
  }
  return parseCameraModel(std::move(text), path);
}

CameraModel parseCameraModel(std::string text, const std::string& path) {
  // OpenCV's parsers recurse per nesting level and truncate big integers: refuse such text first.
  if (const auto why = common::storageTextProblem(text)) {
    throw CalibrationError("calibration '" + path + "': " + *why);
  }
  // ROS camera_info files are plain YAML; OpenCV's parser wants its "%YAML:1.0" directive.
  const bool xml = text.starts_with("<?xml") || text.starts_with("<opencv_storage");
  const bool json = !text.empty() && text.front() == '{' && text.find("\"") != std::string::npos;
  if (!xml && !json && !text.starts_with("%YAML")) text = "%YAML:1.0\n" + text;
  cv::FileStorage fs;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY)) {
      throw CalibrationError("calibration '" + path + "': cannot parse the file");
    }
    // The fields are looked up by name, which OpenCV asserts (throws) on a top level that is a
    // sequence or a scalar ("- a", found by fuzz_calibration).
    if (!fs.root().isMap()) {
      throw CalibrationError("calibration '" + path +
                             "': the top level is not a mapping of fields (image_width, "
                             "image_height, camera_matrix, distortion_coefficients)");
    }
    // FileStorage::operator[] searches every document of a YAML stream in turn, and asserts on
    // the first that is not a mapping (a field missing from the first one, then "...", "---" and
    // a sequence: found by fuzz_calibration). The pre-scan now refuses text after "..."; this
    // stays for a second document OpenCV may find otherwise. One calibration is one document.
    if (!fs.root(1).empty()) {
      throw CalibrationError("calibration '" + path +
                             "': holds more than one YAML document ('---'); give one calibration");
    }
  } catch (const cv::Exception& e) {
    throw CalibrationError("calibration '" + path + "': cannot parse: " + e.err);
  } catch (const std::length_error& e) {
    // OpenCV's YAML parser sizes a string from a key with no name (": 752" inside a mapping) and
    // std::string refuses the size: not a cv::Exception (found by fuzz_calibration).
    throw CalibrationError("calibration '" + path +
                           "': cannot parse: OpenCV's parser failed inside (" + e.what() +
                           "), e.g. on a key with no name");
  }
  const cv::FileNode top = fs.root();
  CameraModel c;
  c.width_px = readPositiveInt(top["image_width"], path, "image_width");
  c.height_px = readPositiveInt(top["image_height"], path, "image_height");

  const cv::Mat k = readMatrix(top["camera_matrix"], path, "camera_matrix");
  if (k.rows != 3 || k.cols != 3) fail(path, "camera_matrix", "must be 3x3");
  if (!cv::checkRange(k)) fail(path, "camera_matrix", "has a value that is not finite");
  // The pinhole model here has no skew: [fx 0 cx; 0 fy cy; 0 0 1].
  if (k.at<double>(0, 1) != 0 || k.at<double>(1, 0) != 0 || k.at<double>(2, 0) != 0 ||
      k.at<double>(2, 1) != 0 || k.at<double>(2, 2) != 1) {
    fail(path, "camera_matrix", "must have the form [fx 0 cx; 0 fy cy; 0 0 1]");
  }
  if (!(k.at<double>(0, 0) > 0 && k.at<double>(1, 1) > 0)) {
    fail(path, "camera_matrix", "must have positive focal lengths fx, fy");
  }
  c.fx_px = k.at<double>(0, 0);
  c.fy_px = k.at<double>(1, 1);
  c.cx_px = k.at<double>(0, 2);
  c.cy_px = k.at<double>(1, 2);

  const cv::FileNode model = top["distortion_model"];
  if (!model.empty() && model.isString()) {
    const std::string name = static_cast<std::string>(model);
    if (name != "plumb_bob" && name != "rational_polynomial") {
      fail(path, "distortion_model",
           common::quoteValue(name) + " is not supported (plumb_bob, rational_polynomial)");
    }
  }
  const cv::Mat d = readMatrix(top["distortion_coefficients"], path, "distortion_coefficients");
  if (d.rows != 1 && d.cols != 1) fail(path, "distortion_coefficients", "must be a vector");
  if (!cv::checkRange(d)) fail(path, "distortion_coefficients", "has a value that is not finite");
  c.distortion.assign(d.begin<double>(), d.end<double>());
  // Trailing zero coefficients beyond k3 change nothing; drop them so 14-value ROS files load.
  while (c.distortion.size() > 5 && c.distortion.back() == 0.0) c.distortion.pop_back();
  if (c.distortion.size() > 5 && c.distortion.size() < 8) c.distortion.resize(8, 0.0);

  if (const auto why = validate(c)) throw CalibrationError("calibration '" + path + "': " + *why);
  return c;
}

void saveCameraModel(const CameraModel& c, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw CalibrationError("calibration '" + path + "': cannot write the file");
  fs << "image_width" << c.width_px << "image_height" << c.height_px;
  fs << "camera_matrix" << cv::Mat(c.cameraMatrix());
  fs << "distortion_coefficients" << cv::Mat(c.distortion, true).reshape(1, 1);
}

}  // namespace irpos::vision
