// Stage 3: which three blobs are the LEDs, and which is A, B, C.
//
// Candidates are blobs whose radius is within [min_radius_px, max_radius_px]; of those the
// `max_candidates` brightest (by flux) are kept. Every triple of candidates is then tested:
//  - radius similarity, the paper's criterion made scale-free: the outer blobs A and C differ by at
//    most max_radius_deviation relative to their mean r_AC. The front LED B is nearer to the camera
//    than A and C, and at close range much nearer (0.5 m vs 1.1 m at 1 m range), so its blob can
//    be larger: r_B / r_AC must lie in [1 / (1 + max_radius_deviation),
//    1 + max_radius_deviation + close_range_gain * |AC| / focal_px]; |AC| / focal_px is the
//    triangle's angular size, which is what makes B relatively near;
//  - geometry: one blob (B) projects onto the segment between the other two (A, C) at a parameter
//    in [min_middle_t, max_middle_t], and lies at most max_middle_offset * |AC| off the line; A is
//    the outer blob with the smaller image x (camera roll within +-90 deg, as in the paper);
//    |AC| >= min_span_px.
// Score (lower wins) = max |r_i - mean| / mean over the three (the paper's criterion)
//                    + flux_weight * ln(brightest flux / dimmest flux of the triple)
// so that dimmer look-alikes (floor reflections of the LEDs) lose against the LEDs, the brightest
// objects of their size: "brightest" is the brightest candidate whose radius lies within the
// triple's radii widened by 1 + max_radius_deviation (a sunlit pane three times an LED's size
// outshines it at any range and says nothing about it); with a prediction (tracking), +
// tracking_weight * mean distance to the predicted points / |AC|, and triples farther than
// tracking_gate * |AC| from it are not considered. If the runner-up is a different triple (sharing
// at most one blob) within ambiguity_margin of the best score, the result is Ambiguous rather than
// a guess. The best triples are also returned ranked, so that a later stage (resection and
// plausibility) can rule rivals out.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "irpos/vision/blobs.hpp"

namespace irpos::vision {

struct TripletParams {
  double min_radius_px = 0.8;   // smaller blobs are noise or hot pixels
  double max_radius_px = 40.0;  // larger blobs are windows and lamps
  // Roundness (ledShaped): an LED blob is a disc, an ellipse under astigmatism or a short streak
  // under motion blur; a window pane is a rectangle, a merged LED pair two touching discs
  // (elongation 2.2). Blobs of at least shape_min_area_px pixels (smaller ones are too coarse to
  // have a shape) with Blob::elongation above max_elongation are not LED candidates.
  double max_elongation = 4.0;
  int shape_min_area_px = 9;
  // The brightest candidates kept: C(40, 3) = 9880 triples at most, only in frames with that many
  // LED-shaped blobs (a sunlit window and its floor image give 30-40; with 16 the LEDs, dimmer
  // than the panes, were cut before any triple was tested).
  int max_candidates = 40;
  double max_radius_deviation = 0.35;  // max |r_A - r_C| / r_AC (see above)
  double close_range_gain = 2.0;       // how much larger B may be per unit |AC| / focal_px
  // How much more A and C may differ per unit |AC| / focal_px: seen from near and off the axis,
  // one outer LED is much nearer than the other (0.65 vs 1.35 m at 1 m range, 45 deg), and its
  // blob up to 1.7x larger, while |AC| / focal_px is then 0.7.
  double outer_close_range_gain = 0.7;
  double min_middle_t = 0.02;  // B's position along A->C, fraction of |AC|
  double max_middle_t = 0.98;
  double max_middle_offset = 0.5;  // B's distance from line AC, fraction of |AC|
  // B this close to an end of AC (t below swap_middle_t or above 1 - swap_middle_t; level views
  // more than atan(1 - 2 swap_middle_t) = 39 deg off the tripod's axis): the labelling with B
  // and that neighbour swapped (B just outside AC, as the paper's geometry does not allow but a
  // view from beyond 45 deg gives) is resected too, and a plausible other pose makes the frame
  // Ambiguous unless the photometry decides (swappedLabelling). Every such mix-up on the
  // simulator had t < 0.07 or > 0.93. 0: never.
  double swap_middle_t = 0.1;
  double min_span_px = 4.0;        // |AC| at least this, pixels
  double flux_weight = 0.2;        // weight of the brightness term in the score
  double ambiguity_margin = 0.02;  // runner-up score this close to the best: Ambiguous
  double rival_margin = 0.15;      // triples this close to the best are resected as rivals
  // Every rival resected (opt-in): 0 (default) ranks TripletResult::kMaxRanked triples and
  // chooses among the plausible ones of those. 1..TripletResult::kRankedCapacity: once a triple
  // has given a plausible pose, its rivals (within rival_margin) are resected down to this rank,
  // and a frame whose rivals go on beyond it gives no fix (Ambiguous). 128 removes the simulator's
  // last wrong fixes of window_panes but halves the sunny lab's valid fixes with the attitude on
  // the independent renderer (docs/vision.md, "Rivals"; docs/accuracy.md).
  int max_ranked = 0;
  // Neighbour rivals (Pipeline, docs/vision.md "Neighbour rivals"): after a search of the whole
  // frame has chosen a triple, up to this many triples sharing two of its blobs
  // (neighbourTriples) are resected whatever their rank; another plausible pose among them makes
  // the frame Ambiguous. 0: off.
  int max_neighbour_rivals = 128;
  double tracking_weight = 1.0;  // weight of the distance to the prediction
  double tracking_gate = 0.5;    // max mean distance to the prediction, fraction of |AC|

  bool operator==(const TripletParams&) const = default;
};

std::string validate(const TripletParams& params);

// The other labelling of the triple abc when B lies within swap_middle_t of A or C along AC:
// {B, A, C} or {A, C, B} (then the new A is left of the new C, B just outside). nullopt otherwise.
std::optional<std::array<int, 3>> swappedLabelling(std::span<const Blob> blobs,
                                                   const std::array<int, 3>& abc,
                                                   double swap_middle_t);

// Whether a blob's size and shape can be an LED's (radius bounds, roundness; see above).
bool ledShaped(const Blob& blob, const TripletParams& params);

enum class TripletStatus {
  Ok,           // abc holds the LEDs
  TooFewBlobs,  // fewer than three blobs of LED size
  NoMatch,      // no triple has the LEDs' radius similarity and geometry
  Ambiguous,    // two different triples fit about equally well
};

struct RankedTriple {
  std::array<int, 3> abc{-1, -1, -1};  // indices into the blob list of A, B, C
  double score = 0;                    // lower is better
};

struct TripletResult {
  TripletStatus status = TripletStatus::TooFewBlobs;
  std::array<int, 3> abc{-1, -1, -1};  // the best triple, A, B, C (when Ok or Ambiguous)
  double score = 0;                    // its score
  int candidates = 0;                  // blobs of LED size considered
  // The best triples, best first (ranked[0] is abc).
  // Resected while none has given a plausible pose: the first kMaxRanked. 24: more let more of a
  // sunlit window's pane triples be resected, and on the independent renderer's frames more of
  // them passed as wrong fixes (docs/accuracy.md).
  static constexpr int kMaxRanked = 24;
  // Once one is plausible, its rivals (within TripletParams::rival_margin of it) are resected on
  // down the list, up to TripletParams::max_ranked (at most kRankedCapacity): a pane grid gives
  // hundreds of triples as good as the LEDs', and a rival never resected cannot make the frame
  // Ambiguous (docs/vision.md, "Rivals").
  static constexpr int kRankedCapacity = 128;
  std::array<RankedTriple, kRankedCapacity> ranked{};
  int ranked_count = 0;
  // Triples that passed the radius and geometry tests, ranked or not (ranked_count <= passed).
  int passed = 0;
  // The score of the best triple that passed but was not ranked (when passed > ranked_count):
  // within TripletParams::rival_margin of a chosen triple's, a rival nobody resected.
  double first_unranked_score = 0;
};

// A triple that shares two blobs with a chosen one (docs/vision.md, "Neighbour rivals").
struct NeighbourTriple {
  std::array<int, 3> abc{-1, -1, -1};  // indices into the blob list of A, B, C
  int replaced = -1;  // the blob of the chosen triple this one leaves out (index into the list)
  int added = -1;     // the blob it takes in that one's place (index into the list)
  // The swapped-in blob is too large for that LED by the radius gates, but no larger than two
  // sources of the largest size the gates allow merged into one blob (area at most twice that
  // size's): the LED may be inside it, unresolved from a neighbour.
  bool merged = false;
};

// Every triple of the LEDs' geometry (the gates of selectTriplet) that keeps two blobs of abc and
// takes another blob of the list for the third: a candidate-sized blob that passes the radius
// gates, or one that is too large for them only as a merged pair would be (NeighbourTriple::
// merged; blobs beyond max_radius_px stay out). Without the brightness ranking of selectTriplet:
// a neighbour ranked below the rival margin is still a rival. At most `limit` are returned.
std::vector<NeighbourTriple> neighbourTriples(std::span<const Blob> blobs,
                                              const std::array<int, 3>& abc,
                                              const TripletParams& params, double focal_px,
                                              std::size_t limit);

// predicted_px: expected image positions of A, B, C (e.g. the last fix's), for tracking.
// focal_px: the camera's focal length, pixels (for the angular size of the triangle).
TripletResult selectTriplet(std::span<const Blob> blobs, const TripletParams& params,
                            double focal_px,
                            const std::optional<std::array<cv::Point2d, 3>>& predicted_px);

}  // namespace irpos::vision
