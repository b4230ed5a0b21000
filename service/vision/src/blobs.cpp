#include "irpos/vision/blobs.hpp"

#include <algorithm>
#include <cmath>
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
      detail::forEachBrightBlock(gray.ptr<std::uint8_t>(y) + roi.x, roi.width, level,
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
      moments.push_back({0, 0, 0, 0, 0, 0, runs[i].x0, runs[i].y, runs[i].x1, runs[i].y});
    }
    const auto& r = runs[i];
    BlobWorkspace::Moments& m = moments[id];
    m.w += r.w;
    m.wx += r.wx;
    m.wy += r.w * r.y;
    m.flux += r.flux;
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
    out.push_back(b);
  }
  return BlobStatus::Ok;
}

cv::Point2d refineCentroid(const cv::Mat& gray, const Blob& blob, int level_dn, int pad_px) {
  CV_Assert(gray.type() == CV_8UC1);
  const cv::Rect box = cv::Rect(blob.bbox.x - pad_px, blob.bbox.y - pad_px,
                                blob.bbox.width + 2 * pad_px, blob.bbox.height + 2 * pad_px) &
                       cv::Rect(0, 0, gray.cols, gray.rows);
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

}  // namespace irpos::vision
