#include "irpos/vision/blobs.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "bright_scan.hpp"

namespace irpos::vision {
namespace {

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

// The covariance of the blob's pixel area: xx, yy, xy; a pixel is a unit square (+1/12 on each
// axis).
std::array<double, 3> areaCovarianceOf(const BlobWorkspace::Moments& m) {
  const double n = m.area;
  const double mx = m.sx / n;
  const double my = m.sy / n;
  return {m.sxx / n - mx * mx + 1.0 / 12.0, m.syy / n - my * my + 1.0 / 12.0, m.sxy / n - mx * my};
}

// sqrt(l_max / l_min) of the area covariance.
double elongationOf(const std::array<double, 3>& c) {
  const double cxx = c[0];
  const double cyy = c[1];
  const double cxy = c[2];
  const double half_trace = 0.5 * (cxx + cyy);
  const double root = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
  const double l_min = std::max(half_trace - root, 1e-12);
  return std::sqrt((half_trace + root) / l_min);
}

}  // namespace

BlobStatus findBlobs(const cv::Mat& gray, const cv::Rect& roi_in, int threshold_dn,
                     int background_dn, const BlobParams& params, BlobWorkspace& ws,
                     std::vector<Blob>& out, const std::vector<BrightBlock>* bright_blocks) {
  CV_Assert(gray.type() == CV_8UC1);
  out.clear();
  const cv::Rect roi = roi_in & cv::Rect(0, 0, gray.cols, gray.rows);
  if (roi.empty() || threshold_dn > 255) return BlobStatus::Ok;
  const int t = std::max(threshold_dn, 1);
  const auto level = static_cast<std::uint8_t>(t);

  // Runs of pixels >= t, row by row. The run being extended keeps its sums in integers (in
  // registers) and writes them to its Run when it ends: every partial sum is an integer below
  // 2^53, so the doubles are those of summing pixel by pixel in double, bit for bit, without a
  // store and reload of the Run's fields per pixel (a bright window is ~20 000 such pixels).
  auto& runs = ws.runs;
  runs.clear();
  ws.row_start.assign(static_cast<std::size_t>(roi.height) + 1, 0);
  bool overflow = false;
  const std::int64_t below = t - 1;  // a pixel's weight is v - below
  int open_y = -1;                   // row of the open run (runs.back()); -1: none
  int open_end = -2;                 // its last pixel so far
  std::int64_t sum_v = 0;            // sum of v over its pixels
  std::int64_t sum_vx = 0;           // sum of v * x
  int peak = 0;                      // brightest pixel
  const auto close = [&] {
    if (open_y < 0) return;
    BlobWorkspace::Run& r = runs.back();
    r.x1 = open_end;
    const std::int64_t count = r.x1 - r.x0 + 1;
    const std::int64_t sum_x = count * (r.x0 + r.x1) / 2;
    r.w = static_cast<double>(sum_v - below * count);
    r.wx = static_cast<double>(sum_vx - below * sum_x);
    r.peak = peak;
    r.flux = static_cast<double>(sum_v - background_dn * count);
    open_y = -1;
  };
  // Pixels [a, b] of row y, all >= t: the open run goes on, or a new one starts.
  const auto addRun = [&](const std::uint8_t* row, int y, int a, int b) {
    if (open_y != y || open_end != a - 1) {
      close();
      if (static_cast<int>(runs.size()) >= params.max_runs) {
        overflow = true;
        return;
      }
      runs.push_back({y, a, a, 0.0, 0.0, 0, 0.0});
      open_y = y;
      sum_v = 0;
      sum_vx = 0;
      peak = 0;
    }
    for (int x = a; x <= b; ++x) {
      const int v = row[x];
      sum_v += v;
      sum_vx += static_cast<std::int64_t>(v) * x;
      peak = std::max(peak, v);
    }
    open_end = b;
  };
#if CV_SIMD128
  const cv::v_uint8x16 level_v = cv::v_setall_u8(level);
#endif
  const auto scan = [&](int y, int x0, int x1) {  // [x0, x1) of row y, image coordinates
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
    for (int x = x0; x < x1 && !overflow;) {
      const int end = std::min(x + 16, x1);
      // Bit i: pixel x + i reaches t. A bright block is mostly background: one SIMD compare
      // per 16 pixels, and a stretch with none skipped at once.
      unsigned mask = 0;
#if CV_SIMD128
      if (end - x == 16) {
        mask = static_cast<unsigned>(cv::v_signmask(cv::v_load(row + x) >= level_v));
      } else
#endif
      {
        for (int i = 0; i < end - x; ++i) mask |= static_cast<unsigned>(row[x + i] >= t) << i;
      }
      while (mask != 0 && !overflow) {
        const int a = std::countr_zero(mask);
        const int len = std::countr_zero(~(mask >> a));  // the set bits from a on
        addRun(row, y, x + a, x + a + len - 1);
        mask &= ~((1u << (a + len)) - 1u);  // a + len <= 16
      }
      x = end;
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
      detail::forEachBrightBlock(gray.ptr<std::uint8_t>(y) + roi.x, roi.width, level,
                                 [&](int bx0, int bx1) { scan(y, roi.x + bx0, roi.x + bx1); });
    }
  }
  if (overflow) return BlobStatus::TooMany;
  close();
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
    b.area_cov_px2 = areaCovarianceOf(m);
    b.elongation = elongationOf(b.area_cov_px2);
    out.push_back(b);
  }
  return BlobStatus::Ok;
}

bool ownsPixel(const Blob& self, const Blob& other, double x, double y) {
  const double own = std::hypot(x - self.centroid_px.x, y - self.centroid_px.y) - self.radius_px;
  const double theirs =
      std::hypot(x - other.centroid_px.x, y - other.centroid_px.y) - other.radius_px;
  return own <= theirs;
}

cv::Point2d refineCentroid(const cv::Mat& gray, std::span<const Blob> blobs, int index,
                           int level_dn, int pad_px) {
  CV_Assert(gray.type() == CV_8UC1);
  const Blob& blob = blobs[static_cast<std::size_t>(index)];
  const cv::Rect box = cv::Rect(blob.bbox.x - pad_px, blob.bbox.y - pad_px,
                                blob.bbox.width + 2 * pad_px, blob.bbox.height + 2 * pad_px) &
                       cv::Rect(0, 0, gray.cols, gray.rows);
  // The blobs whose own grown box reaches into this one compete for its pixels; usually none.
  constexpr int kMaxNeighbours = 8;
  std::array<const Blob*, kMaxNeighbours> near{};
  int n_near = 0;
  for (int k = 0; k < static_cast<int>(blobs.size()); ++k) {
    if (k == index) continue;
    const cv::Rect other(blobs[k].bbox.x - pad_px, blobs[k].bbox.y - pad_px,
                         blobs[k].bbox.width + 2 * pad_px, blobs[k].bbox.height + 2 * pad_px);
    if ((other & box).empty()) continue;
    if (n_near == kMaxNeighbours) return blob.centroid_px;  // a cluster: keep the plain centroid
    near[n_near++] = &blobs[k];
  }
  if (n_near == 0) {
    double w = 0, wx = 0, wy = 0;
    for (int y = box.y; y < box.y + box.height; ++y) {
      const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
      double rw = 0, rwx = 0;
      for (int x = box.x; x < box.x + box.width; ++x) {
        const int v = row[x] - level_dn;
        if (v > 0) {
          rw += v;
          rwx += static_cast<double>(v) * x;
        }
      }
      w += rw;
      wx += rwx;
      wy += rw * y;
    }
    if (!(w > 0)) return blob.centroid_px;
    return {wx / w, wy / w};
  }
  // A neighbour shares the halo. Pixels past the nearest-core boundary are its (ownsPixel), but a
  // plain cut there is biased: this blob loses its own tail on the neighbour's side and gains the
  // neighbour's on its own, both pushing the centre away. A disc centred on the estimate, out to
  // the boundary, is symmetric about the true centre; a few iterations move it there.
  cv::Point2d c = blob.centroid_px;
  for (int iteration = 0; iteration < 4; ++iteration) {
    double reach = blob.radius_px + pad_px;
    for (int k = 0; k < n_near; ++k) {
      const double d = cv::norm(near[k]->centroid_px - c);
      reach = std::min(reach, 0.5 * (d + blob.radius_px - near[k]->radius_px));
    }
    reach = std::max(reach, blob.radius_px);
    const double reach2 = reach * reach;
    double w = 0, wx = 0, wy = 0;
    for (int y = box.y; y < box.y + box.height; ++y) {
      const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
      const double dy2 = (y - c.y) * (y - c.y);
      if (dy2 > reach2) continue;
      for (int x = box.x; x < box.x + box.width; ++x) {
        const int v = row[x] - level_dn;
        if (v <= 0 || (x - c.x) * (x - c.x) + dy2 > reach2) continue;
        w += v;
        wx += static_cast<double>(v) * x;
        wy += static_cast<double>(v) * y;
      }
    }
    if (!(w > 0)) return blob.centroid_px;
    c = {wx / w, wy / w};
  }
  return c;
}

}  // namespace irpos::vision
