// Unusable input: the pipeline never crashes and says why; broken calibration files and replay
// frames are reported, naming the field or the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>

#include "irpos/replay/replay.hpp"
#include "irpos/testing/temp_dir.hpp"
#include "irpos/vision/pipeline.hpp"
#include "support.hpp"

namespace irpos::integration {
namespace {

using testing::copyFolder;
using testing::TempDir;

using vision::FixStatus;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    camera_ = vision::loadCameraModel(goldenDir() + "/calibration.yaml");
    reader_ = std::make_unique<replay::ReplayReader>(replay::ReplayReader::open(goldenDir()));
    const replay::ReplayFrame f = reader_->read(1);
    ASSERT_TRUE(f.ok()) << *f.error;
    golden_ = f.image;
  }
  // Status of `frame` through a pipeline that has just fixed a good frame; afterwards the same
  // pipeline still fixes the good frame (a bad frame breaks nothing).
  vision::Fix check(const cv::Mat& frame) {
    vision::VisionConfig config;
    config.camera = camera_;
    vision::Pipeline pipeline{config};
    EXPECT_EQ(pipeline.process(golden_, {0, 0}).status, FixStatus::Ok);
    const vision::Fix fix = pipeline.process(frame, {1, 16'666'667});
    EXPECT_NE(fix.status, FixStatus::Ok);
    EXPECT_FALSE(fix.detail.empty()) << "no reason given for " << vision::toString(fix.status);
    EXPECT_EQ(fix.sequence, 1U);
    const vision::Fix after = pipeline.process(golden_, {2, 33'333'333});
    EXPECT_EQ(after.status, FixStatus::Ok) << after.detail;
    return fix;
  }
  cv::Mat sized(int type, double value) const {
    return cv::Mat(camera_.height_px, camera_.width_px, type, cv::Scalar::all(value));
  }
  vision::CameraModel camera_;
  std::unique_ptr<replay::ReplayReader> reader_;
  cv::Mat golden_;
};

TEST_F(BadInput, WrongFramesGiveBadInput) {
  EXPECT_EQ(check(cv::Mat()).status, FixStatus::BadInput);
  EXPECT_EQ(check(cv::Mat(1, 1, CV_8UC1, cv::Scalar(0))).status, FixStatus::BadInput);
  EXPECT_EQ(check(sized(CV_16UC1, 1000)).status, FixStatus::BadInput);
  EXPECT_EQ(check(sized(CV_32FC1, 0.5)).status, FixStatus::BadInput);
  EXPECT_EQ(check(sized(CV_8UC2, 10)).status, FixStatus::BadInput);
  cv::Mat smaller = golden_(cv::Rect(0, 0, 640, 480)).clone();
  EXPECT_EQ(check(smaller).status, FixStatus::BadInput);
  cv::Mat transposed = golden_.t();
  EXPECT_EQ(check(transposed).status, FixStatus::BadInput);
  // The golden frame as 16 bit: the right content, the wrong type.
  cv::Mat wide;
  golden_.convertTo(wide, CV_16U, 256);
  EXPECT_EQ(check(wide).status, FixStatus::BadInput);
}

TEST_F(BadInput, UniformFrames) {
  EXPECT_EQ(check(sized(CV_8UC1, 255)).status, FixStatus::Saturated);
  EXPECT_EQ(check(sized(CV_8UC1, 0)).status, FixStatus::NoLeds);
}

TEST_F(BadInput, NoiseFrames) {
  cv::RNG rng(12345);  // cv::RNG is a fixed generator: the same frame everywhere
  cv::Mat uniform = sized(CV_8UC1, 0);
  rng.fill(uniform, cv::RNG::UNIFORM, 0, 256);
  const vision::Fix f = check(uniform);
  std::printf("uniform noise frame: %s (%.*s)\n", std::string(vision::toString(f.status)).c_str(),
              static_cast<int>(f.detail.size()), f.detail.data());
  EXPECT_NE(f.status, FixStatus::BadInput);  // the frame itself is fine
  // Sensor noise on a dark background, no LEDs: nothing bright.
  cv::Mat dark = sized(CV_8UC1, 0);
  rng.fill(dark, cv::RNG::NORMAL, 12, 2);
  EXPECT_EQ(check(dark).status, FixStatus::NoLeds);
}

// calibration.yaml of the golden folder with camera_matrix element `index` (row-major) = NaN.
std::string nanCalibration(int index) {
  std::string data;
  const char* values[] = {"345.", "0.", "375.5", "0.", "345.", "239.5", "0.", "0.", "1."};
  for (int i = 0; i < 9; ++i)
    data += std::string(i ? ", " : "") + (i == index ? ".Nan" : values[i]);
  return "%YAML:1.0\n---\nimage_width: 752\nimage_height: 480\n"
         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ " +
         data +
         " ]\n"
         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
         "   data: [ -0.28, 0.08, 0., 0., 0. ]\n";
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

// Expects loadCameraModel(path) to throw CalibrationError naming the file and `field`.
void expectCalibrationError(const std::string& path, const std::string& field) {
  try {
    const vision::CameraModel c = vision::loadCameraModel(path);
    ADD_FAILURE() << "no error for " << path << " (fx " << c.fx_px << ", cx " << c.cx_px << ")";
  } catch (const vision::CalibrationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field), std::string::npos)
        << "message does not name " << field << ": " << what;
    EXPECT_NE(what.find(path), std::string::npos) << "message does not name the file: " << what;
  }
}

TEST_F(BadInput, NanFocalLengthIsACalibrationErrorNamingTheField) {
  TempDir tmp;
  const std::string path = tmp / "calibration.yaml";
  writeFile(path, nanCalibration(0));
  // The fixture really holds a NaN (and the rest of the file is valid: see the next test).
  cv::FileStorage fs(path, cv::FileStorage::READ);
  cv::Mat k;
  fs["camera_matrix"] >> k;
  ASSERT_EQ(k.rows, 3);
  ASSERT_TRUE(std::isnan(k.at<double>(0, 0)));
  expectCalibrationError(path, "camera_matrix");

  // The same through a golden folder copy: the replay's calibration() reports it.
  copyFolder(goldenDir(), tmp.path());
  writeFile(path, nanCalibration(0));
  const auto reader = replay::ReplayReader::open(tmp.path().string());
  EXPECT_THROW((void)reader.calibration(), vision::CalibrationError);
  EXPECT_TRUE(reader.read(0).ok());  // the frames themselves are fine
}

TEST_F(BadInput, NanAnywhereInTheCameraMatrixIsRejected) {
  TempDir tmp;
  const std::string good = tmp / "good.yaml";
  writeFile(good, nanCalibration(-1));
  EXPECT_NO_THROW((void)vision::loadCameraModel(good));
  for (int i = 0; i < 9; ++i) {
    SCOPED_TRACE("NaN at camera_matrix element " + std::to_string(i));
    const std::string path = tmp / ("nan_" + std::to_string(i) + ".yaml");
    writeFile(path, nanCalibration(i));
    expectCalibrationError(path, "camera_matrix");
  }
}

TEST_F(BadInput, CalibrationOfAnotherSizeGivesBadInput) {
  TempDir tmp;
  vision::CameraModel other = camera_;
  other.width_px = 640;  // principal point still inside: a valid calibration, another camera
  const std::string path = tmp / "calibration.yaml";
  vision::saveCameraModel(other, path);
  vision::VisionConfig config;
  config.camera = vision::loadCameraModel(path);
  ASSERT_EQ(config.camera.width_px, 640);
  vision::Pipeline pipeline{config};
  const vision::Fix fix = pipeline.process(golden_, {0, 0});
  EXPECT_EQ(fix.status, FixStatus::BadInput) << vision::toString(fix.status);
  EXPECT_FALSE(fix.detail.empty());
}

TEST_F(BadInput, ReplayWithAGarbageFrameReportsThatFrameOnly) {
  TempDir tmp;
  copyFolder(goldenDir(), tmp.path());
  const std::string broken = "frame_000003.png";
  // The literal's own length (31 bytes): a count larger than it read past its end (ASan).
  writeFile(tmp / broken, std::string("\x89PNG garbage, not an image \x01\x02\x03\xff"));
  const auto copy = replay::ReplayReader::open(tmp.path().string());
  ASSERT_EQ(copy.size(), reader_->size());
  for (std::size_t i = 0; i < copy.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const replay::ReplayFrame f = copy.read(i);
    EXPECT_EQ(f.sequence, reader_->entry(i).sequence);
    if (copy.entry(i).file == broken) {
      EXPECT_FALSE(f.ok());
      EXPECT_TRUE(f.image.empty());
      ASSERT_TRUE(f.error.has_value());
      EXPECT_NE(f.error->find(broken), std::string::npos) << *f.error;
      continue;
    }
    ASSERT_TRUE(f.ok()) << *f.error;
    const replay::ReplayFrame original = reader_->read(i);
    ASSERT_EQ(f.image.type(), CV_8UC1);
    ASSERT_EQ(f.image.size(), original.image.size());
    EXPECT_EQ(cv::norm(f.image, original.image, cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(copy.entry(3).file, broken);  // the broken file is in the index
}

}  // namespace
}  // namespace irpos::integration
