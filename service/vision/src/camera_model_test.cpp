#include "irpos/vision/camera_model.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>

namespace irpos::vision {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("irpos_cam_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string loadError(const std::string& path) {
  try {
    loadCameraModel(path);
  } catch (const CalibrationError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraModel, ReferenceIsThePapersCamera) {
  const CameraModel c = CameraModel::reference();
  EXPECT_FALSE(validate(c));
  // 94.9 deg horizontal angle of view without distortion: 2 atan(376 / 345).
  EXPECT_NEAR(2 * std::atan(376.0 / c.fx_px) * 180 / M_PI, 94.9, 0.2);
}

TEST(CameraModel, ProjectMatchesOpenCv) {
  const CameraModel c = CameraModel::reference();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.5, -0.3, 1.0),
                                   Eigen::Vector3d(-1.0, 0.6, 1.0), Eigen::Vector3d(2, 1, 10)}) {
    std::vector<cv::Point2d> cv_px;
    cv::projectPoints(std::vector<cv::Point3d>{{p.x(), p.y(), p.z()}}, cv::Vec3d(0, 0, 0),
                      cv::Vec3d(0, 0, 0), c.cameraMatrix(), c.distortion, cv_px);
    const auto px = project(c, p);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x, cv_px[0].x, 1e-9);
    EXPECT_NEAR(px->y, cv_px[0].y, 1e-9);
  }
  EXPECT_FALSE(project(c, Eigen::Vector3d(0, 0, -1)));
  EXPECT_FALSE(project(c, Eigen::Vector3d(0, 0, 0)));
}

// The cameras undistortPoint is checked on: the reference camera (k1 = -0.28: strong barrel
// distortion), the simulator's second camera (tangential terms) and a rational 8-coefficient model.
std::vector<CameraModel> undistortCameras() {
  CameraModel second = CameraModel::reference();
  second.fx_px = second.fy_px = 520.0;
  second.distortion = {-0.12, 0.03, 0.0008, -0.0005, 0.0};
  CameraModel rational = CameraModel::reference();
  rational.fy_px = 350.0;
  rational.cx_px = 380.2;
  rational.cy_px = 236.9;
  rational.distortion = {-0.25, 0.06, 0.0006, -0.0004, 0.002, 0.03, 0.004, 0.001};
  return {CameraModel::reference(), second, rational};
}

// Every 4th pixel of the image and its four corner pixels (where the distortion bends most).
std::vector<cv::Point2d> imageGrid(const CameraModel& c) {
  std::vector<cv::Point2d> px;
  for (int y = 0; y < c.height_px; y += 4) {
    for (int x = 0; x < c.width_px; x += 4) px.emplace_back(x, y);
  }
  const double w = c.width_px - 1, h = c.height_px - 1;
  for (const auto& p : {cv::Point2d(0, 0), cv::Point2d(w, 0), cv::Point2d(0, h), cv::Point2d(w, h)})
    px.push_back(p);
  return px;
}

std::vector<cv::Point2d> openCvUndistort(const CameraModel& c, const std::vector<cv::Point2d>& px,
                                         int iterations) {
  std::vector<cv::Point2d> out;
  cv::undistortPoints(px, out, c.cameraMatrix(), c.distortion, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, iterations, 0));
  return out;
}

TEST(CameraModel, UndistortPointAgreesWithConvergedOpenCvOverTheImage) {
  for (const CameraModel& c : undistortCameras()) {
    const auto px = imageGrid(c);
    const auto want = openCvUndistort(c, px, 2000);
    // OpenCV's fixed-point iteration has converged by then (it changes nothing in 2000 more).
    const auto longer = openCvUndistort(c, px, 4000);
    double worst = 0;
    for (std::size_t i = 0; i < px.size(); ++i) {
      ASSERT_LT(cv::norm(want[i] - longer[i]), 1e-12) << px[i];
      const UndistortedPoint u = undistortPoint(c, px[i]);
      ASSERT_TRUE(u.converged) << "fx " << c.fx_px << " at " << px[i];
      const double err = (u.normalized - Eigen::Vector2d(want[i].x, want[i].y)).norm();
      worst = std::max(worst, err);
      ASSERT_LT(err, 1e-9) << "fx " << c.fx_px << " at " << px[i];
      // And it inverts project() to far below a pixel.
      const auto back = project(c, Eigen::Vector3d(u.normalized.x(), u.normalized.y(), 1.0));
      ASSERT_TRUE(back);
      ASSERT_LT(cv::norm(*back - px[i]), 1e-8) << px[i];
    }
    EXPECT_LT(worst, 1e-9);
  }
}

TEST(CameraModel, TwentyOpenCvIterationsAreNotEnoughInTheCorners) {
  // Why the pipeline no longer uses cv::undistortPoints with 20 iterations: 2e-3 (0.8 px) off at
  // the reference camera's corner pixel.
  const CameraModel c = CameraModel::reference();
  const std::vector<cv::Point2d> corner{{0, 0}};
  EXPECT_GT(cv::norm(openCvUndistort(c, corner, 20)[0] - openCvUndistort(c, corner, 2000)[0]),
            1e-3);
}

TEST(CameraModel, UndistortJacobianIsTheDerivative) {
  constexpr double kStepPx = 1e-3;
  for (const CameraModel& c : undistortCameras()) {
    for (const cv::Point2d& p : {cv::Point2d(375.5, 239.5), cv::Point2d(10, 20),
                                 cv::Point2d(700, 450), cv::Point2d(0, 479), cv::Point2d(751, 0)}) {
      const Eigen::Matrix2d j = undistortPoint(c, p).d_normalized_d_px;
      for (int axis = 0; axis < 2; ++axis) {
        const cv::Point2d d = axis == 0 ? cv::Point2d(kStepPx, 0) : cv::Point2d(0, kStepPx);
        const Eigen::Vector2d numeric =
            (undistortPoint(c, p + d).normalized - undistortPoint(c, p - d).normalized) /
            (2 * kStepPx);
        EXPECT_LT((j.col(axis) - numeric).norm(), 1e-7 * j.norm()) << p << " axis " << axis;
      }
    }
  }
}

TEST(CameraModel, OpenCvFileRoundTrip) {
  const auto path = (std::filesystem::temp_directory_path() / "irpos_cam_roundtrip.yaml").string();
  CameraModel c = CameraModel::reference();
  c.fx_px = 346.25;
  saveCameraModel(c, path);
  const CameraModel back = loadCameraModel(path);
  EXPECT_EQ(back.width_px, 752);
  EXPECT_EQ(back.height_px, 480);
  EXPECT_DOUBLE_EQ(back.fx_px, 346.25);
  EXPECT_DOUBLE_EQ(back.cy_px, 239.5);
  EXPECT_EQ(back.distortion, c.distortion);
}

TEST(CameraModel, RosCameraInfoYaml) {
  const auto path = writeTemp("ros.yaml", R"(image_width: 752
image_height: 480
camera_name: irpos_ir
camera_matrix:
  rows: 3
  cols: 3
  data: [345.0, 0.0, 375.5, 0.0, 346.0, 239.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.28, 0.08, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [345.0, 0.0, 375.5, 0.0, 0.0, 346.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
)");
  const CameraModel c = loadCameraModel(path);
  EXPECT_DOUBLE_EQ(c.fy_px, 346.0);
  EXPECT_DOUBLE_EQ(c.cx_px, 375.5);
  ASSERT_EQ(c.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(c.distortion[0], -0.28);
}

TEST(CameraModel, ErrorsNameTheFileAndField) {
  EXPECT_NE(loadError("/nonexistent/cal.yaml").find("/nonexistent/cal.yaml"), std::string::npos);

  const auto no_matrix =
      writeTemp("nomatrix.yaml", "%YAML:1.0\nimage_width: 752\nimage_height: 480\n");
  EXPECT_NE(loadError(no_matrix).find("'camera_matrix' is missing"), std::string::npos);

  const auto no_width = writeTemp("nowidth.yaml", "image_height: 480\n");
  EXPECT_NE(loadError(no_width).find("'image_width'"), std::string::npos);

  const auto bad_rows = writeTemp("badrows.yaml", R"(image_width: 752
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [1, 2, 3]}
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
)");
  EXPECT_NE(loadError(bad_rows).find("'camera_matrix' has rows=3, cols=3 but 3"),
            std::string::npos);

  const auto nan_focal = writeTemp("nan.yaml", R"(image_width: 752
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [.nan, 0, 375.5, 0, 345, 239.5, 0, 0, 1]}
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
)");
  EXPECT_NE(loadError(nan_focal).find("'camera_matrix' has a value that is not finite"),
            std::string::npos);

  const auto skew = writeTemp("skew.yaml", R"(image_width: 752
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [345, 2, 375.5, 0, 345, 239.5, 0, 0, 1]}
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
)");
  EXPECT_NE(loadError(skew).find("'camera_matrix' must have the form"), std::string::npos);

  const auto garbage = writeTemp("garbage.yaml", "{{{ this is not yaml");
  EXPECT_NE(loadError(garbage).find("garbage.yaml"), std::string::npos);

  const auto model = writeTemp("fisheye.yaml", R"(image_width: 752
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [345, 0, 375.5, 0, 345, 239.5, 0, 0, 1]}
distortion_model: equidistant
distortion_coefficients: {rows: 1, cols: 4, data: [0, 0, 0, 0]}
)");
  EXPECT_NE(loadError(model).find("'distortion_model'"), std::string::npos);
}

// rows * cols must not overflow int: 4 x 1073741825 wrapped to 4, matched the 4 values and made a
// 4 x 1073741825 matrix over them (a read of 32 GB). Found by tests/fuzz/fuzz_calibration.
TEST(CameraModel, RosMatrixSizeOverflowIsAnError) {
  const auto huge = writeTemp("huge.yaml", R"(image_width: 752
image_height: 480
camera_matrix: {rows: 4, cols: 1073741825, data: [1, 2, 3, 4]}
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
)");
  EXPECT_NE(loadError(huge).find("'camera_matrix' has rows=4, cols=1073741825 but 4 data values"),
            std::string::npos);
}

// Hostile files: before OpenCV parses them (it recursed until SIGSEGV, read /dev/zero until
// memory ran out, truncated 2^40 to 0) they are refused with a message naming what is wrong.
TEST(CameraModel, DeepNestingInEveryFormIsRefusedNotACrash) {
  const std::size_t n = 50000;
  std::string xml = "<?xml version=\"1.0\"?>\n<opencv_storage>";
  for (std::size_t i = 0; i < n; ++i) xml += "<a>";
  const std::string forms[] = {
      "%YAML:1.0\nimage_width: " + std::string(n, '[') + std::string(n, ']') + "\n",
      "image_width: 752\ncamera_matrix: " + std::string(n, '{'),  // ROS form: plain YAML
      "{\"image_width\": " + std::string(n, '[') + std::string(n, ']') + "}", xml};
  for (const std::string& text : forms) {
    const auto path = writeTemp("deep.yaml", text);
    const std::string e = loadError(path);
    EXPECT_NE(e.find("calibration '" + path + "': nests too deep for OpenCV's parser"),
              std::string::npos)
        << e;
  }
}

// OpenCV's fs["image_width"] asserts (an uncaught cv::Exception) when the top level is no
// mapping: "-Ua." from fuzz_calibration (tests/fuzz/corpus/.../regress-top-level-sequence.yaml).
TEST(CameraModel, TopLevelThatIsNoMappingIsAnError) {
  for (const char* text : {"-Ua.", "- image_width: 752\n", "%YAML:1.0\n- 1\n- 2\n", "[1, 2]"}) {
    const auto path = writeTemp("sequence.yaml", text);
    EXPECT_EQ(loadError(path), "calibration '" + path +
                                   "': the top level is not a mapping of fields (image_width, "
                                   "image_height, camera_matrix, distortion_coefficients)")
        << text;
  }
}

// OpenCV 4.6's XML parser reads a null pointer (SIGSEGV) on "<?xml version=" followed by a NUL
// byte (fuzz_calibration; tests/fuzz/corpus/.../regress-xml-nul-in-declaration.xml): the file is
// refused, naming where the NUL is, before OpenCV sees it.
TEST(CameraModel, NulByteInTheXmlDeclarationIsRefusedNotACrash) {
  for (const std::string& text : {std::string("<?xml version=\0", 15),
                                  std::string("<?xml version=\"1.0\"?>\n<a>\0</a>", 30)}) {
    const auto path = writeTemp("nul.xml", text);
    EXPECT_EQ(loadError(path), "calibration '" + path + "': has a NUL byte at offset " +
                                   std::to_string(text.find('\0')) + ": not a text file");
  }
}

// OpenCV's XML parser read through a null pointer on a file ending right after an attribute's
// '=' (found by fuzz_calibration in CI, 2026-12-25; corpus regress-xml-ends-after-equals.xml).
TEST(CameraModel, XmlCutOffAfterAnAttributesEqualsIsRefusedNotACrash) {
  const auto path = writeTemp("cut.xml", "<?xml version=\n");
  EXPECT_EQ(loadError(path), "calibration '" + path +
                                 "': is XML (it opens with '<') but does not end with '>': cut "
                                 "off inside a tag?");
}

// OpenCV's YAML parser throws std::length_error (not a cv::Exception) on a key with no name
// inside a mapping (found by fuzz_calibration, 2026-12-24): uncaught, it ended the process.
TEST(CameraModel, KeyWithNoNameIsAnErrorNotACrash) {
  const auto path = writeTemp("empty_key.yaml", "a:\n   b: 1\n   : 752\n");
  EXPECT_EQ(loadError(path), "calibration '" + path +
                                 "': cannot parse: OpenCV's parser failed inside "
                                 "(basic_string::_M_create), e.g. on a key with no name");
}

// OpenCV searches every document of a YAML stream for a field and asserts (an uncaught
// cv::Exception: the process ends) on one that is not a mapping (found by fuzz_calibration). A
// calibration is one document: text after the end marker is refused by the pre-scan (OpenCV's
// parser can also hang there), a second document OpenCV finds some other way after the parse.
TEST(CameraModel, SecondYamlDocumentIsAnErrorNotACrash) {
  const auto sequence =
      writeTemp("two_docs.yaml", "%YAML:1.0\n---\nimage_height: 480\n...\n---\n- a\n");
  EXPECT_EQ(loadError(sequence), "calibration '" + sequence +
                                     "': line 5 follows the end of the YAML document ('...' on "
                                     "line 4): a calibration is one document");
  // What the service writes, then a second document.
  const auto two = writeTemp("valid_then_more.yaml", "");
  saveCameraModel(CameraModel::reference(), two);
  EXPECT_NO_THROW(loadCameraModel(two));
  std::ofstream(two, std::ios::app) << "...\n---\nimage_width: 640\n";
  const std::string why = loadError(two);
  EXPECT_TRUE(why.find("follows the end of the YAML document") != std::string::npos) << why;
}

TEST(CameraModel, SpecialFilesAreNamed) {
  EXPECT_EQ(loadError("/dev/zero"),
            "calibration '/dev/zero': is a character device, not a regular file");
  const auto dir = std::filesystem::temp_directory_path();
  EXPECT_EQ(loadError(dir.string()), "calibration '" + dir.string() + "': is a folder, not a file");
  const auto big = writeTemp("big.yaml", std::string((1 << 20) + 1, ' '));
  EXPECT_EQ(loadError(big),
            "calibration '" + big + "': is 1.0 MiB, more than the limit of 1.0 MiB");
}

TEST(CameraModel, IntegersOpenCvWouldTruncateAreRefused) {
  // OpenCV reads 1099511627776 as 0 ("must be positive, got 0") and 4294967297 as 1.
  for (const char* width : {"1099511627776", "4294967297"}) {
    const auto path =
        writeTemp("wide.yaml", std::string("image_width: ") + width + "\nimage_height: 480\n");
    const std::string e = loadError(path);
    EXPECT_NE(e.find("line 1: the integer '" + std::string(width) + "' does not fit 32 bits"),
              std::string::npos)
        << e;
  }
}

TEST(CameraModel, HugeMatrixDimensionsAreRefusedBeforeAllocating) {
  const auto path = writeTemp("huge_matrix.yaml", R"(%YAML:1.0
image_width: 752
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 2000000000
   cols: 2000000000
   dt: d
   data: [ 1. ]
)");
  EXPECT_NE(loadError(path).find("'camera_matrix' has rows=2000000000, cols=2000000000; a "
                                 "calibration matrix has 1..64 values"),
            std::string::npos)
      << loadError(path);
}

TEST(CameraModel, ValidateRejectsNonsense) {
  CameraModel c = CameraModel::reference();
  c.cx_px = 2000;
  EXPECT_TRUE(validate(c));
  c = CameraModel::reference();
  c.distortion = {0.1, 0.2, 0.3};
  EXPECT_TRUE(validate(c));
  c = CameraModel::reference();
  c.width_px = 0;
  EXPECT_TRUE(validate(c));
}

}  // namespace
}  // namespace irpos::vision
