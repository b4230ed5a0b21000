#include "irpos/replay/replay.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "irpos/replay/fixes.hpp"

namespace irpos::replay {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed afterwards.
class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("irpos_replay_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string dir() const { return dir_.string(); }
  void writeCsv(const std::string& body) const {
    fs::create_directories(dir_);
    std::ofstream(dir_ / kFramesCsv) << body;
  }
  // Expects ReplayReader::open to throw a message containing all of `parts`.
  void expectOpenError(const std::vector<std::string>& parts) const {
    try {
      ReplayReader::open(dir());
      ADD_FAILURE() << "no exception";
    } catch (const ReplayError& e) {
      for (const auto& p : parts)
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
};

cv::Mat noiseImage(int seed) {
  cv::Mat m(480, 752, CV_8UC1);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

FrameTruth someTruth() {
  FrameTruth t;
  t.world_from_camera.translation = {4.123456789012345, -0.1, 0.3};
  t.world_from_camera.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -1, 0.5).normalized()));
  t.group_distance_m = 4;
  t.fix_expected = false;
  return t;
}

TEST_F(ReplayTest, RoundTripIsBitIdentical) {
  const vision::CameraModel cam = vision::CameraModel::reference();
  {
    ReplayWriter w(dir());
    w.writeCalibration(cam);
    w.write(noiseImage(1), 10, 166'666'667, someTruth());
    w.write(noiseImage(2), 11, 183'333'333);  // no ground truth
  }
  const ReplayReader r = ReplayReader::open(dir());
  ASSERT_EQ(r.size(), 2U);
  const ReplayFrame a = r.read(0), b = r.read(1);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(cv::countNonZero(a.image != noiseImage(1)), 0);
  EXPECT_EQ(cv::countNonZero(b.image != noiseImage(2)), 0);
  EXPECT_EQ(a.sequence, 10U);
  EXPECT_EQ(a.stamp_ns, 166'666'667);
  ASSERT_TRUE(a.truth.has_value());
  const FrameTruth t = someTruth();
  EXPECT_EQ(a.truth->world_from_camera.translation, t.world_from_camera.translation);
  EXPECT_EQ(a.truth->world_from_camera.rotation.coeffs(), t.world_from_camera.rotation.coeffs());
  EXPECT_EQ(a.truth->group_distance_m, 4.0);
  EXPECT_FALSE(a.truth->fix_expected);
  EXPECT_FALSE(b.truth.has_value());
  EXPECT_EQ(r.entry(1).file, "frame_000001.png");
  const auto calib = r.calibration();
  ASSERT_TRUE(calib.has_value());
  EXPECT_EQ(calib->fx_px, cam.fx_px);
  EXPECT_EQ(calib->distortion.size(), cam.distortion.size());
  EXPECT_THROW(r.read(2), std::out_of_range);
}

TEST_F(ReplayTest, AppendContinuesRows) {
  { ReplayWriter(dir()).write(noiseImage(1), 0, 0); }
  ReplayWriter w(dir(), ReplayWriter::Mode::kAppend);
  EXPECT_EQ(w.size(), 1U);
  EXPECT_EQ(w.lastSequence(), 0U);
  EXPECT_EQ(w.write(noiseImage(2), 1, 5).file, "frame_000001.png");
  EXPECT_EQ(ReplayReader::open(dir()).size(), 2U);
  EXPECT_FALSE(ReplayReader::open(dir()).calibration().has_value());
}

TEST_F(ReplayTest, WriterRejectsWrongImageType) {
  ReplayWriter w(dir());
  EXPECT_THROW(w.write(cv::Mat(4, 4, CV_8UC3), 0, 0), std::invalid_argument);
  EXPECT_THROW(w.write(cv::Mat(4, 4, CV_16UC1), 0, 0), std::invalid_argument);
  EXPECT_THROW(w.write(cv::Mat(), 0, 0), std::invalid_argument);
}

TEST_F(ReplayTest, MissingFolderOrCsv) {
  expectOpenError({dir(), "does not exist"});
  fs::create_directories(dir_);
  expectOpenError({"frames.csv"});
}

TEST_F(ReplayTest, GarbledCsvNamesLineAndColumn) {
  writeCsv("sequence,stamp,file\n");
  expectOpenError({"line 1", "header"});
  writeCsv("");
  expectOpenError({"empty"});
  // The original 12-column format (recordings made before `discontinuity`).
  const std::string h = std::string(kFramesHeaderV1) + "\n";
  writeCsv(h + "0,0,frame_000000.png,,,,,,,,,\n1,16,frame_000001.png,1,2,3,abc,0,0,0,2,1\n");
  expectOpenError({"line 3", "'qw'", "abc"});
  writeCsv(h + "0,0,frame_000000.png,1,2\n");
  expectOpenError({"line 2", "12 columns", "got 5"});
  writeCsv(h + "x,0,frame_000000.png,,,,,,,,,\n");
  expectOpenError({"line 2", "'sequence'"});
  writeCsv(h + "0,0,frame_000000.png,1,2,3,1,0,0,,2,1\n");
  expectOpenError({"line 2", "'qz'", "empty"});
  writeCsv(h + "0,0,frame_000000.png,1,2,3,2,0,0,0,2,1\n");
  expectOpenError({"line 2", "norm"});
  writeCsv(h + "0,0,frame_000000.png,1,2,3,1,0,0,0,2,maybe\n");
  expectOpenError({"line 2", "'fix_expected'"});
  writeCsv(h + "0,0,../etc/passwd,,,,,,,,,\n");
  expectOpenError({"line 2", "'file'"});
  writeCsv(h + "0,0,frame_000000.png,nan,2,3,1,0,0,0,2,1\n");
  expectOpenError({"line 2", "'x_m'"});
  // CRLF line ends and blank lines are fine.
  writeCsv(h.substr(0, h.size() - 1) + "\r\n0,0,frame_000000.png,,,,,,,,,\r\n\n");
  EXPECT_EQ(ReplayReader::open(dir()).size(), 1U);
}

TEST_F(ReplayTest, BadImagesReportedPerFrameReaderGoesOn) {
  {
    ReplayWriter w(dir());
    for (int i = 0; i < 5; ++i) w.write(noiseImage(i), static_cast<std::uint64_t>(i), i);
  }
  fs::remove(dir_ / "frame_000001.png");                           // missing
  std::ofstream(dir_ / "frame_000002.png") << "not a png at all";  // corrupt
  // The replay's size (frames of another one are refused before decoding: hostile_input_test).
  cv::imwrite((dir_ / "frame_000003.png").string(),
              cv::Mat(480, 752, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite((dir_ / "frame_000004.png").string(), cv::Mat(480, 752, CV_16UC1, cv::Scalar(300)));
  const ReplayReader r = ReplayReader::open(dir());
  ASSERT_EQ(r.size(), 5U);
  EXPECT_TRUE(r.read(0).ok());
  const std::vector<std::pair<std::size_t, std::string>> bad{
      {1, "missing"}, {2, "corrupt"}, {3, "8-bit mono"}, {4, "16 bit"}};
  for (const auto& [i, why] : bad) {
    const ReplayFrame f = r.read(i);
    ASSERT_FALSE(f.ok()) << i;
    EXPECT_TRUE(f.image.empty());
    EXPECT_NE(f.error->find(r.entry(i).file), std::string::npos) << *f.error;
    EXPECT_NE(f.error->find(why), std::string::npos) << *f.error;
    EXPECT_EQ(f.sequence, i);
  }
  EXPECT_TRUE(r.read(0).ok());  // still usable afterwards
}

TEST_F(ReplayTest, CorruptCalibrationThrows) {
  { ReplayWriter(dir()).write(noiseImage(1), 0, 0); }
  std::ofstream(dir_ / kCalibrationYaml) << "%YAML:1.0\nimage_width: 752\n";
  EXPECT_THROW(ReplayReader::open(dir()).calibration(), vision::CalibrationError);
}

TEST_F(ReplayTest, DiscontinuityColumnRoundTripsAndV1FilesStayReadable) {
  {
    ReplayWriter w(dir());
    w.write(noiseImage(1), 0, 0, std::nullopt, true);
    w.write(noiseImage(2), 1, 16, someTruth(), false);
    w.write(noiseImage(3), 2, 33, someTruth(), true);
  }
  const ReplayReader r = ReplayReader::open(dir());
  ASSERT_EQ(r.size(), 3U);
  EXPECT_TRUE(r.entry(0).discontinuity);
  EXPECT_FALSE(r.entry(1).discontinuity);
  EXPECT_TRUE(r.read(2).discontinuity);
  writeCsv(std::string(kFramesHeader) + "\n0,0,frame_000000.png,,,,,,,,,,maybe\n");
  expectOpenError({"line 2", "'discontinuity'", "maybe"});

  // Appending to an old-format file keeps its 12 columns.
  writeCsv(std::string(kFramesHeaderV1) + "\n0,0,frame_000000.png,,,,,,,,,\n");
  {
    ReplayWriter w(dir(), ReplayWriter::Mode::kAppend);
    w.write(noiseImage(4), 1, 16, std::nullopt, true);
  }
  const ReplayReader old = ReplayReader::open(dir());
  ASSERT_EQ(old.size(), 2U);
  EXPECT_FALSE(old.entry(1).discontinuity);  // not representable there
}

vision::Fix someFix() {
  vision::Fix f;
  f.status = vision::FixStatus::Implausible;
  f.detail = "too fast, since the last fix";  // a comma inside: `detail` is the rest of the line
  f.sequence = 123456789012ULL;
  f.stamp_ns = -5;
  f.position_m = {0.1 + 0.2, -1.0 / 3.0, 1e-300};
  f.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  f.position_cov_m2 << 1e-6, 2e-7, -3e-8, 2.0000000000000004e-7, 5e-6, 0, -3e-8, 0, -0.0;
  f.residual_px = 0.123456789;
  f.range_m = 7.25;
  f.image_points_px = {cv::Point2d(1.5, 2.25), cv::Point2d(300.0 / 7, 1e3), cv::Point2d(-0.5, 0)};
  f.threshold_dn = 187;
  f.background_dn = 12;
  f.blob_count = 4;
  f.tracking = true;
  f.newton_iterations = 6;
  f.p3p_disagreement_m = -1;
  f.timings.total_us = 61.5;
  return f;
}

TEST_F(ReplayTest, FixesRoundTripBitForBit) {
  fs::create_directories(dir_);
  const vision::Fix a = someFix();
  vision::Fix b = someFix();
  b.status = vision::FixStatus::Ok;
  b.detail = "";
  b.tracking = false;
  {
    FixesWriter w(dir());
    w.write(a);
    w.write(b);
  }
  const auto fixes = readFixes(dir());
  ASSERT_TRUE(fixes.has_value());
  ASSERT_EQ(fixes->size(), 2U);
  EXPECT_EQ(fixDifference((*fixes)[0].fix, a), std::nullopt);
  EXPECT_EQ(fixDifference((*fixes)[1].fix, b), std::nullopt);
  EXPECT_EQ((*fixes)[0].fix.detail, a.detail);
  EXPECT_EQ((*fixes)[0].fix.timings.total_us, 61.5);
  const std::vector<RecordedFix> copy = *fixes;  // the copy's detail points at its own text
  EXPECT_EQ(copy[0].fix.detail.data(), copy[0].detail.data());

  // Every difference is found, down to one bit of one double.
  vision::Fix c = a;
  c.position_cov_m2(2, 2) = 0.0;  // -0.0 before
  EXPECT_EQ(fixDifference(a, c), std::optional<std::string>("cov(2,2): -0 vs 0"));
  c = a;
  c.image_points_px[2].y = std::nextafter(0.0, 1.0);
  EXPECT_NE(fixDifference(a, c)->find("image_points_px[2].y"), std::string::npos);
  c = a;
  c.tracking = false;
  EXPECT_NE(fixDifference(a, c)->find("tracking"), std::string::npos);
  c = a;
  c.timings.total_us = 99;  // wall time is not part of the fix's identity
  EXPECT_EQ(fixDifference(a, c), std::nullopt);
  EXPECT_FALSE(readFixes(dir() + "/nope").has_value());
}

TEST_F(ReplayTest, BadFixesFileNamesLineAndColumn) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / kFixesCsv) << "sequence,stamp\n";
  EXPECT_THROW(readFixes(dir()), ReplayError);
  std::ofstream(dir_ / kFixesCsv) << kFixesHeader << "\n" << formatFixRow(someFix()) << "\n1,2,3\n";
  try {
    readFixes(dir());
    ADD_FAILURE() << "no exception";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  std::string row = formatFixRow(someFix());
  row.replace(row.find(",6,"), 3, ",9,");  // status 6 -> 9 is no status
  std::ofstream(dir_ / kFixesCsv) << kFixesHeader << "\n" << row << "\n";
  EXPECT_THROW(readFixes(dir()), ReplayError);
}

// A full disk is reported with its reason: /dev/full fails every write with ENOSPC.
TEST_F(ReplayTest, FullDiskAndBadFolderAreNamedWithTheReason) {
  try {
    writeWholeFile("/dev/full", std::vector<unsigned char>(100000, 7));
    ADD_FAILURE() << "no exception";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("'/dev/full': No space left on device"), std::string::npos)
        << e.what();
  }
  AppendFile full("/dev/full", false);
  try {
    full.writeLine("a row");
    ADD_FAILURE() << "no exception";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  // A folder below a regular file cannot exist (ENOTDIR), for root too.
  fs::create_directories(dir_);
  std::ofstream(dir_ / "plain_file") << "x";
  try {
    ReplayWriter w((dir_ / "plain_file" / "sub").string());
    ADD_FAILURE() << "no exception";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("plain_file/sub"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Not a directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace irpos::replay
