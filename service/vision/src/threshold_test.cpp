#include "irpos/vision/threshold.hpp"

#include <gtest/gtest.h>

#include "test_frames.hpp"

namespace irpos::vision {
namespace {

const cv::Rect kAll(0, 0, 752, 480);

TEST(Threshold, DarkFrameHasNoBrightPeak) {
  const cv::Mat img = testing::darkFrame();
  const auto r = histogramThreshold(img, kAll, {});
  EXPECT_EQ(r.status, ThresholdStatus::NoBrightPeak);
  EXPECT_NEAR(r.background_dn, 10, 1);
}

TEST(Threshold, SitsBetweenBackgroundAndLedPeak) {
  cv::Mat img = testing::darkFrame();
  for (const double x : {200.0, 380.0, 560.0}) testing::addSpot(img, {x, 240}, 1.5, 2000);
  const auto r = histogramThreshold(img, kAll, {});
  ASSERT_EQ(r.status, ThresholdStatus::Ok);
  EXPECT_EQ(r.peak_dn, 255);
  EXPECT_NEAR(r.background_dn, 10, 1);
  // peak - 0.5 * (peak - background)
  EXPECT_NEAR(r.threshold_dn, 133, 2);
}

TEST(Threshold, UnsaturatedLedsKeepTheRelativeRule) {
  cv::Mat img = testing::darkFrame();
  for (const double x : {200.0, 380.0, 560.0}) testing::addSpot(img, {x, 240}, 2.0, 150);
  const auto r = histogramThreshold(img, kAll, {});
  ASSERT_EQ(r.status, ThresholdStatus::Ok);
  EXPECT_GT(r.peak_dn, 140);
  EXPECT_LT(r.peak_dn, 162);
  EXPECT_NEAR(r.threshold_dn, (r.peak_dn + r.background_dn) / 2, 1);
}

TEST(Threshold, FewHotPixelsAreNotAPeak) {
  cv::Mat img = testing::darkFrame();
  img.at<std::uint8_t>(100, 100) = 255;
  img.at<std::uint8_t>(300, 600) = 255;
  EXPECT_EQ(histogramThreshold(img, kAll, {}).status, ThresholdStatus::NoBrightPeak);
}

TEST(Threshold, AllWhiteIsSaturated) {
  const cv::Mat img(480, 752, CV_8UC1, cv::Scalar(255));
  EXPECT_EQ(histogramThreshold(img, kAll, {}).status, ThresholdStatus::Saturated);
}

TEST(Threshold, BrightUniformFrameIsNotAPeak) {
  const cv::Mat img(480, 752, CV_8UC1, cv::Scalar(200));
  EXPECT_EQ(histogramThreshold(img, kAll, {}).status, ThresholdStatus::NoBrightPeak);
}

TEST(Threshold, TinyAndEmptyRegions) {
  const cv::Mat one(1, 1, CV_8UC1, cv::Scalar(255));
  EXPECT_NO_THROW(histogramThreshold(one, {0, 0, 1, 1}, {}));
  const cv::Mat img = testing::darkFrame();
  EXPECT_EQ(histogramThreshold(img, {-10, -10, 5, 5}, {}).status, ThresholdStatus::NoBrightPeak);
  EXPECT_EQ(histogramThreshold(img, {700, 400, 500, 500}, {}).status,
            ThresholdStatus::NoBrightPeak);
}

TEST(Threshold, RegionLimitsTheSearch) {
  cv::Mat img = testing::darkFrame();
  testing::addSpot(img, {100, 100}, 1.5, 2000);
  EXPECT_EQ(histogramThreshold(img, {300, 200, 200, 100}, {}).status,
            ThresholdStatus::NoBrightPeak);
  EXPECT_EQ(histogramThreshold(img, {50, 50, 100, 100}, {}).status, ThresholdStatus::Ok);
}

TEST(Threshold, ValidateNamesBadParameters) {
  ThresholdParams p;
  EXPECT_EQ(validate(p), "");
  p.contrast_ratio = 1.5;
  EXPECT_NE(validate(p).find("contrast_ratio"), std::string::npos);
}

}  // namespace
}  // namespace irpos::vision
