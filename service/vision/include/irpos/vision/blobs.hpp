// Stage 2: connected bright regions (8-connected, pixels >= threshold) with a sub-pixel,
// intensity-weighted centroid. Run-length based: dark 64-pixel blocks are skipped with SIMD, bright
// pixels become runs, runs are joined with union-find, moments are summed per component.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "irpos/vision/threshold.hpp"

namespace irpos::vision {

struct Blob {
  // Intensity-weighted centroid (weight = I - threshold + 1), pixels; pixel centres at integers.
  cv::Point2d centroid_px;
  double radius_px = 0;  // radius of the disc of equal area, sqrt(area / pi), pixels
  int area_px = 0;       // number of pixels >= threshold
  int peak_dn = 0;       // brightest pixel, DN
  double flux_dn = 0;    // sum of (I - background) over the blob, DN * pixels
  cv::Rect bbox;         // bounding box, pixels
  // sqrt(largest / smallest eigenvalue) of the covariance of the blob's pixel area (each pixel a
  // unit square): 1 for a disc, 2.2 for two touching equal discs (a merged LED pair), 3 for a
  // 3:1 window pane. >= 1.
  double elongation = 1;
  // Covariance of the blob's pixel area (each pixel a unit square): xx, yy, xy, pixels^2. A disc
  // of radius r gives r^2/4 on both axes; elongation is sqrt of the ratio of its eigenvalues.
  std::array<double, 3> area_cov_px2{0, 0, 0};
};

struct BlobParams {
  int max_runs = 20000;  // bright runs per frame before giving up (a frame of noise, not LEDs)
  int max_blobs = 512;   // components kept; more gives TooMany
};

enum class BlobStatus {
  Ok,       // all components found (possibly none)
  TooMany,  // more than max_runs runs or max_blobs components: the frame is not usable
};

// Reusable buffers so that a frame allocates nothing once they have grown.
struct BlobWorkspace {
  struct Run {
    int y, x0, x1;  // row and [x0, x1] inclusive
    double w, wx;   // sum of weights and of weight * x over the run
    int peak;       // brightest pixel of the run
    double flux;    // sum of (I - background)
  };
  std::vector<Run> runs;
  std::vector<int> parent;     // union-find over runs
  std::vector<int> row_start;  // index of the first run of each row (+1 sentinel)
  std::vector<int> component;  // run root -> blob index
  struct Moments {
    double w, wx, wy, flux;        // sums of weight, weight * x, weight * y, I - background
    double sx, sy, sxx, syy, sxy;  // unweighted pixel moments (shape)
    int area, peak;                // pixel count, brightest pixel
    int x0, y0, x1, y1;            // bounding box, inclusive
  };
  std::vector<Moments> moments;  // per component
};

// `gray` CV_8UC1; roi clipped to the image. Appends nothing on TooMany (out is cleared first).
// bright_blocks: the blocks histogramThreshold found for the same frame and roi; every pixel >=
// threshold_dn lies in them (the threshold is never below the floor), so only they are scanned.
// Without them the frame is scanned again.
BlobStatus findBlobs(const cv::Mat& gray, const cv::Rect& roi, int threshold_dn, int background_dn,
                     const BlobParams& params, BlobWorkspace& workspace, std::vector<Blob>& out,
                     const std::vector<BrightBlock>* bright_blocks = nullptr);

// Intensity-weighted centroid of blob `index` of `blobs` over its box grown by pad_px, weight =
// I - level_dn for the pixels above level_dn. A saturated LED core has a sharp edge, so the
// centroid of the pixels above the (high) threshold locks to the pixel grid by up to ~0.05 px; the
// smooth halo below the threshold carries the sub-pixel position.
// Only this blob's own pixels count: with a neighbour whose grown box overlaps (two LEDs 3-8 px
// apart, seen off axis), the sum runs over a disc about the current estimate that reaches no
// farther than the nearest-core boundary between them (ownsPixel), iterated so that the disc is
// centred on the blob: the neighbour's core never pulls the centre, and its tail hardly.
// Falls back to the blob's centroid if nothing is above level_dn.
cv::Point2d refineCentroid(const cv::Mat& gray, std::span<const Blob> blobs, int index,
                           int level_dn, int pad_px);

// Whether pixel (x, y) is nearer to the core edge of `self` than to that of `other`: distance to
// the centroid minus the radius, the nearest-core split of the halo two blobs share. Ties go to
// self.
bool ownsPixel(const Blob& self, const Blob& other, double x, double y);

}  // namespace irpos::vision
