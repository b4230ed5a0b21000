#include "irpos/vision/triplet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace irpos::vision {

std::string validate(const TripletParams& p) {
  std::ostringstream why;
  if (!(p.min_radius_px >= 0 && p.max_radius_px > p.min_radius_px)) {
    why << "need 0 <= min_radius_px < max_radius_px; ";
  }
  if (p.max_candidates < 3 || p.max_candidates > 64) why << "max_candidates must be 3..64; ";
  if (p.max_neighbour_rivals < 0) why << "max_neighbour_rivals must be >= 0; ";
  if (p.max_ranked < 0 || p.max_ranked > TripletResult::kRankedCapacity) {
    why << "max_ranked must be 0.." << TripletResult::kRankedCapacity << "; ";
  }
  if (!(p.max_elongation >= 1)) why << "max_elongation must be >= 1; ";
  if (p.shape_min_area_px < 1) why << "shape_min_area_px must be >= 1; ";
  if (!(p.max_radius_deviation > 0)) why << "max_radius_deviation must be > 0; ";
  if (!(p.close_range_gain >= 0)) why << "close_range_gain must be >= 0; ";
  if (!(p.outer_close_range_gain >= 0)) why << "outer_close_range_gain must be >= 0; ";
  if (!(p.min_middle_t >= 0 && p.max_middle_t <= 1 && p.min_middle_t < p.max_middle_t)) {
    why << "need 0 <= min_middle_t < max_middle_t <= 1; ";
  }
  if (!(p.max_middle_offset > 0)) why << "max_middle_offset must be > 0; ";
  if (!(p.swap_middle_t >= 0 && p.swap_middle_t < 0.5))
    why << "swap_middle_t must be in [0, 0.5); ";
  if (!(p.flux_weight >= 0 && p.tracking_weight >= 0)) why << "weights must be >= 0; ";
  if (!(p.tracking_gate > 0)) why << "tracking_gate must be > 0; ";
  if (!(p.ambiguity_margin >= 0 && p.rival_margin >= p.ambiguity_margin)) {
    why << "need 0 <= ambiguity_margin <= rival_margin; ";
  }
  return why.str();
}

std::optional<std::array<int, 3>> swappedLabelling(std::span<const Blob> blobs,
                                                   const std::array<int, 3>& abc,
                                                   double swap_middle_t) {
  if (swap_middle_t <= 0) return std::nullopt;
  const cv::Point2d a = blobs[abc[0]].centroid_px;
  const cv::Point2d ac = blobs[abc[2]].centroid_px - a;
  const double span2 = ac.dot(ac);
  if (span2 <= 0) return std::nullopt;
  const double t = (blobs[abc[1]].centroid_px - a).dot(ac) / span2;
  // B near C: the true order may be A C B (C the middle blob); B near A: B A C.
  if (t > 1.0 - swap_middle_t) return std::array<int, 3>{abc[0], abc[2], abc[1]};
  if (t < swap_middle_t) return std::array<int, 3>{abc[1], abc[0], abc[2]};
  return std::nullopt;
}

bool ledShaped(const Blob& b, const TripletParams& p) {
  if (!(b.radius_px >= p.min_radius_px && b.radius_px <= p.max_radius_px)) return false;
  return b.area_px < p.shape_min_area_px || b.elongation <= p.max_elongation;
}

namespace {

struct Scored {
  std::array<int, 3> abc;
  double score;
};

// Orders three points as A, B, C if they have the LEDs' shape; nullopt otherwise.
std::optional<std::array<int, 3>> orderAsLeds(std::span<const Blob> blobs, int i, int j, int k,
                                              const TripletParams& p) {
  const std::array<int, 3> ids{i, j, k};
  for (int middle = 0; middle < 3; ++middle) {
    const int b = ids[middle];
    int a = ids[(middle + 1) % 3];
    int c = ids[(middle + 2) % 3];
    const cv::Point2d pa = blobs[a].centroid_px;
    const cv::Point2d pc = blobs[c].centroid_px;
    const cv::Point2d ac = pc - pa;
    const double span2 = ac.dot(ac);
    if (span2 < p.min_span_px * p.min_span_px) continue;
    const cv::Point2d ab = blobs[b].centroid_px - pa;
    const double t = ab.dot(ac) / span2;
    if (t < p.min_middle_t || t > p.max_middle_t) continue;
    const double offset = std::abs(ac.cross(ab)) / std::sqrt(span2);
    if (offset > p.max_middle_offset * std::sqrt(span2)) continue;
    if (pa.x > pc.x) std::swap(a, c);
    return std::array<int, 3>{a, b, c};
  }
  return std::nullopt;
}

// The radius gates of the header: A and C alike, B alike or (near the camera) larger.
bool radiiFit(std::span<const Blob> blobs, const std::array<int, 3>& abc, const TripletParams& p,
              double focal_px) {
  const double ra = blobs[abc[0]].radius_px;
  const double rb = blobs[abc[1]].radius_px;
  const double rc = blobs[abc[2]].radius_px;
  const double r_ac = 0.5 * (ra + rc);
  const cv::Point2d ac = blobs[abc[2]].centroid_px - blobs[abc[0]].centroid_px;
  const double angular_size = std::sqrt(ac.dot(ac)) / focal_px;
  if (std::abs(ra - rc) >
      (p.max_radius_deviation + p.outer_close_range_gain * angular_size) * r_ac) {
    return false;
  }
  const double ratio = rb / r_ac;
  return ratio >= 1.0 / (1.0 + p.max_radius_deviation) &&
         ratio <= 1.0 + p.max_radius_deviation + p.close_range_gain * angular_size;
}

// The largest radius the gates allow blob `role` of abc to have, the other two as they are.
double largestAllowedRadius(std::span<const Blob> blobs, const std::array<int, 3>& abc, int role,
                            const TripletParams& p, double focal_px) {
  const cv::Point2d ac = blobs[abc[2]].centroid_px - blobs[abc[0]].centroid_px;
  const double angular_size = std::sqrt(ac.dot(ac)) / focal_px;
  if (role == 1) {
    const double r_ac = 0.5 * (blobs[abc[0]].radius_px + blobs[abc[2]].radius_px);
    return r_ac * (1.0 + p.max_radius_deviation + p.close_range_gain * angular_size);
  }
  // An outer LED: |ra - rc| <= k (ra + rc) / 2 gives r <= r_other (1 + k/2) / (1 - k/2); and B's
  // ratio bound r_b / r_ac >= 1 / (1 + dev) gives r <= 2 r_b (1 + dev) - r_other.
  const double k = p.max_radius_deviation + p.outer_close_range_gain * angular_size;
  const double r_other = blobs[abc[role == 0 ? 2 : 0]].radius_px;
  const double by_outer = k < 2.0 ? r_other * (1.0 + 0.5 * k) / (1.0 - 0.5 * k) : p.max_radius_px;
  const double by_b = 2.0 * blobs[abc[1]].radius_px * (1.0 + p.max_radius_deviation) - r_other;
  return std::min(by_outer, by_b);
}

int shared(const std::array<int, 3>& x, const std::array<int, 3>& y) {
  int n = 0;
  for (int i : x) n += static_cast<int>(std::find(y.begin(), y.end(), i) != y.end());
  return n;
}

}  // namespace

TripletResult selectTriplet(std::span<const Blob> blobs, const TripletParams& p, double focal_px,
                            const std::optional<std::array<cv::Point2d, 3>>& predicted) {
  TripletResult result;
  // Candidates: LED-sized blobs, the brightest max_candidates of them.
  std::array<int, 64> cand{};
  int n = 0;
  // Scratch that keeps its capacity from frame to frame (one per thread, as each pipeline runs on
  // one): no allocation per frame once the largest frame so far has been seen.
  thread_local std::vector<int> sized;
  thread_local std::vector<Scored> passed;
  sized.clear();
  passed.clear();
  for (int i = 0; i < static_cast<int>(blobs.size()); ++i) {
    if (ledShaped(blobs[i], p)) sized.push_back(i);
  }
  const int keep = std::min<int>(static_cast<int>(sized.size()), std::min(p.max_candidates, 64));
  std::partial_sort(sized.begin(), sized.begin() + keep, sized.end(),
                    [&](int a, int b) { return blobs[a].flux_dn > blobs[b].flux_dn; });
  for (int i = 0; i < keep; ++i) cand[n++] = sized[i];
  result.candidates = n;
  if (n < 3) return result;
  // The brightness term compares a triple with the brightest candidate of the LEDs' size band
  // (its own radii widened by 1 + max_radius_deviation): the look-alikes it is for, floor
  // reflections of the LEDs, are as large and dimmer. A sunlit window pane is no LED of that
  // range, however bright; measured against it, the LEDs lost to triples of panes.
  const double band = 1.0 + p.max_radius_deviation;
  const auto brightestOfSize = [&](double r_min, double r_max) {
    double brightest = 1e-9;
    for (int i = 0; i < n; ++i) {
      const Blob& b = blobs[cand[i]];
      if (b.radius_px * band >= r_min && b.radius_px <= r_max * band) {
        brightest = std::max(brightest, b.flux_dn);
      }
    }
    return brightest;
  };

  for (int x = 0; x < n; ++x) {
    for (int y = x + 1; y < n; ++y) {
      for (int z = y + 1; z < n; ++z) {
        const Blob& bx = blobs[cand[x]];
        const Blob& by = blobs[cand[y]];
        const Blob& bz = blobs[cand[z]];
        const double mean = (bx.radius_px + by.radius_px + bz.radius_px) / 3.0;
        const double dev = std::max({std::abs(bx.radius_px - mean), std::abs(by.radius_px - mean),
                                     std::abs(bz.radius_px - mean)}) /
                           mean;
        const auto abc = orderAsLeds(blobs, cand[x], cand[y], cand[z], p);
        if (!abc) continue;
        if (!radiiFit(blobs, *abc, p, focal_px)) continue;
        const double dimmest = std::max(std::min({bx.flux_dn, by.flux_dn, bz.flux_dn}), 1e-9);
        const double brightest =
            brightestOfSize(std::min({bx.radius_px, by.radius_px, bz.radius_px}),
                            std::max({bx.radius_px, by.radius_px, bz.radius_px}));
        double score = dev + p.flux_weight * std::log(brightest / dimmest);
        if (predicted) {
          const cv::Point2d ac = blobs[(*abc)[2]].centroid_px - blobs[(*abc)[0]].centroid_px;
          const double span = std::sqrt(ac.dot(ac));
          double dist = 0;
          for (int m = 0; m < 3; ++m) {
            const cv::Point2d d = blobs[(*abc)[m]].centroid_px - (*predicted)[m];
            dist += std::sqrt(d.dot(d)) / 3.0;
          }
          if (dist > p.tracking_gate * span) continue;
          score += p.tracking_weight * dist / span;
        }
        passed.push_back({*abc, score});
      }
    }
  }
  if (passed.empty()) {
    result.status = TripletStatus::NoMatch;
    return result;
  }
  std::sort(passed.begin(), passed.end(),
            [](const Scored& a, const Scored& b) { return a.score < b.score; });
  const int ranked_max = p.max_ranked > 0 ? std::min(p.max_ranked, TripletResult::kRankedCapacity)
                                          : TripletResult::kMaxRanked;
  for (const Scored& s : passed) {
    if (result.ranked_count == ranked_max) break;
    result.ranked[result.ranked_count++] = {s.abc, s.score};
  }
  result.passed = static_cast<int>(passed.size());
  if (result.passed > result.ranked_count) {
    result.first_unranked_score = passed[static_cast<std::size_t>(result.ranked_count)].score;
  }
  result.abc = result.ranked[0].abc;
  result.score = result.ranked[0].score;
  // A triple sharing two blobs with the best is the same LEDs with one blob swapped: whether that
  // is a rival is for the resection to say; here only clearly different triples count.
  bool rival = false;
  for (const Scored& s : passed) {
    if (s.score - result.score >= p.ambiguity_margin) break;
    rival = rival || shared(s.abc, result.abc) <= 1;
  }
  result.status = rival ? TripletStatus::Ambiguous : TripletStatus::Ok;
  return result;
}

std::vector<NeighbourTriple> neighbourTriples(std::span<const Blob> blobs,
                                              const std::array<int, 3>& abc, const TripletParams& p,
                                              double focal_px, std::size_t limit) {
  std::vector<NeighbourTriple> out;
  const int n = static_cast<int>(blobs.size());
  const cv::Point2d ac = blobs[abc[2]].centroid_px - blobs[abc[0]].centroid_px;
  // Only a blob the tracking search would take for the replaced LED moved (within tracking_gate
  // of its span): a look-alike beside that LED, not any blob that completes a triangle.
  const double reach = p.tracking_gate * std::sqrt(ac.dot(ac));
  for (int role = 0; role < 3 && out.size() < limit; ++role) {
    const int kept0 = abc[(role + 1) % 3];
    const int kept1 = abc[(role + 2) % 3];
    for (int k = 0; k < n && out.size() < limit; ++k) {
      if (k == abc[0] || k == abc[1] || k == abc[2]) continue;
      const Blob& b = blobs[k];
      const cv::Point2d off = b.centroid_px - blobs[abc[role]].centroid_px;
      if (off.dot(off) > reach * reach) continue;
      if (!(b.radius_px >= p.min_radius_px && b.radius_px <= p.max_radius_px)) continue;
      const auto order = orderAsLeds(blobs, kept0, kept1, k, p);
      if (!order) continue;
      if (radiiFit(blobs, *order, p, focal_px) && ledShaped(b, p)) {
        out.push_back({*order, abc[role], k, false});
        continue;
      }
      // Too large (or too elongated) for an LED there: a merged pair? Two blobs of at most the
      // largest allowed radius r merge into one of at most twice the area (their cores touch;
      // the bridge between them lies where both skirts are below the threshold alone), so
      // radius <= sqrt(2) r. The two kept blobs must fit each other as the gates say.
      const int role_k =
          static_cast<int>(std::find(order->begin(), order->end(), k) - order->begin());
      std::array<int, 3> probe = *order;
      const double r_max = largestAllowedRadius(blobs, probe, role_k, p, focal_px);
      if (b.radius_px <= r_max) continue;  // too small, or failing another way: not merged
      if (b.radius_px > std::sqrt(2.0) * r_max) continue;
      out.push_back({*order, abc[role], k, true});
    }
  }
  return out;
}

}  // namespace irpos::vision
