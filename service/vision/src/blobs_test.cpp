#include "irpos/vision/blobs.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "test_frames.hpp"

namespace irpos::vision {
namespace {

const cv::Rect kAll(0, 0, 752, 480);

TEST(Blobs, SubPixelCentroidsOfSpots) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  double sq_plain = 0, sq_refined = 0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    cv::Mat img = testing::darkFrame(752, 480, 10, 2.0, 100 + trial);
    const cv::Point2d c(100.0 + 500 * u(rng), 50.0 + 380 * u(rng));
    testing::addSpot(img, c, 1.4, 1500);
    BlobWorkspace ws;
    std::vector<Blob> blobs;
    ASSERT_EQ(findBlobs(img, kAll, 130, 10, {}, ws, blobs), BlobStatus::Ok);
    ASSERT_EQ(blobs.size(), 1u);
    EXPECT_EQ(blobs[0].peak_dn, 255);
    EXPECT_GT(blobs[0].flux_dn, 0);
    const cv::Point2d plain = blobs[0].centroid_px - c;
    const cv::Point2d refined = refineCentroid(img, blobs, 0, 40, 3) - c;
    EXPECT_LT(cv::norm(plain), 0.12);
    EXPECT_LT(cv::norm(refined), 0.04);
    sq_plain += plain.dot(plain);
    sq_refined += refined.dot(refined);
  }
  // The thresholded centroid of a saturated core locks to the pixel grid; the refined one, which
  // also weighs the halo below the threshold, much less.
  const double rms_plain = std::sqrt(sq_plain / trials);
  const double rms_refined = std::sqrt(sq_refined / trials);
  std::printf("centroid RMS error: thresholded %.4f px, refined %.4f px\n", rms_plain, rms_refined);
  EXPECT_LT(rms_refined, 0.5 * rms_plain);
  EXPECT_LT(rms_refined, 0.02);
}

TEST(Blobs, AreaRadiusAndBoundingBoxOfADisc) {
  cv::Mat img(480, 752, CV_8UC1, cv::Scalar(0));
  cv::circle(img, {300, 200}, 10, cv::Scalar(255), cv::FILLED);
  BlobWorkspace ws;
  std::vector<Blob> blobs;
  ASSERT_EQ(findBlobs(img, kAll, 128, 0, {}, ws, blobs), BlobStatus::Ok);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].area_px, cv::countNonZero(img));
  EXPECT_NEAR(blobs[0].radius_px, 10.0, 0.5);
  EXPECT_EQ(blobs[0].bbox, cv::Rect(290, 190, 21, 21));
  EXPECT_NEAR(blobs[0].centroid_px.x, 300.0, 1e-9);
  EXPECT_NEAR(blobs[0].centroid_px.y, 200.0, 1e-9);
}

TEST(Blobs, EightConnectivityAndSeparateComponents) {
  cv::Mat img(40, 100, CV_8UC1, cv::Scalar(0));
  img.at<std::uint8_t>(10, 10) = 255;  // diagonal pair: one blob
  img.at<std::uint8_t>(11, 11) = 255;
  img.at<std::uint8_t>(10, 20) = 255;  // a gap of one pixel: two blobs
  img.at<std::uint8_t>(10, 22) = 255;
  // A U shape whose arms join only at the bottom row.
  for (int y = 20; y < 30; ++y) img.at<std::uint8_t>(y, 60) = img.at<std::uint8_t>(y, 70) = 255;
  for (int x = 60; x <= 70; ++x) img.at<std::uint8_t>(29, x) = 255;
  BlobWorkspace ws;
  std::vector<Blob> blobs;
  ASSERT_EQ(findBlobs(img, {0, 0, 100, 40}, 100, 0, {}, ws, blobs), BlobStatus::Ok);
  ASSERT_EQ(blobs.size(), 4u);
  EXPECT_EQ(blobs[0].area_px, 2);
  EXPECT_EQ(blobs[3].area_px, 10 + 10 + 9);
}

TEST(Blobs, RunsCrossingSimdBlockBoundariesJoin) {
  cv::Mat img(10, 200, CV_8UC1, cv::Scalar(0));
  cv::rectangle(img, cv::Rect(50, 2, 100, 3), cv::Scalar(200), cv::FILLED);  // spans 64, 128
  BlobWorkspace ws;
  std::vector<Blob> blobs;
  ASSERT_EQ(findBlobs(img, {0, 0, 200, 10}, 100, 0, {}, ws, blobs), BlobStatus::Ok);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].area_px, 300);
  EXPECT_NEAR(blobs[0].centroid_px.x, 99.5, 1e-9);
}

TEST(Blobs, RegionOfInterestAndImageEdges) {
  cv::Mat img(480, 752, CV_8UC1, cv::Scalar(0));
  cv::circle(img, {0, 0}, 5, cv::Scalar(255), cv::FILLED);
  cv::circle(img, {751, 479}, 5, cv::Scalar(255), cv::FILLED);
  cv::circle(img, {400, 240}, 5, cv::Scalar(255), cv::FILLED);
  BlobWorkspace ws;
  std::vector<Blob> blobs;
  ASSERT_EQ(findBlobs(img, kAll, 128, 0, {}, ws, blobs), BlobStatus::Ok);
  EXPECT_EQ(blobs.size(), 3u);
  ASSERT_EQ(findBlobs(img, {350, 200, 100, 100}, 128, 0, {}, ws, blobs), BlobStatus::Ok);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].centroid_px.x, 400, 1e-9);
}

TEST(Blobs, NoiseFrameIsTooMany) {
  cv::Mat img(480, 752, CV_8UC1);
  cv::randu(img, 0, 256);
  BlobWorkspace ws;
  std::vector<Blob> blobs;
  EXPECT_EQ(findBlobs(img, kAll, 128, 0, {}, ws, blobs), BlobStatus::TooMany);
  EXPECT_TRUE(blobs.empty());
}

TEST(Blobs, NothingAboveThresholdAndDegenerateInput) {
  const cv::Mat img = testing::darkFrame();
  BlobWorkspace ws;
  std::vector<Blob> blobs;
  EXPECT_EQ(findBlobs(img, kAll, 200, 10, {}, ws, blobs), BlobStatus::Ok);
  EXPECT_TRUE(blobs.empty());
  EXPECT_EQ(findBlobs(img, {}, 200, 10, {}, ws, blobs), BlobStatus::Ok);
  const cv::Mat one(1, 1, CV_8UC1, cv::Scalar(255));
  ASSERT_EQ(findBlobs(one, {0, 0, 1, 1}, 100, 0, {}, ws, blobs), BlobStatus::Ok);
  EXPECT_EQ(blobs.size(), 1u);
}

}  // namespace
}  // namespace irpos::vision

namespace irpos::vision {
namespace {

TEST(Blobs, BrightBlocksFromTheThresholdGiveTheSameBlobs) {
  cv::Mat img = testing::darkFrame();
  for (const cv::Point2d c : {cv::Point2d(63.5, 100), cv::Point2d(300.2, 240.7),
                              cv::Point2d(747.3, 470.1), cv::Point2d(10, 3)}) {
    testing::addSpot(img, c, 1.5, 2000);
  }
  std::vector<BrightBlock> blocks;
  const auto th = histogramThreshold(img, kAll, {}, &blocks);
  ASSERT_EQ(th.status, ThresholdStatus::Ok);
  EXPECT_FALSE(blocks.empty());
  BlobWorkspace ws;
  std::vector<Blob> scanned, from_blocks;
  ASSERT_EQ(findBlobs(img, kAll, th.threshold_dn, th.background_dn, {}, ws, scanned),
            BlobStatus::Ok);
  ASSERT_EQ(findBlobs(img, kAll, th.threshold_dn, th.background_dn, {}, ws, from_blocks, &blocks),
            BlobStatus::Ok);
  ASSERT_EQ(scanned.size(), 4u);
  ASSERT_EQ(from_blocks.size(), scanned.size());
  for (std::size_t i = 0; i < scanned.size(); ++i) {
    EXPECT_EQ(from_blocks[i].centroid_px, scanned[i].centroid_px);
    EXPECT_EQ(from_blocks[i].area_px, scanned[i].area_px);
    EXPECT_EQ(from_blocks[i].bbox, scanned[i].bbox);
  }
}

// Mechanism 1 of issue #11: two LEDs 3-8 px apart (seen 25-45 deg off the tripod's axis). The
// refinement that summed every pixel of the grown box took the neighbour's core too and pulled
// both centres together by up to ~2 px; with each pixel going to the nearest core, the error is
// that of a lone spot. Pairs that merge into one blob are too elongated to be an LED.
TEST(Blobs, CloseNeighbourDoesNotPullTheRefinedCentroid) {
  for (const double separation : {3.0, 4.0, 5.0, 6.0, 7.0, 8.0}) {
    for (const double angle : {0.0, 0.6, 1.2}) {
      cv::Mat img = testing::darkFrame(752, 480, 10, 2.0, 11);
      const cv::Point2d a(300.3, 200.6);
      const cv::Point2d b = a + separation * cv::Point2d(std::cos(angle), std::sin(angle));
      testing::addSpot(img, a, 1.0, 1500);
      testing::addSpot(img, b, 1.0, 1500);
      BlobWorkspace ws;
      std::vector<Blob> blobs;
      ASSERT_EQ(findBlobs(img, kAll, 130, 10, {}, ws, blobs), BlobStatus::Ok);
      if (blobs.size() == 1) {
        // One blob for two LEDs: its shape gives it away.
        EXPECT_GT(blobs[0].elongation, 1.6) << "merged pair at " << separation << " px";
        continue;
      }
      ASSERT_EQ(blobs.size(), 2u) << separation;
      const int ia =
          cv::norm(blobs[0].centroid_px - a) < cv::norm(blobs[1].centroid_px - a) ? 0 : 1;
      const double own = cv::norm(refineCentroid(img, blobs, ia, 40, 3) - a);
      // Without the neighbour in the list: the old refinement, every pixel of the box.
      const double all_pixels =
          cv::norm(refineCentroid(img, std::span(&blobs[ia], 1), 0, 40, 3) - a);
      std::printf("separation %.0f px angle %.1f: refined error %.3f px (all pixels %.3f px)\n",
                  separation, angle, own, all_pixels);
      EXPECT_LT(own, 0.1) << "separation " << separation << " px, angle " << angle;
    }
  }
}

TEST(Blobs, ElongationOfDiscPairAndPane) {
  cv::Mat img(480, 752, CV_8UC1, cv::Scalar(0));
  cv::circle(img, {100, 100}, 6, cv::Scalar(255), cv::FILLED);
  cv::circle(img, {300, 100}, 4, cv::Scalar(255), cv::FILLED);
  cv::circle(img, {308, 100}, 4, cv::Scalar(255), cv::FILLED);  // touching pair
  cv::rectangle(img, cv::Rect(500, 100, 30, 10), cv::Scalar(255), cv::FILLED);
  cv::ellipse(img, {100, 300}, {9, 6}, 30, 0, 360, cv::Scalar(255), cv::FILLED);  // astigmatic
  BlobWorkspace ws;
  std::vector<Blob> blobs;
  ASSERT_EQ(findBlobs(img, kAll, 128, 0, {}, ws, blobs), BlobStatus::Ok);
  ASSERT_EQ(blobs.size(), 4u);
  for (const Blob& b : blobs) {
    if (b.bbox.contains({100, 100})) {
      EXPECT_NEAR(b.elongation, 1.0, 0.05);
      // A disc's area variance is r^2 / 4 on each axis (radius 6 drawn: ~6.5 px of pixel area).
      EXPECT_NEAR(b.area_cov_px2[0], b.radius_px * b.radius_px / 4, 0.3);
      EXPECT_NEAR(b.area_cov_px2[1], b.radius_px * b.radius_px / 4, 0.3);
      EXPECT_NEAR(b.area_cov_px2[2], 0, 1e-9);
    }
    if (b.bbox.contains({304, 100})) {
      EXPECT_NEAR(b.elongation, 2.1, 0.2);
    }
    if (b.bbox.contains({515, 105})) {
      EXPECT_NEAR(b.elongation, 3.0, 0.05);
      // A 30 x 10 rectangle: w^2 / 12 and h^2 / 12.
      EXPECT_NEAR(b.area_cov_px2[0], 900.0 / 12, 1e-9);
      EXPECT_NEAR(b.area_cov_px2[1], 100.0 / 12, 1e-9);
    }
    if (b.bbox.contains({100, 300})) {
      EXPECT_NEAR(b.elongation, 1.5, 0.1);
    }
  }
}

}  // namespace
}  // namespace irpos::vision
