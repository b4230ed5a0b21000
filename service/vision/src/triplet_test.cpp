#include "irpos/vision/triplet.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace irpos::vision {
namespace {

constexpr double kFocal = 345.0;

Blob blob(double x, double y, double r, double flux = 1000) {
  Blob b;
  b.centroid_px = {x, y};
  b.radius_px = r;
  b.area_px = static_cast<int>(3.14159 * r * r);
  b.flux_dn = flux;
  b.peak_dn = 255;
  return b;
}

TEST(Triplet, OrdersLedsLeftToRightWithTheMiddleBetween) {
  // Shuffled: C, A, B.
  const std::vector<Blob> blobs{blob(500, 240, 3), blob(300, 242, 3.1), blob(420, 250, 2.9)};
  const auto r = selectTriplet(blobs, {}, kFocal, std::nullopt);
  ASSERT_EQ(r.status, TripletStatus::Ok);
  EXPECT_EQ(r.abc, (std::array<int, 3>{1, 2, 0}));
}

TEST(Triplet, RollKeepsAOnTheLeftWithinNinetyDegrees) {
  // Rolled ~80 deg: the line A-C is almost vertical; A still has the smaller x.
  const std::vector<Blob> blobs{blob(380, 150, 3), blob(395, 330, 3), blob(372, 250, 3)};
  const auto r = selectTriplet(blobs, {}, kFocal, std::nullopt);
  ASSERT_EQ(r.status, TripletStatus::Ok);
  EXPECT_EQ(r.abc, (std::array<int, 3>{0, 2, 1}));
}

TEST(Triplet, RadiusFilterAndSimilarityRejectLampsAndWindows) {
  const std::vector<Blob> blobs{blob(300, 240, 3), blob(400, 245, 3), blob(500, 240, 3),
                                blob(350, 100, 9, 5000),   // a lamp, three times the radius
                                blob(600, 100, 80, 1e6)};  // a window, beyond max_radius
  const auto r = selectTriplet(blobs, {}, kFocal, std::nullopt);
  ASSERT_EQ(r.status, TripletStatus::Ok);
  EXPECT_EQ(r.abc, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(r.candidates, 4);
}

TEST(Triplet, FrontLedMayBeLargerOnlyAtCloseRange) {
  // 1 m: the triangle spans ~330 px and B, at half the distance, is twice the size.
  const std::vector<Blob> close{blob(286, 225, 7.4), blob(399, 288, 18.9), blob(607, 202, 8.3)};
  EXPECT_EQ(selectTriplet(close, {}, kFocal, std::nullopt).status, TripletStatus::Ok);
  // 6 m: the triangle spans ~58 px; a blob twice the size in B's place is a lamp, not the LED.
  const std::vector<Blob> far{blob(350, 240, 3), blob(380, 243, 6), blob(408, 240, 3)};
  EXPECT_EQ(selectTriplet(far, {}, kFocal, std::nullopt).status, TripletStatus::NoMatch);
  // ...and A and C alike within what the view allows: from 1 m and 45 deg off the axis one outer
  // LED is twice as near as the other (a missed distance_sweep frame: 7.5 and 12 px)...
  const std::vector<Blob> oblique{blob(306, 219, 7.5), blob(367, 286, 14), blob(624, 208, 12)};
  EXPECT_EQ(selectTriplet(oblique, {}, kFocal, std::nullopt).status, TripletStatus::Ok);
  // ...but not 2.8x, and at 6 m (a small triangle) not 1.7x.
  const std::vector<Blob> uneven{blob(286, 225, 3), blob(399, 288, 18.9), blob(607, 202, 8.3)};
  EXPECT_EQ(selectTriplet(uneven, {}, kFocal, std::nullopt).status, TripletStatus::NoMatch);
  const std::vector<Blob> far_uneven{blob(350, 240, 3), blob(380, 243, 4), blob(408, 240, 5)};
  EXPECT_EQ(selectTriplet(far_uneven, {}, kFocal, std::nullopt).status, TripletStatus::NoMatch);
}

TEST(Triplet, BrighterTripleWinsOverDimReflections) {
  const std::vector<Blob> blobs{blob(300, 200, 3, 300),  blob(400, 210, 3, 300),
                                blob(500, 200, 3, 300),  // reflections, a third as bright
                                blob(300, 100, 3, 1000), blob(400, 110, 3, 1000),
                                blob(500, 100, 3, 1000)};
  const auto r = selectTriplet(blobs, {}, kFocal, std::nullopt);
  ASSERT_EQ(r.status, TripletStatus::Ok);
  EXPECT_EQ(r.abc, (std::array<int, 3>{3, 4, 5}));
}

TEST(Triplet, TwoEqualTriplesAreAmbiguous) {
  const std::vector<Blob> blobs{blob(100, 100, 3), blob(200, 110, 3), blob(300, 100, 3),
                                blob(400, 300, 3), blob(500, 310, 3), blob(600, 300, 3)};
  EXPECT_EQ(selectTriplet(blobs, {}, kFocal, std::nullopt).status, TripletStatus::Ambiguous);
  // A prediction (tracking) tells them apart.
  const auto r = selectTriplet(blobs, {}, kFocal,
                               std::array<cv::Point2d, 3>{{{402, 301}, {498, 309}, {601, 302}}});
  ASSERT_EQ(r.status, TripletStatus::Ok);
  EXPECT_EQ(r.abc, (std::array<int, 3>{3, 4, 5}));
}

TEST(Triplet, PredictionGateRejectsFarTriples) {
  const std::vector<Blob> blobs{blob(100, 100, 3), blob(200, 110, 3), blob(300, 100, 3)};
  const auto r = selectTriplet(blobs, {}, kFocal,
                               std::array<cv::Point2d, 3>{{{500, 400}, {600, 410}, {700, 400}}});
  EXPECT_EQ(r.status, TripletStatus::NoMatch);
}

TEST(Triplet, ShapeChecks) {
  // Middle blob outside the A-C segment (collinear, beyond C).
  EXPECT_EQ(
      selectTriplet(std::vector<Blob>{blob(100, 100, 3), blob(199, 100, 3), blob(200, 100, 3)}, {},
                    kFocal, std::nullopt)
          .status,
      TripletStatus::NoMatch);
  // An equilateral triangle: whichever blob is B, it is far off the line A-C.
  EXPECT_EQ(
      selectTriplet(std::vector<Blob>{blob(100, 100, 3), blob(150, 187, 3), blob(200, 100, 3)}, {},
                    kFocal, std::nullopt)
          .status,
      TripletStatus::NoMatch);
}

// Far off the tripod's axis B sits next to A or C; the same blobs in the other image order (B just
// outside AC) are a rival labelling, tried only then.
TEST(Triplet, SwappedLabellingOnlyWhenBIsNextToAnEnd) {
  const std::vector<Blob> blobs{blob(100, 200, 3), blob(195, 202, 3), blob(200, 200, 3),
                                blob(150, 205, 3), blob(104, 201, 3)};
  // A=0, B=1 (t = 0.95), C=2: B next to C, the other order is A C B.
  const auto near_c = swappedLabelling(blobs, {0, 1, 2}, 0.1);
  ASSERT_TRUE(near_c.has_value());
  EXPECT_EQ(*near_c, (std::array<int, 3>{0, 2, 1}));
  // B=4 at t = 0.04: next to A, the other order is B A C.
  const auto near_a = swappedLabelling(blobs, {0, 4, 2}, 0.1);
  ASSERT_TRUE(near_a.has_value());
  EXPECT_EQ(*near_a, (std::array<int, 3>{4, 0, 2}));
  // B in the middle: no other order.
  EXPECT_FALSE(swappedLabelling(blobs, {0, 3, 2}, 0.1).has_value());
  EXPECT_FALSE(swappedLabelling(blobs, {0, 1, 2}, 0.0).has_value());
}

TEST(Triplet, TooFewBlobs) {
  EXPECT_EQ(selectTriplet(std::vector<Blob>{}, {}, kFocal, std::nullopt).status,
            TripletStatus::TooFewBlobs);
  EXPECT_EQ(
      selectTriplet(std::vector<Blob>{blob(1, 1, 3), blob(50, 1, 3)}, {}, kFocal, std::nullopt)
          .status,
      TripletStatus::TooFewBlobs);
}

TEST(Triplet, ValidateNamesBadParameters) {
  TripletParams p;
  EXPECT_EQ(validate(p), "");
  p.max_candidates = 2;
  EXPECT_NE(validate(p).find("max_candidates"), std::string::npos);
}

}  // namespace
}  // namespace irpos::vision
