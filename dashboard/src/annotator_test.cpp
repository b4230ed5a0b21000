#include "annotator.hpp"

#include <gtest/gtest.h>

namespace irpos::dashboard {
namespace {

TEST(Annotator, DrawsBlobsTripletAndTextOnAColourCopy) {
  const cv::Mat gray(480, 752, CV_8UC1, cv::Scalar(10));
  vision::Blob blob;
  blob.centroid_px = {400, 300};
  blob.radius_px = 3;
  Annotation a;
  a.status = vision::FixStatus::Ok;
  a.image_points_px = {cv::Point2d(100, 200), cv::Point2d(200, 200), cv::Point2d(300, 200)};
  cv::Mat out;
  annotate(gray, {blob}, a, out);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), gray.size());
  // Something drawn around the blob (circle radius 7-8), at the triplet marks and in the band.
  const auto changed = [&](cv::Rect r) {
    cv::Mat diff;
    cv::Mat roi = out(r);
    cv::Mat plain(roi.size(), CV_8UC3, cv::Scalar(10, 10, 10));
    cv::absdiff(roi, plain, diff);
    return cv::countNonZero(diff.reshape(1)) > 0;
  };
  EXPECT_TRUE(changed({390, 290, 20, 20}));
  EXPECT_TRUE(changed({95, 195, 10, 10}));
  EXPECT_TRUE(changed({0, 0, 200, 22}));
  EXPECT_FALSE(changed({600, 400, 50, 50}));
  EXPECT_EQ(gray.at<unsigned char>(300, 400), 10);  // the input is not touched

  // No triplet: no marks where the (meaningless) image points are.
  a.status = vision::FixStatus::NoTriplet;
  annotate(gray, {}, a, out);
  EXPECT_FALSE(changed({95, 195, 10, 10}));
}

}  // namespace
}  // namespace irpos::dashboard
