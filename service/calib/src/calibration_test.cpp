#include "irpos/calib/calibration.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "irpos/testing/temp_dir.hpp"
#include "render_board.hpp"

namespace irpos::calib {
namespace {

namespace fs = std::filesystem;
using testing::BoardPose;

// The camera the images are rendered with: the reference camera's size and lens, but focal
// lengths and principal point that differ from it, so nothing can pass by defaulting to it.
vision::CameraModel truthCamera() {
  vision::CameraModel c = vision::CameraModel::reference();
  c.fx_px = 352.0;
  c.fy_px = 349.0;
  c.cx_px = 371.2;
  c.cy_px = 243.9;
  c.distortion = {-0.27, 0.075, 0.0004, -0.0003, 0.0};
  return c;
}

std::vector<View> renderViews(const std::vector<BoardPose>& poses, const BoardSpec& board) {
  std::vector<View> views;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat img = testing::renderBoard(truthCamera(), board, poses[i], 100 + i);
    auto corners = findBoard(img, board);
    EXPECT_TRUE(corners.has_value()) << "board not found in rendered view " << i;
    if (corners) views.push_back({"view " + std::to_string(i), std::move(*corners)});
  }
  return views;
}

cv::Size imageSize() {
  return {truthCamera().width_px, truthCamera().height_px};
}

std::string rejection(const std::vector<View>& views, const BoardSpec& board,
                      const CalibrationOptions& options = {}) {
  try {
    calibrate(views, imageSize(), board, options);
  } catch (const CalibrationRejected& e) {
    return e.what();
  }
  return "";
}

TEST(Calibration, RecoversKnownIntrinsicsAndDistortion) {
  const BoardSpec board;  // 9 x 6 inner corners, 25 mm
  const auto views = renderViews(testing::goodPoses(truthCamera(), board), board);
  ASSERT_GE(views.size(), 12U);
  const CalibrationResult r = calibrate(views, imageSize(), board, {});
  const vision::CameraModel t = truthCamera();
  const vision::CameraModel& c = r.camera;
  const double fx_err = (c.fx_px - t.fx_px) / t.fx_px, fy_err = (c.fy_px - t.fy_px) / t.fy_px;
  const double k1_err = c.distortion[0] - t.distortion[0];
  std::printf(
      "views %zu, RMS %.4f px, coverage %.0f %%, tilt spread %.1f deg\n"
      "fx %.3f (truth %.1f, error %+.4f %%), fy %.3f (truth %.1f, error %+.4f %%)\n"
      "cx %.3f (%.1f), cy %.3f (%.1f), k1 %.5f (truth %.3f, error %+.5f), k2 %.5f (%.3f)\n",
      views.size(), r.rms_px, 100 * r.coverage, r.tilt_spread_deg, c.fx_px, t.fx_px, 100 * fx_err,
      c.fy_px, t.fy_px, 100 * fy_err, c.cx_px, t.cx_px, c.cy_px, t.cy_px, c.distortion[0],
      t.distortion[0], k1_err, c.distortion[1], t.distortion[1]);
  EXPECT_LT(std::abs(fx_err), 0.01);
  EXPECT_LT(std::abs(fy_err), 0.01);
  EXPECT_LT(std::abs(k1_err), 0.02);
  EXPECT_LT(std::abs(c.cx_px - t.cx_px), 3.0);
  EXPECT_LT(std::abs(c.cy_px - t.cy_px), 3.0);
  EXPECT_LT(r.rms_px, 0.3);
  ASSERT_EQ(r.view_rms_px.size(), views.size());
  for (const double e : r.view_rms_px) EXPECT_LT(e, 0.5);
  EXPECT_EQ(c.distortion.size(), 5U);
  EXPECT_EQ(c.distortion[4], 0.0);  // k3 fixed by default

  // The file the service reads: written by saveCameraModel, loaded by loadCameraModel into the
  // same model, bit for bit.
  const fs::path yaml =
      fs::temp_directory_path() / ("irpos_calib_roundtrip_" + std::to_string(::getpid()) + ".yaml");
  vision::saveCameraModel(c, yaml.string());
  const vision::CameraModel back = vision::loadCameraModel(yaml.string());
  fs::remove(yaml);
  EXPECT_EQ(back.width_px, c.width_px);
  EXPECT_EQ(back.height_px, c.height_px);
  EXPECT_EQ(back.fx_px, c.fx_px);
  EXPECT_EQ(back.fy_px, c.fy_px);
  EXPECT_EQ(back.cx_px, c.cx_px);
  EXPECT_EQ(back.cy_px, c.cy_px);
  EXPECT_EQ(back.distortion, c.distortion);
}

TEST(Calibration, ParallelBoardsAreRejected) {
  const BoardSpec board;
  const auto views = renderViews(testing::parallelPoses(truthCamera(), board), board);
  ASSERT_GE(views.size(), 10U);
  CalibrationOptions o;
  o.min_coverage = 0;  // this test is about orientation only
  const std::string why = rejection(views, board, o);
  EXPECT_NE(why.find("nearly the same orientation"), std::string::npos) << why;
}

TEST(Calibration, TinyBoardIsRejected) {
  const BoardSpec board;
  const auto views = renderViews(testing::farPoses(truthCamera(), board), board);
  ASSERT_GE(views.size(), 10U);
  const std::string why = rejection(views, board);
  EXPECT_NE(why.find("bring it closer"), std::string::npos) << why;
}

TEST(Calibration, PoorCoverageIsRejected) {
  const BoardSpec board;
  auto views = renderViews(testing::goodPoses(truthCamera(), board), board);
  // Only the views around the image centre.
  std::vector<View> centre(views.begin(), views.begin() + 3);
  for (int i = 0; i < 4; ++i) centre.insert(centre.end(), views.begin(), views.begin() + 3);
  const std::string why = rejection(centre, board);
  EXPECT_NE(why.find("move the board into the corners"), std::string::npos) << why;
}

TEST(Calibration, TooFewViewsAreRejected) {
  const BoardSpec board;
  const auto views = renderViews(testing::goodPoses(truthCamera(), board), board);
  const std::vector<View> few(views.begin(), views.begin() + 6);
  const std::string why = rejection(few, board);
  EXPECT_NE(why.find("only 6 view(s)"), std::string::npos) << why;
  EXPECT_NE(why.find("at least 10"), std::string::npos) << why;
}

using ::irpos::testing::TempDir;

TEST(Calibration, FolderSkipsAndNamesUnreadableImages) {
  const BoardSpec board;
  const TempDir dir;
  const auto poses = testing::goodPoses(truthCamera(), board);
  for (std::size_t i = 0; i < 4; ++i) {
    cv::imwrite((dir.path() / ("view_" + std::to_string(i) + ".png")).string(),
                testing::renderBoard(truthCamera(), board, poses[i], i));
  }
  std::ofstream(dir.path() / "view_corrupt.png") << "not a PNG at all";
  cv::imwrite((dir.path() / "wall.png").string(), cv::Mat(480, 752, CV_8UC1, cv::Scalar(70)));
  cv::imwrite((dir.path() / "small.png").string(), cv::Mat(100, 100, CV_8UC1, cv::Scalar(70)));
  std::ofstream(dir.path() / "notes.txt") << "ignored: not an image name";
  const FolderViews f = loadFolderViews(dir.path().string(), board);
  EXPECT_EQ(f.views.size(), 4U);
  EXPECT_EQ(f.image_size, cv::Size(752, 480));
  ASSERT_EQ(f.skipped.size(), 3U);
  std::map<std::string, std::string> why;
  for (const auto& s : f.skipped) why[s.name] = s.why;
  EXPECT_NE(why["view_corrupt.png"].find("cannot be read"), std::string::npos);
  EXPECT_NE(why["wall.png"].find("not found"), std::string::npos);
  EXPECT_NE(why["small.png"].find("100x100"), std::string::npos);
  // Four views are too few: rejected with the count.
  try {
    calibrate(f.views, f.image_size, board, {});
    ADD_FAILURE() << "not rejected";
  } catch (const CalibrationRejected& e) {
    EXPECT_NE(std::string(e.what()).find("only 4 view(s)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadFolderViews((dir.path() / "nope").string(), board), std::invalid_argument);
}

// An image file is read only up to common::kMaxFrameBytes (64 MiB), like the replay's frames:
// a huge file is skipped with its size named, not read whole (issue 17, hostile input).
TEST(Calibration, FolderSkipsImagesOverTheSizeLimit) {
  const BoardSpec board;
  const TempDir dir;
  const fs::path big = dir.path() / "huge.png";
  std::ofstream(big).close();
  fs::resize_file(big, (64u << 20) + 1);  // sparse: no 64 MiB written
  const FolderViews f = loadFolderViews(dir.path().string(), board);
  ASSERT_EQ(f.skipped.size(), 1U);
  EXPECT_EQ(f.skipped[0].name, "huge.png");
  EXPECT_EQ(f.skipped[0].why, "is 64.0 MiB, more than the limit of 64.0 MiB");
}

// CRC-32 of PNG chunks (ISO 3309, as zlib's crc32).
std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

// A real image of `format` (".png", ".jpg") whose header is changed to claim 30000x30000 px: a
// decoder takes the header as valid and allocates ~900 MB for it (libjpeg then fills what is
// missing with grey: the "image" would even decode).
std::string claiming30000(const std::string& format) {
  std::vector<unsigned char> buf;
  cv::imencode(format, cv::Mat(480, 752, CV_8UC1, cv::Scalar(90)), buf);
  std::string b(buf.begin(), buf.end());
  const auto put = [&](std::size_t at, std::uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) {
      b[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * (bytes - 1 - i)));
    }
  };
  if (format == ".png") {
    put(16, 30000, 4);  // IHDR width, height
    put(20, 30000, 4);
    put(29, crc32(b.substr(12, 17)), 4);
  } else {
    const std::size_t sof = b.find("\xFF\xC0");  // baseline frame header
    put(sof + 5, 30000, 2);                      // height, then width
    put(sof + 7, 30000, 2);
  }
  return b;
}

// A PNG or JPEG bomb among the board images (issue 17): skipped from its header, undecoded, with
// the file and both sizes named; the other images still make the views.
TEST(Calibration, FolderSkipsImagesWhoseHeaderClaimsAHugeSize) {
  const BoardSpec board;
  const TempDir dir;
  const auto poses = testing::goodPoses(truthCamera(), board);
  for (std::size_t i = 0; i < 2; ++i) {
    cv::imwrite((dir.path() / ("view_" + std::to_string(i) + ".png")).string(),
                testing::renderBoard(truthCamera(), board, poses[i], i));
  }
  std::ofstream(dir.path() / "bomb.png", std::ios::binary) << claiming30000(".png");
  std::ofstream(dir.path() / "bomb.jpg", std::ios::binary) << claiming30000(".jpg");
  const FolderViews f = loadFolderViews(dir.path().string(), board);
  EXPECT_EQ(f.views.size(), 2U);
  EXPECT_EQ(f.image_size, cv::Size(752, 480));
  ASSERT_EQ(f.skipped.size(), 2U);
  for (const auto& s : f.skipped) {
    EXPECT_EQ(s.why,
              "is 30000x30000 px in its header, more than the 8192x8192 px an image may have: "
              "not decoded")
        << s.name;
  }
}

TEST(Calibration, BoardSizeText) {
  EXPECT_EQ(parseBoardSize("9x6", 0.03).cols, 9);
  EXPECT_EQ(parseBoardSize("9X6", 0.03).rows, 6);
  for (const char* bad : {"9", "x6", "9x", "9x6x", "1x6", "nine", "9x6 ", "-3x5"}) {
    EXPECT_THROW(parseBoardSize(bad, 0.03), std::invalid_argument) << bad;
  }
  EXPECT_THROW(parseBoardSize("9x6", 0), std::invalid_argument);
}

TEST(Calibration, SelectorWantsMovementAndTime) {
  SelectorOptions o;
  o.interval_s = 1.0;
  o.min_move_px = 20;
  ViewSelector s(o);
  std::vector<cv::Point2f> a{{100, 100}, {200, 100}}, b{{130, 100}, {230, 100}};
  EXPECT_TRUE(s.offer(a, 0, false));
  EXPECT_FALSE(s.offer(b, 500'000'000, false));  // moved, but too soon
  EXPECT_TRUE(s.offer(b, 1'000'000'000, false));
  EXPECT_FALSE(s.offer(a, 3'000'000'000, true));  // asked for, but the same place as before
  const std::vector<cv::Point2f> a_reversed{{200, 100}, {100, 100}};
  EXPECT_FALSE(s.offer(a_reversed, 5'000'000'000, true));  // the same board numbered backwards
  EXPECT_TRUE(s.offer({{400, 300}, {500, 300}}, 3'100'000'000, true));  // asked: no interval
  EXPECT_EQ(s.taken(), 3U);
  ViewSelector manual({-1, 20});
  EXPECT_FALSE(manual.offer(a, 0, false));
  EXPECT_TRUE(manual.offer(a, 0, true));
}

}  // namespace
}  // namespace irpos::calib
