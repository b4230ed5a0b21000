// Stage 3: which three blobs are the LEDs, and which is A, B, C.
//
// Candidates are blobs whose radius is within [min_radius_px, max_radius_px]; of those the
// `max_candidates` brightest (by flux) are kept. Every triple of candidates is then tested:
//  - radius similarity, the paper's measure made scale-free: max |r_i - mean| / mean must be at
//    most max_radius_deviation;
//  - geometry: one blob (B) projects onto the segment between the other two (A, C) at a parameter
//    in [min_middle_t, max_middle_t], and lies at most max_middle_offset * |AC| off the line; A is
//    the outer blob with the smaller image x (camera roll within +-90 deg, as in the paper);
//    |AC| >= min_span_px.
// Score (lower wins) = radius deviation (the paper's criterion)
//                    + flux_weight * ln(brightest candidate flux / dimmest flux of the triple)
// so that dimmer look-alikes (floor reflections of the LEDs) lose against the LEDs, the brightest
// objects; with a prediction (tracking), + tracking_weight * mean distance to the predicted
// points / |AC|, and triples farther than tracking_gate * |AC| from it are not considered.
// If the runner-up is a different triple (sharing at most one blob) within ambiguity_margin of
// the best score, the result is Ambiguous rather than a guess.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>

#include "irpos/vision/blobs.hpp"

namespace irpos::vision {

struct TripletParams {
  double min_radius_px = 0.8;          // smaller blobs are noise or hot pixels
  double max_radius_px = 40.0;         // larger blobs are windows and lamps
  int max_candidates = 16;             // brightest candidates kept (C(16,3) = 560 triples)
  double max_radius_deviation = 0.35;  // max |r - mean| / mean within the triple
  double min_middle_t = 0.02;          // B's position along A->C, fraction of |AC|
  double max_middle_t = 0.98;
  double max_middle_offset = 0.5;      // B's distance from line AC, fraction of |AC|
  double min_span_px = 4.0;            // |AC| at least this, pixels
  double flux_weight = 0.2;            // weight of the brightness term in the score
  double ambiguity_margin = 0.02;      // runner-up score this close to the best: Ambiguous
  double tracking_weight = 1.0;        // weight of the distance to the prediction
  double tracking_gate = 0.5;          // max mean distance to the prediction, fraction of |AC|
};

std::string validate(const TripletParams& params);

enum class TripletStatus {
  Ok,           // abc holds the LEDs
  TooFewBlobs,  // fewer than three blobs of LED size
  NoMatch,      // no triple has the LEDs' radius similarity and geometry
  Ambiguous,    // two different triples fit about equally well
};

struct TripletResult {
  TripletStatus status = TripletStatus::TooFewBlobs;
  std::array<int, 3> abc{-1, -1, -1};  // indices into the blob list of A, B, C (when Ok)
  double score = 0;                    // score of the chosen triple
  int candidates = 0;                  // blobs of LED size considered
};

// predicted_px: expected image positions of A, B, C (e.g. the last fix's), for tracking.
TripletResult selectTriplet(std::span<const Blob> blobs, const TripletParams& params,
                            const std::optional<std::array<cv::Point2d, 3>>& predicted_px);

}  // namespace irpos::vision
