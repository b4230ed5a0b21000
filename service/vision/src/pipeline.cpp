#include "irpos/vision/pipeline.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "pipeline_detail.hpp"

namespace irpos::vision {
namespace {

using detail::Clock;
using detail::microsSince;
using detail::rejected;
using detail::RivalKind;
using detail::rivalKind;

// How far around a blob's box the centroid refinement looks, pixels.
constexpr int kHaloPadPx = 3;

// Whether two triples are the same three blobs, in any order.
bool sameBlobs(std::array<int, 3> a, std::array<int, 3> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

}  // namespace

Pipeline::Pipeline(VisionConfig config) : config_(std::move(config)) {
  if (const std::string why = validate(config_); !why.empty()) {
    throw std::invalid_argument("invalid vision configuration:\n" + why);
  }
  tripod_from_world_ = config_.world_from_tripod.inverse();
}

void Pipeline::reset() {
  last_.reset();
  candidate_.reset();
  tracked_since_audit_ = 0;
  ambiguity_.reset();
}

std::optional<Fix> Pipeline::recentFix(std::int64_t stamp_ns) const {
  if (!lastFixRecent(stamp_ns)) return std::nullopt;
  return last_->fix;
}

void Pipeline::continueFrom(const Fix& fix, std::uint64_t frames_since, double image_step_px) {
  // A track of one fix (track_frames 1): nothing is learned from it until the track has been
  // confirmed by its own frames (confidentToLearnFrom).
  last_ = Last{fix, tripod_from_world_ * fix.position_m, frames_since, 1, image_step_px};
  candidate_.reset();
  tracked_since_audit_ = 0;
}

std::optional<AttitudeObservation> Pipeline::currentAttitude(const FrameInfo& info) const {
  const std::optional<AttitudeObservation>& a = info.attitude ? info.attitude : attitude_;
  if (a && attitudeCurrent(*a, info.stamp_ns, config_.orientation)) return a;
  return std::nullopt;
}

std::optional<AttitudeObservation> Pipeline::alignedAttitude(const FrameInfo& info) const {
  auto a = currentAttitude(info);
  if (a && alignment_.ready(config_.orientation)) a = alignment_.correct(*a);
  return a;
}

Fix Pipeline::process(const cv::Mat& frame, const FrameInfo& info) {
  const auto t0 = Clock::now();
  frame_attitude_ = currentAttitude(info);
  Fix fix;
  fix.sequence = info.sequence;
  fix.stamp_ns = info.stamp_ns;
  blobs_.clear();
  const cv::Mat* gray = &frame;
  if (frame.empty()) {
    fix = rejected(fix, FixStatus::BadInput, "empty frame");
  } else if (frame.depth() != CV_8U) {
    fix = rejected(fix, FixStatus::BadInput, "frame is not 8-bit");
  } else if (frame.cols != config_.camera.width_px || frame.rows != config_.camera.height_px) {
    fix = rejected(fix, FixStatus::BadInput, "frame size differs from the calibration's");
  } else if (frame.channels() == 3 || frame.channels() == 4) {
    cv::cvtColor(frame, gray_, frame.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    gray = &gray_;
  } else if (frame.channels() != 1) {
    fix = rejected(fix, FixStatus::BadInput, "frame has an unsupported channel count");
  }
  if (fix.status != FixStatus::BadInput) {
    std::optional<Fix> found;
    if (config_.tracking.enabled && lastFixRecent(info.stamp_ns)) {
      const auto& pts = last_->fix.image_points_px;
      const auto [x0, x1] = std::minmax({pts[0].x, pts[1].x, pts[2].x});
      const auto [y0, y1] = std::minmax({pts[0].y, pts[1].y, pts[2].y});
      const double m = std::max(config_.tracking.margin_px,
                                config_.tracking.margin_span_fraction * cv::norm(pts[2] - pts[0]));
      const cv::Rect roi(cv::Point(static_cast<int>(x0 - m), static_cast<int>(y0 - m)),
                         cv::Point(static_cast<int>(x1 + m) + 1, static_cast<int>(y1 + m) + 1));
      Fix tracked = locate(*gray, roi, true, info);
      if (tracked.valid()) found = auditTrack(*gray, tracked, info);
    }
    fix = found ? *found : locate(*gray, cv::Rect(0, 0, gray->cols, gray->rows), false, info);
    holdAmbiguity(fix);
  }
  admitToTrack(fix);
  fix.timings.total_us = microsSince(t0);
  return fix;
}

void Pipeline::holdAmbiguity(Fix& fix) {
  if (fix.status == FixStatus::Ambiguous && rival_ambiguous_) {
    ambiguity_.remember(fix.stamp_ns, ambiguous_poses_, config_.rivals);
    return;
  }
  // Only a pose that is not the track published since the latest ambiguous frame can be held.
  if (!fix.valid() || continuesTrackSinceAmbiguity(fix)) return;
  if (ambiguity_.holds({fix.position_m, fix.position_sigma_m, fix.range_m}, fix.stamp_ns,
                       config_.plausibility.max_speed_mps, config_.rivals)) {
    // Two explanations of the scene a moment ago, one left: an LED of the true triple may be
    // hidden now (the look-alike then stands in for it), or the look-alike may be. The frame
    // cannot tell which, so no fix until the memory lapses (FINDINGS.md F7). A pose that none of
    // them can have become (out of their reach since) is not one of them left: not held.
    fix = rejected(fix, FixStatus::Ambiguous,
                   "a rival pose of a recent ambiguous frame is out of view: which was right "
                   "cannot be known");
  } else if (ambiguityRemembered(ambiguity_.latestNs(), fix.stamp_ns, config_.rivals)) {
    // Released by the reach alone: being none of the explanations is no evidence of being the
    // LEDs, so it is a new track to confirm (admitToTrack), as after a loss.
    new_track_ = true;
  }
}

bool Pipeline::continuesTrackSinceAmbiguity(const Fix& fix) const {
  // The last fix was published after the latest ambiguous frame (so it was out of reach of every
  // explanation remembered then), and this pose continues it within the motion bound: the same
  // track moved on, not one of those explanations. Without this, the reach of an explanation,
  // growing at max_speed_mps, would catch up with the track a few tenths of a second later and
  // hold it (occlusion_flight: a look-alike 4.6 m off caught the LEDs' track after 0.37 s).
  const auto latest = ambiguity_.latestNs();
  return latest && last_ && last_->fix.stamp_ns > *latest && !new_track_ &&
         lastFixRecent(fix.stamp_ns) &&
         relateToTrack(fix.position_m, fix.stamp_ns, fix.position_sigma_m,
                       PreviousFix{last_->fix.position_m, last_->fix.stamp_ns},
                       config_.plausibility) == TrackRelation::Continues;
}

std::optional<Fix> Pipeline::auditTrack(const cv::Mat& gray, const Fix& tracked,
                                        const FrameInfo& info) {
  const int every = config_.tracking.audit_every_frames;
  if (every <= 0 || ++tracked_since_audit_ < every) return tracked;
  tracked_since_audit_ = 0;
  // The search within the window sees only the track's own blobs; the whole frame shows its
  // rivals. Save the flags the tracked locate() set: admitToTrack needs them.
  const bool new_track = new_track_;
  const bool attitude_confirmed = attitude_confirmed_;
  const std::vector<Blob> tracked_blobs = blobs_;
  const cv::Rect tracked_roi = search_roi_;
  const Fix full = locate(gray, cv::Rect(0, 0, gray.cols, gray.rows), false, info);
  const bool same = full.valid() &&
                    samePose(full.position_m, tracked.position_m, tracked.range_m, config_.rivals);
  if (same) {
    new_track_ = new_track;
    attitude_confirmed_ = attitude_confirmed;
    blobs_ = tracked_blobs;
    search_roi_ = tracked_roi;
    return tracked;
  }
  // Not confirmed by the whole frame: drop the track; this frame gives no fix (the full search's
  // answer, or AMBIGUOUS when it found another pose), the next frames start afresh.
  last_.reset();
  candidate_.reset();
  new_track_ = false;
  attitude_confirmed_ = false;
  if (full.valid()) {
    return rejected(full, FixStatus::Ambiguous, "the full-frame search disagrees with the track");
  }
  return full;
}

void Pipeline::admitToTrack(Fix& fix) {
  if (fix.valid() && new_track_ && !attitude_confirmed_) {
    // After a loss, a pose away from the old track is a new track: published once confirmed.
    if (!confirmNewTrack(candidate_, fix.position_m, fix.stamp_ns, fix.position_sigma_m,
                         config_.plausibility)) {
      fix = rejected(fix, FixStatus::Implausible, "new track not confirmed yet");
    }
  }
  if (fix.valid()) {
    // new_track_ is false for a pose that continues the last fix (and for the first fix).
    const bool continues = last_ && !new_track_;
    const int track_frames = continues ? last_->track_frames + 1 : 1;
    // The image motion per frame since the last fix of the track: the longest motion blur the
    // shape check allows (an exposure is never longer than the frame interval).
    double image_step_px = 0;
    if (continues) {
      for (std::size_t i = 0; i < 3; ++i) {
        image_step_px = std::max(image_step_px,
                                 cv::norm(fix.image_points_px[i] - last_->fix.image_points_px[i]));
      }
      image_step_px /= static_cast<double>(last_->frames_since + 1);
    }
    last_ = Last{fix, tripod_from_world_ * fix.position_m, 0, track_frames, image_step_px};
    candidate_.reset();
    if (confidentToLearnFrom(*last_)) {
      learnPhotometry(*last_);
      learnStrays(*last_);
    }
  } else if (last_) {
    ++last_->frames_since;
  }
}

Fix Pipeline::locate(const cv::Mat& gray, const cv::Rect& roi, bool tracking,
                     const FrameInfo& info) {
  Fix f;
  f.sequence = info.sequence;
  f.stamp_ns = info.stamp_ns;
  f.tracking = tracking;
  new_track_ = false;
  attitude_confirmed_ = false;
  rival_ambiguous_ = false;
  ambiguous_poses_.clear();
  search_roi_ = roi;
  const auto& cfg = config_;

  detail::StageClock clock;
  const bool recent = lastFixRecent(info.stamp_ns);
  // The whole frame without a tracking prediction: the same for every LED set of a site.
  SharedSearch* const share = shared_ != nullptr && shared_->frame != 0 && !tracking &&
                                      roi == cv::Rect(0, 0, gray.cols, gray.rows)
                                  ? shared_
                                  : nullptr;
  ThresholdResult th;
  BlobStatus bs = BlobStatus::Ok;
  TripletResult tr;
  const bool shared_frame = share != nullptr && share->filled_for == share->frame;
  if (shared_frame) {
    // Another set's Pipeline searched this frame already: its threshold and blobs, at no cost.
    th = share->threshold;
    bs = share->blob_status;
    if (share->searched_blobs) blobs_ = share->blobs;
  } else {
    th = histogramThreshold(gray, roi, cfg.threshold, &bright_blocks_);
    f.timings.threshold_us = clock.lap();
    if (th.status == ThresholdStatus::Ok) {
      bs = findBlobs(gray, roi, th.threshold_dn, th.background_dn, cfg.blobs, workspace_, blobs_,
                     &bright_blocks_);
      f.timings.blobs_us = clock.lap();
    }
    if (share != nullptr) {
      share->filled_for = share->frame;
      share->threshold = th;
      share->searched_blobs = th.status == ThresholdStatus::Ok;
      share->blob_status = bs;
      if (share->searched_blobs) share->blobs = blobs_;
      share->ranked.clear();
    }
  }
  if (th.status == ThresholdStatus::Ok && bs != BlobStatus::TooMany) {
    // The ranked triples: those of a set with the same gates if one ranked this frame already
    // (the same geometry), else selected here (and left for the sets of these gates).
    const SharedSearch::Ranked* done = nullptr;
    if (share != nullptr) {
      for (const auto& r : share->ranked) {
        if (r.params == cfg.triplet) done = &r;
      }
    }
    if (done != nullptr) {
      tr = done->triplets;
    } else {
      std::optional<std::array<cv::Point2d, 3>> predicted;
      if (recent && tracking) predicted = last_->fix.image_points_px;
      tr = selectTriplet(blobs_, cfg.triplet, cfg.camera.fx_px, predicted);
      f.timings.triplet_us = clock.lap();
      if (share != nullptr) share->ranked.push_back({cfg.triplet, tr});
    }
  }
  f.threshold_dn = th.threshold_dn;
  f.background_dn = th.background_dn;
  if (th.status == ThresholdStatus::Saturated) {
    return rejected(f, FixStatus::Saturated, "frame is mostly saturated");
  }
  if (th.status == ThresholdStatus::NoBrightPeak) {
    return rejected(f, FixStatus::NoLeds, "no bright peak in the histogram");
  }
  f.blob_count = static_cast<int>(blobs_.size());
  if (bs == BlobStatus::TooMany) {
    return rejected(f, FixStatus::TooManyBlobs, "too many bright regions");
  }
  if (tr.status == TripletStatus::TooFewBlobs) {
    return rejected(f, FixStatus::NoTriplet, "fewer than three LED-sized blobs");
  }
  if (tr.status == TripletStatus::NoMatch) {
    return rejected(f, FixStatus::NoTriplet, "no three blobs with the LEDs' size and geometry");
  }

  // Resect the best triple. Rivals are resected too while no triple has given a plausible pose,
  // or when they score within rival_margin of the best plausible one; then the evidence decides
  // (resolveRivals). A triple whose floor reflection is seen where its pose predicts it is the
  // LEDs (see VisionConfig::led_height_above_floor_m).
  constexpr int kMax = TripletResult::kMaxRanked;
  const int halo_level =
      th.background_dn + static_cast<int>(std::lround(cfg.centroid_halo_fraction *
                                                      (th.threshold_dn - th.background_dn)));
  const std::optional<AttitudeObservation> attitude = alignedAttitude(info);
  std::array<Fix, kMax> plausible;
  std::array<RivalEvidence, kMax> evidence;
  // The blobs each plausible pose was resected from.
  std::array<std::array<int, 3>, kMax> blobs_of{};
  int n_plausible = 0;
  std::optional<Fix> first_failure;
  std::optional<int> mirrored;
  // The first RivalKind::Photometric pose: no fix, but a rival of the chosen one (rivalKind).
  std::optional<Fix> photometric_rival;
  StageTimings spent = f.timings;
  // A blob's refined centre depends on the frame and its blobs only: computed once per frame
  // (on distractors frames dozens of rival triples share a handful of blobs).
  std::vector<std::optional<cv::Point2d>> refined(blobs_.size());
  const auto centreOf = [&](int blob) {
    std::optional<cv::Point2d>& c = refined[static_cast<std::size_t>(blob)];
    if (!c) {
      c = cfg.centroid_halo_fraction > 0
              ? refineCentroid(gray, blobs_, blob, halo_level, kHaloPadPx)
              : blobs_[static_cast<std::size_t>(blob)].centroid_px;
    }
    return *c;
  };
  // Blobs abc taken as A, B, C: their radii and (refined) centres, not yet resected.
  const auto candidateFix = [&](const std::array<int, 3>& abc) {
    Fix x = f;
    for (int i = 0; i < 3; ++i) {
      x.blob_radius_px[i] = blobs_[abc[i]].radius_px;
      x.blob_area_cov_px2[i] = blobs_[abc[i]].area_cov_px2;
      x.image_points_px[i] = centreOf(abc[i]);
    }
    return x;
  };
  bool rivals_complete = false;  // every triple within rival_margin of the best was resected
  for (int r = 0; r < tr.ranked_count; ++r) {
    const RankedTriple& cand = tr.ranked[r];
    if (n_plausible > 0 && cand.score - evidence[0].cost >= cfg.triplet.rival_margin) {
      rivals_complete = true;
      break;
    }
    // Beyond the first kMaxRanked only the rivals of a plausible pose are resected (max_ranked).
    if (n_plausible == 0 && r >= TripletResult::kMaxRanked) break;
    Fix c = candidateFix(cand.abc);
    bool marginal = false;
    const bool only_photometry = solveTriple(c, recent, attitude, &marginal);
    // A pose that contradicts the map of static sources is no fix, but it still explains the
    // frame as well as the others: a rival, so that it cannot leave a look-alike alone to win.
    if (c.valid()) {
      if (const auto why = strayContradiction(c, cand.abc)) {
        c = rejected(c, FixStatus::Implausible, *why);
        marginal = true;
      }
    }
    const RivalKind kind = rivalKind(c, marginal, only_photometry, attitude.has_value());
    if (kind == RivalKind::Photometric && !photometric_rival) photometric_rival = c;
    spent.undistort_us += c.timings.undistort_us;
    spent.resection_us += c.timings.resection_us;
    spent.pose_us += c.timings.pose_us;
    spent.plausibility_us += c.timings.plausibility_us;
    if (kind != RivalKind::Pose) {
      if (!first_failure) first_failure = c;
      continue;
    }
    // A plausible pose joins the rivals; its floor reflection, where it is in view, confirms a
    // triple beyond doubt (no need to look at further rivals).
    const auto admit = [&](const Fix& x, const std::array<int, 3>& abc) {
      RivalEvidence& e = evidence[n_plausible];
      e.position_m = x.position_m;
      e.range_m = x.range_m;
      e.cost = cand.score;
      e.agrees_with_attitude = attitude.has_value();  // solveTriple rejected any disagreement
      e.publishable = x.valid();                      // else outside the aligned gate only
      e.agrees_with_track =
          recent && relateToTrack(x.position_m, x.stamp_ns, x.position_sigma_m,
                                  PreviousFix{last_->fix.position_m, last_->fix.stamp_ns},
                                  cfg.plausibility) == TrackRelation::Continues;
      blobs_of[n_plausible] = abc;
      plausible[n_plausible++] = x;
      if (x.valid() && (mirrorConfirmed(x, abc) || otherSetConfirmed(x, abc))) {
        mirrored = n_plausible - 1;
      }
      return mirrored.has_value() || n_plausible == kMax;
    };
    const auto swapped = swappedLabelling(blobs_, cand.abc, cfg.triplet.swap_middle_t);
    std::optional<Fix> rival;  // the same blobs in the other image order, if plausible too
    if (swapped) {
      // Seen far off the tripod's axis, B lies next to A or C in the image and the true order
      // may be A C B (or B A C): the same blobs, labelled the other way, are a rival pose.
      Fix x = candidateFix(*swapped);
      solveTriple(x, recent, attitude);
      spent.resection_us += x.timings.resection_us;
      bool contradicted = false;
      if (x.valid()) {
        if (const auto why = strayContradiction(x, *swapped)) {
          x = rejected(x, FixStatus::Implausible, *why);
          contradicted = true;
        }
      }
      if ((x.valid() || contradicted) &&
          !samePose(x.position_m, c.position_m, c.range_m, cfg.rivals)) {
        rival = x;
      }
    }
    if (rival) {
      // The learned photometry may tell: each labelling predicts other LED distances, so other
      // blob sizes. Otherwise both stay rivals (AMBIGUOUS unless a reflection confirms one).
      const auto chi2 = [&](const Fix& x) {
        return photometricChi2(sightingsOf(tripod_from_world_ * x.position_m, cfg.leds.imageOrder(),
                                           x.blob_radius_px, cfg.photometry.led_axis_tripod),
                               photometry_, cfg.photometry);
      };
      const auto kept = chi2(c), other = chi2(*rival);
      const double decisive = cfg.photometry.decisive_chi2;
      if (kept && other && *other + decisive <= *kept) {
        c = *rival;
        rival.reset();
        if (admit(c, *swapped)) break;
        continue;
      }
      if (kept && other && *kept + decisive <= *other) rival.reset();
    }
    if (admit(c, cand.abc)) break;
    if (rival && admit(*rival, *swapped)) break;
  }
  if (n_plausible == 0) {
    first_failure->timings = spent;
    return *first_failure;
  }
  // Every plausible pose of the frame, as the ambiguity memory keeps them.
  const auto rememberPlausible = [&] {
    for (int i = 0; i < n_plausible; ++i) {
      ambiguous_poses_.push_back(
          {plausible[i].position_m, plausible[i].position_sigma_m, plausible[i].range_m});
    }
  };
  int chosen_index = mirrored.value_or(-1);
  if (!mirrored) {
    const RivalChoice choice = resolveRivals(
        std::span(evidence.data(), static_cast<std::size_t>(n_plausible)), cfg.rivals);
    if (choice.index < 0) {
      // Only poses outside the aligned attitude gate: no fix (the best of them says why), and
      // AMBIGUOUS, remembered, if they are two explanations of the frame, as they were under
      // the raw attitude's floor alone.
      plausible[0].timings = spent;
      for (int i = 1; i < n_plausible; ++i) {
        if (!samePose(plausible[i].position_m, plausible[0].position_m, plausible[0].range_m,
                      cfg.rivals) &&
            !sameBlobs(blobs_of[i], blobs_of[0])) {
          rival_ambiguous_ = true;
          rememberPlausible();
          return rejected(plausible[0], FixStatus::Ambiguous,
                          "two triples of blobs give plausible poses");
        }
      }
      return plausible[0];
    }
    if (choice.ambiguous) {
      // Remembered only when a rival explains the frame with other blobs: the same blobs in the
      // other image order stop being a rival by geometry alone (B moves away from A or C), not
      // because a blob vanished. (A look-alike rejected for its sizes, below, is not remembered:
      // its pose failed a check, so the two were not equally supported.)
      for (int i = 0; i < n_plausible; ++i) {
        rival_ambiguous_ = rival_ambiguous_ ||
                           (!samePose(plausible[i].position_m, plausible[choice.index].position_m,
                                      plausible[choice.index].range_m, cfg.rivals) &&
                            !sameBlobs(blobs_of[i], blobs_of[choice.index]));
      }
      if (rival_ambiguous_) rememberPlausible();
      plausible[choice.index].timings = spent;
      return rejected(plausible[choice.index], FixStatus::Ambiguous,
                      "two triples of blobs give plausible poses");
    }
    chosen_index = choice.index;
    const Fix& best = plausible[chosen_index];
    if (photometric_rival &&
        !samePose(photometric_rival->position_m, best.position_m, best.range_m, cfg.rivals)) {
      plausible[chosen_index].timings = spent;
      return rejected(plausible[chosen_index], FixStatus::Ambiguous,
                      "a look-alike triple, rejected only for its blob sizes, is a rival");
    }
  }
  // With TripletParams::max_ranked set: the ranked list ended before the rival margin did, so
  // triples that score as well as the chosen one were never resected and nothing says they are not
  // the LEDs (window_panes, seed 7: one LED and two panes chosen while the LEDs' own triple ranked
  // below the 24th of ~500 pane triples; 4 wrong fixes with the attitude). No fix rather than a
  // choice among the rivals that happened to be ranked.
  rivals_complete = rivals_complete || tr.passed <= tr.ranked_count ||
                    tr.first_unranked_score - evidence[0].cost >= cfg.triplet.rival_margin;
  if (cfg.triplet.max_ranked > 0 && !mirrored && !rivals_complete) {
    plausible[chosen_index].timings = spent;
    return rejected(plausible[chosen_index], FixStatus::Ambiguous,
                    "more look-alike triples than are resected score as well as the best");
  }
  // A search of the whole frame ranks triples by radius and brightness only, and stops at the
  // rival margin: a triple that shares two blobs with the chosen one ranks far below it when a
  // lamp outshines the LED it holds (stray_leds_static, seed 7, 2 m: the LEDs' own triple 34th of
  // 54), or is no candidate when that LED merged with a stray. Each is resected here; another
  // plausible pose among them is a second explanation of the frame (docs/vision.md,
  // "Neighbour rivals"). The tracking window is audited by such a search every few frames.
  if (!tracking && !mirrored) {
    const auto t_neighbours = Clock::now();
    AmbiguityMemory::Explanation neighbour;
    const auto why = neighbourRival(plausible[chosen_index], blobs_of[chosen_index], recent,
                                    attitude, candidateFix, &neighbour);
    spent.plausibility_us += microsSince(t_neighbours);
    if (why) {
      rival_ambiguous_ = true;
      rememberPlausible();
      ambiguous_poses_.push_back(neighbour);
      plausible[chosen_index].timings = spent;
      return rejected(plausible[chosen_index], FixStatus::Ambiguous, *why);
    }
  }
  Fix& chosen = plausible[chosen_index];
  chosen.timings = spent;
  attitude_confirmed_ = attitude.has_value();
  // The motion check comes last, on the chosen pose only: were it applied to every rival, a
  // correct pose after a jump would be dropped as too fast and a wrong triple near the old
  // position kept. After a loss longer than loss_timeout_s the bound stops growing, and a pose
  // elsewhere is a new track (admitToTrack confirms it).
  if (last_) {
    const auto t_motion = Clock::now();
    const TrackRelation relation =
        relateToTrack(chosen.position_m, chosen.stamp_ns, chosen.position_sigma_m,
                      PreviousFix{last_->fix.position_m, last_->fix.stamp_ns}, cfg.plausibility);
    chosen.timings.plausibility_us += microsSince(t_motion);
    if (relation == TrackRelation::TooFast) {
      return rejected(chosen, FixStatus::Implausible,
                      "moved faster than max_speed_mps since the last fix");
    }
    new_track_ = relation == TrackRelation::NewTrack;
  }
  return chosen;
}

bool Pipeline::confidentToLearnFrom(const Last& last) const {
  // A track the full-frame audit has confirmed (see PhotometricParams::learn_after_frames), so
  // that a wrong triple's blobs, or a hidden LED's stand-in, teach nothing.
  return last.track_frames >= config_.photometry.learn_after_frames;
}

void Pipeline::learnPhotometry(const Last& last) {
  const PhotometricParams& p = config_.photometry;
  if (config_.orientation.learn_alignment && frame_attitude_) {
    // The raw attitude: the alignment is the whole difference, not what a previous estimate of
    // it left.
    alignment_.add(last.fix.orientation.conjugate() * Eigen::Vector3d(0, 0, -1),
                   frame_attitude_->gravity_camera);
  }
  if (!p.learn) return;
  for (const LedSighting& s : sightingsOf(last.tripod_position_m, config_.leds.imageOrder(),
                                          last.fix.blob_radius_px, p.led_axis_tripod)) {
    photometry_.add(s);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    photometry_.addShape({last.fix.blob_radius_px[i], last.fix.blob_area_cov_px2[i]});
  }
}

void Pipeline::learnStrays(const Last& last) {
  const StrayMapParams& p = config_.stray_map;
  if (p.max_entries <= 0) return;
  const Fix& fx = last.fix;
  const Pose tripod_from_camera = tripod_from_world_ * Pose{fx.orientation, fx.position_m};
  const double f = 0.5 * (config_.camera.fx_px + config_.camera.fy_px);
  // The pose's orientation is known to about its position sigma over the range (the camera must
  // keep pointing at the LEDs), the blob's direction to its centroid noise.
  const double sigma_rad = std::hypot(fx.range_m > 0 ? fx.position_sigma_m / fx.range_m : 0.0,
                                      config_.centroid_sigma_px / f);
  const cv::Rect& roi = search_roi_;
  bool changed = false;  // some entry took a ray
  for (const Blob& b : blobs_) {
    if (!ledShaped(b, config_.triplet)) continue;
    // Only blobs seen whole: one cut by the tracking window's (or the image's) edge has its
    // centre elsewhere, and its ray would map a point where nothing is.
    if (b.bbox.x <= roi.x || b.bbox.y <= roi.y || b.bbox.br().x >= roi.br().x ||
        b.bbox.br().y >= roi.br().y) {
      continue;
    }
    // The triple's own blobs are the LEDs: never a ray.
    bool led = false;
    for (const auto& pt : fx.image_points_px) {
      led = led || cv::norm(b.centroid_px - pt) <= b.radius_px + 1.0;
    }
    if (led) continue;
    const UndistortedPoint u = undistortPoint(config_.camera, b.centroid_px);
    changed =
        strays_.add({tripod_from_camera.translation,
                     tripod_from_camera.rotation * bearingFromNormalized(u.normalized), sigma_rad},
                    p) ||
        changed;
  }
  // The triangulation and its chi^2 test per entry: only when an entry took a ray.
  if (changed) mapped_strays_ = strays_.mapped(config_.leds.imageOrder(), p);
}

bool Pipeline::lastFixRecent(std::int64_t stamp_ns) const {
  if (!last_ ||
      last_->frames_since >= static_cast<std::uint64_t>(config_.tracking.max_age_frames)) {
    return false;
  }
  // Frame counts alone would carry a fix into an unrelated scene (a replay of snapshots, a
  // camera that was away for seconds): the fix must also be recent in time.
  const double dt = static_cast<double>(stamp_ns - last_->fix.stamp_ns) * 1e-9;
  return dt > 0 && dt <= config_.plausibility.loss_timeout_s;
}

}  // namespace irpos::vision
