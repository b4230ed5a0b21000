#include "irpos/vision/threshold.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <opencv2/core/hal/intrin.hpp>
#include <sstream>

#include "bright_scan.hpp"

namespace irpos::vision {

std::string validate(const ThresholdParams& p) {
  std::ostringstream why;
  if (p.sample_step < 1 || p.sample_step > 64) why << "sample_step must be 1..64; ";
  if (p.min_contrast_dn < 1 || p.min_contrast_dn > 254) why << "min_contrast_dn must be 1..254; ";
  if (p.peak_pixels < 1) why << "peak_pixels must be >= 1; ";
  if (!(p.contrast_ratio > 0 && p.contrast_ratio < 1)) why << "contrast_ratio must be in (0, 1); ";
  if (!(p.saturated_fraction > 0 && p.saturated_fraction <= 1)) {
    why << "saturated_fraction must be in (0, 1]; ";
  }
  return why.str();
}

namespace {

// The pixels >= the floor of the bright blocks: each 16-pixel stretch that holds one (the SIMD
// part), the pixels of the narrower rest one by one; their count and the brightest of them.
// Kept per thread (thread_local below) so that a frame allocates nothing once they have grown.
class BrightPixels {
 public:
  void clear() {
    stretches_.clear();
    loose_.clear();
    count_ = 0;
    loose_max_ = 0;
#if CV_SIMD128
    stretch_max_ = cv::v_setzero_u8();
#endif
  }

  // Pixels [p, p + n) of one bright block.
  void collect(const std::uint8_t* p, int n, std::uint8_t floor_dn) {
    int x = 0;
#if CV_SIMD128
    const cv::v_uint8x16 lv = cv::v_setall_u8(floor_dn);
    for (; x + 16 <= n; x += 16) {
      const cv::v_uint8x16 v = cv::v_load(p + x);
      const int mask = cv::v_signmask(v >= lv);
      if (mask == 0) continue;
      stretches_.push_back(p + x);
      count_ += std::popcount(static_cast<unsigned>(mask));
      // A pixel brighter than the stretch's one >= floor is >= floor itself.
      stretch_max_ = cv::v_max(stretch_max_, v);
    }
#endif
    for (; x < n; ++x) {
      if (p[x] < floor_dn) continue;
      loose_.push_back(p[x]);
      ++count_;
      loose_max_ = std::max(loose_max_, p[x]);
    }
  }

  int count() const {
    return count_;
  }  // pixels >= floor

  // The brightest pixel (>= floor if count() > 0).
  int brightest() const {
    int m = loose_max_;
#if CV_SIMD128
    m = std::max<int>(m, cv::v_reduce_max(stretch_max_));
#endif
    return m;
  }

  // Pixels >= level, for a level >= the floor (a stretch's pixels below the floor are below it).
  int countAtLeast(std::uint8_t level) const {
    int n = 0;
    std::size_t i = 0;
#if CV_SIMD128
    const cv::v_uint8x16 lv = cv::v_setall_u8(level);
    while (i < stretches_.size()) {
      // At most 255 stretches per lane before the 8-bit counts are summed.
      const std::size_t stop = std::min(stretches_.size(), i + 255);
      cv::v_uint8x16 acc = cv::v_setzero_u8();
      for (; i < stop; ++i) acc = cv::v_sub_wrap(acc, cv::v_load(stretches_[i]) >= lv);
      n += static_cast<int>(cv::v_reduce_sum(acc));
    }
#endif
    for (const std::uint8_t v : loose_) n += v >= level ? 1 : 0;
    return n;
  }

 private:
  std::vector<const std::uint8_t*> stretches_;  // 16-pixel stretches with a pixel >= floor
  std::vector<std::uint8_t> loose_;             // pixels >= floor outside those stretches
  int count_ = 0;                               // pixels >= floor
  std::uint8_t loose_max_ = 0;                  // the brightest of loose_
#if CV_SIMD128
  cv::v_uint8x16 stretch_max_ = cv::v_setzero_u8();  // lane-wise maximum of the stretches
#endif
};

}  // namespace

ThresholdResult histogramThreshold(const cv::Mat& gray, const cv::Rect& roi_in,
                                   const ThresholdParams& p, std::vector<BrightBlock>* blocks) {
  ThresholdResult r;
  if (blocks) blocks->clear();
  CV_Assert(gray.type() == CV_8UC1);
  const cv::Rect roi = roi_in & cv::Rect(0, 0, gray.cols, gray.rows);
  if (roi.empty()) return r;

  // 1. One sequential pass over the region: every row's maximum, and the background sample (every
  // step-th pixel of every step-th row) from the sample rows as the pass reaches them. One stream
  // through memory: a separate sparse pass would start a page the prefetcher does not anticipate
  // on every sample row, and the dense pass after it would restart the stream (issue #15).
  constexpr int kStackRows = 2048;
  std::array<std::uint8_t, kStackRows> stack_max;
  std::vector<std::uint8_t> heap_max;
  std::uint8_t* row_max = stack_max.data();
  if (roi.height > kStackRows) {
    heap_max.resize(static_cast<std::size_t>(roi.height));
    row_max = heap_max.data();
  }
  std::array<int, 256> sample{};
  int sampled = 0;
  const int step = std::max(1, p.sample_step);
  const int first_sample_col = roi.x + step / 2;
  int next_sample_row = roi.y + step / 2;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
    row_max[y - roi.y] = detail::rowMax(row + roi.x, roi.width);
    if (y != next_sample_row) continue;
    next_sample_row += step;
    for (int x = first_sample_col; x < roi.x + roi.width; x += step, ++sampled) ++sample[row[x]];
  }
  if (sampled == 0) {  // roi thinner than the stride: sample its first pixel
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

  // 2. The pixels that could be LED pixels, from the rows whose maximum reaches the floor only
  // (a row below it has no bright block): usually a few dozen rows, still in cache. A frame with
  // many bright rows (a sunlit window) pays a second look at those. In the bright blocks, one
  // SIMD compare per 16 pixels finds the stretches holding a pixel >= floor: they are kept for
  // step 3, with their count; the few pixels of a row's tail narrower than 16 are kept one by one.
  const int floor_dn = background + p.min_contrast_dn;
  if (floor_dn > 255) return r;
  const auto level = static_cast<std::uint8_t>(floor_dn);
  thread_local BrightPixels bright;
  bright.clear();
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    if (row_max[y - roi.y] < level) continue;
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y) + roi.x;
    detail::forEachBrightBlock(row, roi.width, level, [&](int x0, int x1) {
      bright.collect(row + x0, x1 - x0, level);
      if (blocks) blocks->push_back({y, roi.x + x0, roi.x + x1});
    });
  }
  r.bright_pixels = bright.count();

  // 3. The peak: the brightest level that at least peak_pixels pixels reach. Counting the pixels
  // >= a level is one SIMD compare per kept stretch, so the level is found by bisection between
  // the floor and the brightest pixel (one count when the brightest level alone has enough
  // pixels, as saturated LEDs do; at most 9): the same level as a histogram's, without one
  // increment per bright pixel (a sunlit window has ~20 000, most into one bin, each waiting for
  // the one before).
  if (bright.count() < p.peak_pixels) return r;  // too few bright pixels: no LED peak
  const auto enough = [&](int v) {
    return bright.countAtLeast(static_cast<std::uint8_t>(v)) >= p.peak_pixels;
  };
  int peak = bright.brightest();
  if (!enough(peak)) {
    int lo = floor_dn;  // enough(lo): count() >= peak_pixels
    int hi = peak - 1;  // the peak is at most this
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (enough(mid)) {
        lo = mid;
      } else {
        hi = mid - 1;
      }
    }
    peak = lo;
  }
  r.peak_dn = peak;

  // 4. Just below the peak, at a fixed fraction of the contrast.
  const double t = peak - p.contrast_ratio * (peak - background);
  r.threshold_dn = std::clamp(static_cast<int>(t + 0.5), floor_dn, peak);
  r.status = ThresholdStatus::Ok;
  return r;
}

}  // namespace irpos::vision
