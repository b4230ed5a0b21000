// The threshold stage's single pass (issue #15) against the two-pass version it replaced, kept
// here as the reference: the same ThresholdResult and the same bright blocks, bit for bit, on the
// golden frames and on every frame of figure_eight and distractors, over the whole frame and over
// odd regions (tracking windows, thin strips, SIMD tails); the reference's dense histogram gives
// the peak that the single pass finds by bisection. The blob stage likewise: its scan skips dark
// 16-pixel stretches of a bright block and sums a run in integers, the reference visits every
// pixel and sums in double; the same blobs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <string>
#include <vector>

#include "irpos/replay/replay.hpp"
#include "irpos/sim/scenario.hpp"
#include "irpos/vision/blobs.hpp"
#include "irpos/vision/threshold.hpp"
#include "support.hpp"

namespace irpos::integration {
namespace reference {

using vision::BrightBlock;
using vision::ThresholdParams;
using vision::ThresholdResult;
using vision::ThresholdStatus;

// The blocks of the production scan, scalar: 64-pixel blocks, then 16-pixel ones, then the rest,
// where the build has 128-bit SIMD; the whole row as one block where it has not.
template <typename Visit>
void forEachBrightBlock(const std::uint8_t* row, int width, std::uint8_t level, Visit&& visit) {
  const auto any = [&](int x0, int x1) { return *std::max_element(row + x0, row + x1) >= level; };
  int x = 0;
#if CV_SIMD128
  for (; x + 64 <= width; x += 64) {
    if (any(x, x + 64)) visit(x, x + 64);
  }
  for (; x + 16 <= width; x += 16) {
    if (any(x, x + 16)) visit(x, x + 16);
  }
#endif
  if (x < width && any(x, width)) visit(x, width);
}

// histogramThreshold before issue #15: a sparse pass for the background, then a dense pass over
// every row for the bright blocks.
ThresholdResult histogramThreshold(const cv::Mat& gray, const cv::Rect& roi_in,
                                   const ThresholdParams& p, std::vector<BrightBlock>* blocks) {
  ThresholdResult r;
  if (blocks) blocks->clear();
  const cv::Rect roi = roi_in & cv::Rect(0, 0, gray.cols, gray.rows);
  if (roi.empty()) return r;
  std::array<int, 256> sample{};
  int sampled = 0;
  const int step = std::max(1, p.sample_step);
  for (int y = roi.y + step / 2; y < roi.y + roi.height; y += step) {
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
    for (int x = roi.x + step / 2; x < roi.x + roi.width; x += step, ++sampled) ++sample[row[x]];
  }
  if (sampled == 0) {
    ++sample[gray.at<std::uint8_t>(roi.y, roi.x)];
    sampled = 1;
  }
  int below = 0;
  int background = 0;
  for (; background < 255; ++background) {
    below += sample[background];
    if (2 * below >= sampled) break;
  }
  r.background_dn = background;
  int saturated = 0;
  for (int v = 250; v < 256; ++v) saturated += sample[v];
  if (saturated > p.saturated_fraction * sampled) {
    r.status = ThresholdStatus::Saturated;
    return r;
  }
  const int floor_dn = background + p.min_contrast_dn;
  if (floor_dn > 255) return r;
  std::array<int, 256> bright{};
  const auto level = static_cast<std::uint8_t>(floor_dn);
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y) + roi.x;
    forEachBrightBlock(row, roi.width, level, [&](int x0, int x1) {
      for (int x = x0; x < x1; ++x) ++bright[row[x]];
      if (blocks) blocks->push_back({y, roi.x + x0, roi.x + x1});
    });
  }
  int total = 0;
  for (int v = floor_dn; v < 256; ++v) total += bright[v];
  r.bright_pixels = total;
  int reached = 0;
  int peak = 255;
  for (; peak >= floor_dn; --peak) {
    reached += bright[peak];
    if (reached >= p.peak_pixels) break;
  }
  if (peak < floor_dn) return r;
  r.peak_dn = peak;
  const double t = peak - p.contrast_ratio * (peak - background);
  r.threshold_dn = std::clamp(static_cast<int>(t + 0.5), floor_dn, peak);
  r.status = ThresholdStatus::Ok;
  return r;
}

// findBlobs before issue #15: every pixel of a bright block visited one by one.
using vision::Blob;
using vision::BlobParams;
using vision::BlobStatus;
using vision::BlobWorkspace;

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

// 0^2 + 1^2 + ... + k^2 (0 for k < 0).
double sumOfSquares(int k) {
  if (k <= 0) return 0;
  const double n = k;
  return n * (n + 1) * (2 * n + 1) / 6.0;
}

// sqrt(l_max / l_min) of the area covariance; a pixel is a unit square (+1/12 on each axis).
double elongationOf(const BlobWorkspace::Moments& m) {
  const double n = m.area;
  const double mx = m.sx / n;
  const double my = m.sy / n;
  const double cxx = m.sxx / n - mx * mx + 1.0 / 12.0;
  const double cyy = m.syy / n - my * my + 1.0 / 12.0;
  const double cxy = m.sxy / n - mx * my;
  const double half_trace = 0.5 * (cxx + cyy);
  const double root = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
  const double l_min = std::max(half_trace - root, 1e-12);
  return std::sqrt((half_trace + root) / l_min);
}

BlobStatus findBlobs(const cv::Mat& gray, const cv::Rect& roi_in, int threshold_dn,
                     int background_dn, const BlobParams& params, BlobWorkspace& ws,
                     std::vector<Blob>& out, const std::vector<BrightBlock>* bright_blocks) {
  out.clear();
  const cv::Rect roi = roi_in & cv::Rect(0, 0, gray.cols, gray.rows);
  if (roi.empty() || threshold_dn > 255) return BlobStatus::Ok;
  const int t = std::max(threshold_dn, 1);
  const auto level = static_cast<std::uint8_t>(t);

  // Runs of pixels >= t, row by row.
  auto& runs = ws.runs;
  runs.clear();
  ws.row_start.assign(static_cast<std::size_t>(roi.height) + 1, 0);
  bool overflow = false;
  const auto scan = [&](int y, int x0, int x1) {  // [x0, x1) of row y, image coordinates
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
    for (int x = x0; x < x1 && !overflow; ++x) {
      const int v = row[x];
      if (v < t) continue;
      if (runs.empty() || runs.back().y != y || runs.back().x1 != x - 1) {
        if (static_cast<int>(runs.size()) >= params.max_runs) {
          overflow = true;
          return;
        }
        runs.push_back({y, x, x, 0.0, 0.0, 0, 0.0});
      }
      BlobWorkspace::Run& r = runs.back();
      const double w = v - t + 1;
      r.x1 = x;
      r.w += w;
      r.wx += w * x;
      r.peak = std::max(r.peak, v);
      r.flux += v - background_dn;
    }
  };
  if (bright_blocks) {
    // Only the blocks the threshold stage found bright: no second pass over the frame.
    std::size_t b = 0;
    for (int ry = 0; ry < roi.height && !overflow; ++ry) {
      const int y = roi.y + ry;
      ws.row_start[ry] = static_cast<int>(runs.size());
      while (b < bright_blocks->size() && (*bright_blocks)[b].y < y) ++b;
      for (; b < bright_blocks->size() && (*bright_blocks)[b].y == y; ++b) {
        scan(y, std::max((*bright_blocks)[b].x0, roi.x),
             std::min((*bright_blocks)[b].x1, roi.x + roi.width));
      }
    }
  } else {
    for (int ry = 0; ry < roi.height && !overflow; ++ry) {
      const int y = roi.y + ry;
      ws.row_start[ry] = static_cast<int>(runs.size());
      forEachBrightBlock(gray.ptr<std::uint8_t>(y) + roi.x, roi.width, level,
                         [&](int bx0, int bx1) { scan(y, roi.x + bx0, roi.x + bx1); });
    }
  }
  if (overflow) return BlobStatus::TooMany;
  ws.row_start[roi.height] = static_cast<int>(runs.size());

  // Join runs that touch (8-connectivity) in consecutive rows.
  const int n = static_cast<int>(runs.size());
  ws.parent.resize(n);
  for (int i = 0; i < n; ++i) ws.parent[i] = i;
  for (int ry = 1; ry < roi.height; ++ry) {
    int i = ws.row_start[ry - 1];
    const int i_end = ws.row_start[ry];
    int j = ws.row_start[ry];
    const int j_end = ws.row_start[ry + 1];
    while (i < i_end && j < j_end) {
      const auto& above = runs[i];
      const auto& here = runs[j];
      if (above.x1 + 1 < here.x0) {
        ++i;
      } else if (here.x1 + 1 < above.x0) {
        ++j;
      } else {
        unite(ws.parent, i, j);
        if (above.x1 < here.x1)
          ++i;
        else
          ++j;
      }
    }
  }

  // Moments per component.
  ws.component.assign(n, -1);
  auto& moments = ws.moments;
  moments.clear();
  for (int i = 0; i < n; ++i) {
    const int root = findRoot(ws.parent, i);
    int& id = ws.component[root];
    if (id < 0) {
      if (static_cast<int>(moments.size()) >= params.max_blobs) return BlobStatus::TooMany;
      id = static_cast<int>(moments.size());
      moments.push_back(
          {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, runs[i].x0, runs[i].y, runs[i].x1, runs[i].y});
    }
    const auto& r = runs[i];
    BlobWorkspace::Moments& m = moments[id];
    m.w += r.w;
    m.wx += r.wx;
    m.wy += r.w * r.y;
    m.flux += r.flux;
    const double count = r.x1 - r.x0 + 1;
    const double sum_x = 0.5 * count * (r.x0 + r.x1);
    m.sx += sum_x;
    m.sxx += sumOfSquares(r.x1) - sumOfSquares(r.x0 - 1);
    m.sy += count * r.y;
    m.syy += count * r.y * static_cast<double>(r.y);
    m.sxy += sum_x * r.y;
    m.area += r.x1 - r.x0 + 1;
    m.peak = std::max(m.peak, r.peak);
    m.x0 = std::min(m.x0, r.x0);
    m.x1 = std::max(m.x1, r.x1);
    m.y0 = std::min(m.y0, r.y);
    m.y1 = std::max(m.y1, r.y);
  }
  out.reserve(moments.size());
  for (const BlobWorkspace::Moments& m : moments) {
    Blob b;
    b.centroid_px = {m.wx / m.w, m.wy / m.w};
    b.area_px = m.area;
    b.radius_px = std::sqrt(m.area / std::numbers::pi);
    b.peak_dn = m.peak;
    b.flux_dn = m.flux;
    b.bbox = cv::Rect(m.x0, m.y0, m.x1 - m.x0 + 1, m.y1 - m.y0 + 1);
    b.elongation = elongationOf(m);
    out.push_back(b);
  }
  return BlobStatus::Ok;
}

}  // namespace reference

namespace {

// The whole frame, tracking-sized windows at odd offsets, strips thinner than the sample stride,
// widths that leave every SIMD tail, and a region reaching past the frame.
const std::array<cv::Rect, 7> kRegions{cv::Rect(0, 0, 752, 480),    cv::Rect(3, 5, 745, 471),
                                       cv::Rect(101, 37, 213, 99),  cv::Rect(0, 200, 752, 3),
                                       cv::Rect(750, 0, 2, 480),    cv::Rect(317, 151, 79, 61),
                                       cv::Rect(600, 400, 400, 300)};

struct Counts {
  int frames = 0;
  int ok = 0;      // (frame, region) pairs with a threshold found
  int blocks = 0;  // bright blocks compared
};

// The blob stage on the threshold's blocks (and, without them, on its own scan) against the
// reference on the reference's blocks: the same blobs, every field exactly.
bool sameBlobs(const cv::Mat& image, const cv::Rect& roi, const vision::ThresholdResult& th,
               const std::vector<vision::BrightBlock>& blocks, const std::string& where) {
  static vision::BlobWorkspace ws, ws_ref;
  std::vector<vision::Blob> got, got_scan, want;
  const auto s =
      vision::findBlobs(image, roi, th.threshold_dn, th.background_dn, {}, ws, got, &blocks);
  const auto s_scan =
      vision::findBlobs(image, roi, th.threshold_dn, th.background_dn, {}, ws, got_scan);
  const auto e = reference::findBlobs(image, roi, th.threshold_dn, th.background_dn, {}, ws_ref,
                                      want, &blocks);
  for (const auto* blobs : {&got, &got_scan}) {
    const char* how = blobs == &got ? " (bright blocks)" : " (own scan)";
    if ((blobs == &got ? s : s_scan) != e || blobs->size() != want.size()) {
      ADD_FAILURE() << where << how << ": " << blobs->size() << " blobs, reference " << want.size();
      return false;
    }
    for (std::size_t k = 0; k < want.size(); ++k) {
      const vision::Blob& a = (*blobs)[k];
      const vision::Blob& b = want[k];
      if (a.centroid_px != b.centroid_px || a.radius_px != b.radius_px || a.area_px != b.area_px ||
          a.peak_dn != b.peak_dn || a.flux_dn != b.flux_dn || a.bbox != b.bbox ||
          a.elongation != b.elongation) {
        ADD_FAILURE() << where << how << ": blob " << k << " at " << a.centroid_px << " area "
                      << a.area_px << " flux " << a.flux_dn << ", reference " << b.centroid_px
                      << " area " << b.area_px << " flux " << b.flux_dn;
        return false;
      }
    }
  }
  return true;
}

// Compares every field and every block; returns false (after reporting) at the first difference
// so that one broken frame does not print thousands of lines.
bool samePass(const cv::Mat& image, const std::string& what, const vision::ThresholdParams& params,
              Counts& counts) {
  std::vector<vision::BrightBlock> got, want;
  for (const cv::Rect& roi : kRegions) {
    const auto r = vision::histogramThreshold(image, roi, params, &got);
    const auto e = reference::histogramThreshold(image, roi, params, &want);
    const auto where = [&] {
      return what + " region (" + std::to_string(roi.x) + ", " + std::to_string(roi.y) + ", " +
             std::to_string(roi.width) + "x" + std::to_string(roi.height) + ")";
    };
    if (r.status != e.status || r.threshold_dn != e.threshold_dn ||
        r.background_dn != e.background_dn || r.peak_dn != e.peak_dn ||
        r.bright_pixels != e.bright_pixels) {
      ADD_FAILURE() << where() << ": threshold " << r.threshold_dn << " (reference "
                    << e.threshold_dn << "), background " << r.background_dn << " ("
                    << e.background_dn << "), peak " << r.peak_dn << " (" << e.peak_dn
                    << "), bright pixels " << r.bright_pixels << " (" << e.bright_pixels
                    << "), status " << static_cast<int>(r.status) << " ("
                    << static_cast<int>(e.status) << ")";
      return false;
    }
    if (got.size() != want.size()) {
      ADD_FAILURE() << where() << ": " << got.size() << " bright blocks, reference " << want.size();
      return false;
    }
    for (std::size_t k = 0; k < got.size(); ++k) {
      if (got[k].y != want[k].y || got[k].x0 != want[k].x0 || got[k].x1 != want[k].x1) {
        ADD_FAILURE() << where() << ": block " << k << " is row " << got[k].y << " [" << got[k].x0
                      << ", " << got[k].x1 << "), reference row " << want[k].y << " [" << want[k].x0
                      << ", " << want[k].x1 << ")";
        return false;
      }
    }
    counts.ok += r.status == vision::ThresholdStatus::Ok;
    counts.blocks += static_cast<int>(got.size());
    if (r.status == vision::ThresholdStatus::Ok && !sameBlobs(image, roi, r, got, where())) {
      return false;
    }
  }
  ++counts.frames;
  return true;
}

TEST(ThresholdPass, SameAsTheTwoPassReferenceOnTheGoldenFrames) {
  Counts counts;
  for (const std::string folder : {"/golden", "/golden-hard"}) {
    const auto reader = replay::ReplayReader::open(std::string(IRPOS_TEST_DATA_DIR) + folder);
    for (std::size_t i = 0; i < reader.size(); ++i) {
      const replay::ReplayFrame frame = reader.read(i);
      ASSERT_TRUE(frame.ok()) << *frame.error;
      ASSERT_TRUE(samePass(frame.image, folder + " frame " + std::to_string(i), {}, counts));
    }
  }
  EXPECT_EQ(counts.frames, 16);
  EXPECT_GT(counts.ok, 16);  // the full frame at least, on every frame
}

class ThresholdPassScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ThresholdPassScenario, SameAsTheTwoPassReferenceOnEveryFrame) {
  const auto scenario = sim::makeScenario(GetParam());
  // Other sample strides move the sample rows and columns against the SIMD blocks.
  vision::ThresholdParams odd_stride;
  odd_stride.sample_step = 5;
  // The peak is found by bisection on counts of the pixels >= a level, in one count when the
  // brightest level has peak_pixels pixels (saturated LEDs): more of them make it bisect.
  vision::ThresholdParams wide_peak;
  wide_peak.peak_pixels = 30;
  Counts counts;
  for (std::size_t i = 0; i < scenario->frameCount(); ++i) {
    const sim::SimFrame f = scenario->frame(i);
    const std::string what = GetParam() + " frame " + std::to_string(i);
    ASSERT_TRUE(samePass(f.image, what, {}, counts));
    if (i % 10 == 0) {
      ASSERT_TRUE(samePass(f.image, what + " (sample_step 5)", odd_stride, counts));
    }
    if (i % 10 == 5) {
      ASSERT_TRUE(samePass(f.image, what + " (peak_pixels 30)", wide_peak, counts));
    }
  }
  EXPECT_GE(counts.frames, static_cast<int>(scenario->frameCount()));
  EXPECT_GT(counts.ok, counts.frames / 2);
  EXPECT_GT(counts.blocks, counts.frames);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ThresholdPassScenario,
                         ::testing::Values("figure_eight", "distractors"));

}  // namespace
}  // namespace irpos::integration
