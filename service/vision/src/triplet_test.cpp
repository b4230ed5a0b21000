#include "irpos/vision/triplet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// Frame 0 of the independent renderer's sunny `distractors` flight (tests/external_render): two
// sunlit windows, their panes 2-6 times an LED's size and up to 30 times its flux, a lamp, a
// stray LED; the blobs irpos found, as they were (the LEDs last). The LEDs' triple must be
// ranked: with the 16 brightest candidates the LEDs were cut, and measured against the brightest
// pane the brightness term put pane triples first.
TEST(Triplet, LedsAmongBrighterLargerWindowPanesAreRanked) {
  struct Seen {
    double x, y, r, flux, elongation;
  };
  const std::vector<Seen> seen{
      {244.7, 43.9, 3.78, 9991, 1.06},     {522.8, 153.0, 13.93, 131547, 1.52},
      {547.4, 153.4, 9.03, 57300, 1.84},   {569.0, 149.9, 5.97, 19484, 3.46},
      {487.4, 155.2, 13.56, 127278, 1.47}, {201.5, 181.2, 20.98, 299785, 1.07},
      {156.2, 183.5, 22.72, 321304, 1.17}, {484.6, 175.1, 7.27, 35193, 2.26},
      {523.3, 177.7, 13.82, 131241, 1.50}, {545.5, 175.9, 6.79, 31864, 2.42},
      {570.5, 169.5, 2.52, 3115, 1.43},    {547.1, 202.3, 7.02, 28925, 2.73},
      {488.7, 208.1, 8.67, 49584, 2.41},   {522.9, 203.6, 13.68, 130850, 1.48},
      {206.8, 225.7, 20.34, 278861, 1.20}, {570.5, 211.5, 2.76, 4988, 1.50},
      {160.6, 238.4, 20.77, 280846, 1.30}, {492.2, 226.7, 12.73, 113951, 1.55},
      {524.0, 227.6, 13.82, 137755, 1.50}, {549.4, 228.6, 8.72, 49237, 1.67},
      {570.5, 226.5, 6.18, 24490, 3.33},   {212.2, 268.2, 19.84, 267718, 1.15},
      {164.8, 277.6, 19.91, 250695, 1.58}, {332.3, 270.3, 3.99, 10819, 1.06},
      {441.2, 275.0, 1.95, 2473, 1.13},
  };
  std::vector<Blob> blobs;
  for (const Seen& s : seen) {
    Blob b = blob(s.x, s.y, s.r, s.flux);
    b.elongation = s.elongation;
    blobs.push_back(b);
  }
  const int a = static_cast<int>(blobs.size());
  blobs.push_back(blob(360.5, 228.4, 4.07, 10938));
  blobs.push_back(blob(405.8, 229.3, 4.07, 11357));
  blobs.push_back(blob(429.0, 221.5, 3.83, 10171));
  const auto r = selectTriplet(blobs, {}, 470.0 /* the renderer's fx */, std::nullopt);
  ASSERT_GT(r.ranked_count, 0);
  const std::array<int, 3> leds{a, a + 1, a + 2};
  int rank = -1;
  for (int i = 0; i < r.ranked_count && rank < 0; ++i) {
    if (r.ranked[i].abc == leds) rank = i;
  }
  ASSERT_GE(rank, 0) << "the LEDs' triple is not among the " << r.ranked_count << " ranked";
  // As good as the best pane triple: the brightness term is measured among blobs of its size.
  EXPECT_LE(r.ranked[rank].score, r.ranked[0].score + TripletParams{}.rival_margin);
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
// Neighbour rivals: triples keeping two blobs of the chosen one, the third a blob beside the one
// it replaces (within tracking_gate of |AC|); one too large for the gates only as much as a merged
// pair is marked merged; a lamp larger than that, or a blob across the frame, is none.
TEST(Triplet, NeighbourTriplesAreLocalAndMarkMergedBlobs) {
  const std::vector<Blob> blobs{
      blob(300, 240, 3),   // 0: A
      blob(400, 250, 3),   // 1: B (the stand-in)
      blob(500, 240, 3),   // 2: C
      blob(410, 246, 3),   // 3: a look-alike beside B
      blob(392, 252, 5),   // 4: a merged pair beside B (5 px: B allows at most 4.4)
      blob(405, 255, 9),   // 5: a lamp beside B, far larger than a merged pair
      blob(180, 238, 3)};  // 6: LED-sized, completes a triangle as A, but 120 px from A
  const std::array<int, 3> abc{0, 1, 2};
  // A long focal length: the triangle small in angle, so B may be only ~1.47x A and C (4.4 px).
  constexpr double kLong = 10 * kFocal;
  const auto n = neighbourTriples(blobs, abc, {}, kLong, 64);
  const auto has = [&](std::array<int, 3> t, bool merged) {
    return std::any_of(n.begin(), n.end(),
                       [&](const NeighbourTriple& x) { return x.abc == t && x.merged == merged; });
  };
  EXPECT_TRUE(has({0, 3, 2}, false));
  EXPECT_TRUE(has({0, 4, 2}, true));
  for (const NeighbourTriple& x : n) {
    for (int b : x.abc) {
      EXPECT_NE(b, 5) << "a lamp larger than two merged LEDs";
      EXPECT_NE(b, 6) << "a blob far from the LED it would replace";
    }
    // Each names the blob it swapped out and the one it took: abc with the one for the other.
    std::array<int, 3> expected = abc;
    const auto slot = std::find(expected.begin(), expected.end(), x.replaced);
    ASSERT_NE(slot, expected.end()) << "replaced " << x.replaced << " is not of the chosen triple";
    *slot = x.added;
    std::array<int, 3> got = x.abc;
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected) << "replaced " << x.replaced << ", added " << x.added;
  }
  // The look-alike beside B stands in for B.
  const auto look_alike = std::find_if(n.begin(), n.end(), [](const NeighbourTriple& x) {
    return x.abc == std::array<int, 3>{0, 3, 2};
  });
  ASSERT_NE(look_alike, n.end());
  EXPECT_EQ(look_alike->replaced, 1);
  EXPECT_EQ(look_alike->added, 3);
  EXPECT_EQ(neighbourTriples(blobs, abc, {}, kLong, 1).size(), 1u);
}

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
