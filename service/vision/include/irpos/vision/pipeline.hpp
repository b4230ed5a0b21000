// The vision core's per-frame pipeline: threshold -> blobs -> triplet -> undistort -> resection ->
// full pose -> plausibility -> Fix. Stateful only where the paper and tracking need it: the last
// fix (Newton start, tracking window, speed check).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "irpos/vision/blobs.hpp"
#include "irpos/vision/camera_model.hpp"
#include "irpos/vision/evidence.hpp"
#include "irpos/vision/fix.hpp"
#include "irpos/vision/geometry.hpp"
#include "irpos/vision/photometry.hpp"
#include "irpos/vision/plausibility.hpp"
#include "irpos/vision/resection.hpp"
#include "irpos/vision/stray_map.hpp"
#include "irpos/vision/threshold.hpp"
#include "irpos/vision/triplet.hpp"

namespace irpos::vision {

namespace detail {
struct ResectedTriple;  // a resected triple's pose (pipeline_detail.hpp)
}  // namespace detail

struct TrackingParams {
  bool enabled = true;                // search near the last fix first (WhyCon-style)
  int max_age_frames = 3;             // the last fix is used for tracking this many frames later
  double margin_px = 24.0;            // the window around the last LED points grows by this...
  double margin_span_fraction = 0.5;  // ...or by this fraction of |AC|, whichever is larger
  // Every this many tracked frames the whole frame is searched too (issue #11): a track that is
  // only ever confirmed by its own window (three static look-alikes locked onto while the LEDs
  // were hidden) is dropped when the full search does not give the same pose. 0: never.
  int audit_every_frames = 3;
};

struct VisionConfig {
  CameraModel camera = CameraModel::reference();  // calibration of the input frames
  LedLayout leds;                                 // LED positions, tripod frame
  Pose world_from_tripod;                         // tripod pose in the world frame
  ThresholdParams threshold;
  BlobParams blobs;
  TripletParams triplet;
  NewtonParams newton;
  PlausibilityParams plausibility;  // flight volume in the world frame
  OrientationPrior orientation;     // camera roll/pitch bounds, use of the vehicle's attitude
  RivalParams rivals;               // when two plausible triples are one pose, when ambiguous
  PhotometricParams photometry;     // blob sizes against the learned LED photometry
  // The learned map of static IR sources that are not the LEDs (stray_map.hpp): learned from the
  // same confirmed fixes as the photometry; a pose that contradicts it is no fix (a rival still).
  StrayMapParams stray_map;
  TrackingParams tracking;
  // Solve AP3P as a cross-check on every frame. Off: only where Newton has no recent fix to start
  // from (cold start, after a loss) or fails; from the last fix Newton converges to the nearest
  // root, and the check would cost ~8 us a frame.
  bool cross_check_every_frame = false;
  double max_p3p_disagreement_m = 0.05;  // Newton off the matching AP3P solution: redo from AP3P
  double centroid_sigma_px = 0.05;       // 1-sigma centroid noise for the covariance, pixels
  // The LED centres are refined over the halo down to background + this fraction of
  // (threshold - background) (refineCentroid): the thresholded centroid of a saturated core locks
  // to the pixel grid. 0: use the thresholded centroid.
  double centroid_halo_fraction = 0.25;
  // Height of the LED plane above a reflecting floor, metres (0: no floor). A floor reflection of
  // the LEDs is a second, equally bright LED triangle; the right pose predicts where it appears,
  // which tells the LEDs from mixed-up triples of LEDs and reflections.
  double led_height_above_floor_m = 1.2;
  // The LEDs of the site's other LED sets (site.hpp), world frame, metres, three per set; empty
  // with one set. SitePipeline fills it. A pose that predicts another set's LEDs in the image (at
  // least two) onto blobs of the frame other than its own triple explains five or six blobs where
  // a rival explains three: it is confirmed beyond doubt, as by the floor reflection
  // (otherSetConfirmed).
  std::vector<std::array<Eigen::Vector3d, 3>> other_sets_world_m;
};

// Every problem with the configuration, one per line; empty if it is usable.
std::string validate(const VisionConfig& config);

struct FrameInfo {
  FrameInfo() = default;
  // Constructor rather than aggregate, so that {sequence, stamp} keeps working without naming the
  // optional attitude.
  FrameInfo(std::uint64_t sequence_in, std::int64_t stamp_in,
            std::optional<AttitudeObservation> attitude_in = std::nullopt)
      : sequence(sequence_in), stamp_ns(stamp_in), attitude(std::move(attitude_in)) {}

  std::uint64_t sequence = 0;  // source frame counter
  std::int64_t stamp_ns = 0;   // capture timestamp, nanoseconds (monotonic clock of the source)
  // The vehicle's attitude at (about) this frame, if the flight controller gave one; otherwise the
  // last one passed to Pipeline::setAttitude is used when it is current.
  std::optional<AttitudeObservation> attitude;
};

// The first stages of a full-frame search (threshold, blobs, the ranked triples) depend on the
// frame and on the camera, threshold, blob and triplet parameters only, not on the LEDs' geometry
// or pose. Pipelines of one site (SitePipeline: one per LED set, one frame for all) share them:
// the first that searches the whole frame fills this, the others read it (issue #16: four sets
// must not cost four full searches).
struct SharedSearch {
  // The frame being processed, a counter the owner bumps before each frame (0: sharing off).
  std::uint64_t frame = 0;
  std::uint64_t filled_for = 0;  // the frame the results below belong to (0: none yet)
  ThresholdResult threshold;     // the threshold stage's result
  bool searched_blobs = false;   // the blob stage ran (the threshold found a peak)
  BlobStatus blob_status = BlobStatus::Ok;
  std::vector<Blob> blobs;  // its blobs
  // Its ranked triples (no tracking prediction), one entry per distinct triplet gates among the
  // Pipelines (sets of one LED geometry have one: site.hpp, setTripletParams); empty: not ranked.
  struct Ranked {
    TripletParams params;    // the gates they were selected with
    TripletResult triplets;  // the result
  };
  std::vector<Ranked> ranked;
};

class Pipeline {
 public:
  // Throws std::invalid_argument with validate()'s text for an unusable configuration.
  explicit Pipeline(VisionConfig config);

  // Any frame is accepted: 8-bit mono, or 8-bit BGR/BGRA (converted); anything else, or a size
  // other than the calibration's, gives status BadInput.
  Fix process(const cv::Mat& frame, const FrameInfo& info);

  // Forget the last fix (a new flight, or a jump in the source). The learned photometry stays:
  // it belongs to the installation, not to the track.
  void reset();

  // The last fix of the track while it is recent enough to track from (within
  // TrackingParams::max_age_frames and PlausibilityParams::loss_timeout_s of `stamp_ns`).
  std::optional<Fix> recentFix(std::int64_t stamp_ns) const;
  // Continue from a pose known from elsewhere, as if it were this track's last fix: another LED
  // set's fix of the same camera (SitePipeline), whose pose predicts where this set's LEDs are.
  // `fix` holds that camera pose, its stamp and these LEDs' predicted image points;
  // `frames_since` frames have been processed since it, and `image_step_px` is the image motion
  // of an LED per frame the pose's track predicts (the motion blur allowed). The track's own
  // candidate is dropped; the ambiguity memory and everything learned stay.
  void continueFrom(const Fix& fix, std::uint64_t frames_since, double image_step_px);

  // The LEDs' photometry learned so far (or given), e.g. to save it as the installation's
  // calibration; setPhotometry starts from a saved one.
  const PhotometricModel& photometry() const { return photometry_; }
  void setPhotometry(const PhotometricModel& model) { photometry_ = model; }
  // The camera-to-IMU alignment learned so far (OrientationPrior::learn_alignment), kept like
  // the photometry across reset(); setAttitudeAlignment starts from a learned one.
  const AttitudeAlignment& attitudeAlignment() const { return alignment_; }
  void setAttitudeAlignment(const AttitudeAlignment& alignment) { alignment_ = alignment; }
  // The static IR sources learned so far (kept across reset(), not saved: see docs/vision.md).
  const StrayMap& strayMap() const { return strays_; }
  const std::vector<StraySource>& mappedStrays() const { return mapped_strays_; }

  // The latest attitude from the flight controller, for frames whose FrameInfo has none (used
  // while it is within OrientationPrior::max_attitude_age_s of the frame). Not fed from DDS or
  // the flight-controller link yet.
  void setAttitude(const AttitudeObservation& attitude) { attitude_ = attitude; }

  // Share the full-frame search stages with other Pipelines of the same camera, threshold, blob
  // and triplet parameters (only their LEDs and pose differ); nullptr: no sharing. Borrowed.
  void shareSearch(SharedSearch* shared) { shared_ = shared; }

  const VisionConfig& config() const { return config_; }
  // Blobs found in the last processed frame (full search or tracking window), for annotation.
  const std::vector<Blob>& lastBlobs() const { return blobs_; }

 private:
  // Threshold, blobs and triple selection in roi, then solveTriple for the best triple(s).
  Fix locate(const cv::Mat& gray, const cv::Rect& roi, bool tracking, const FrameInfo& info);
  // Undistortion, resection, full pose, plausibility and photometry for f.image_points_px (blobs
  // of f.blob_radius_px); sets f.status. True when the pose passed everything but the photometry.
  // *marginal (if given): the pose passed everything but the gate of the aligned attitude, and
  // the raw attitude's mounting floor admits it (a rival, not a fix: RivalEvidence::publishable).
  // pose_only: the blob-size, photometric and shape checks are left out (a merged blob that may
  // hold an LED is tested as a position only: its size and shape are two sources').
  bool solveTriple(Fix& f, bool recent, const std::optional<AttitudeObservation>& attitude,
                   bool* marginal = nullptr, bool pose_only = false) const;
  // solveTriple's two halves, so that one pose can be judged twice without being resected again
  // (a neighbour rival judged as a pose only after its blob checks refused it). resolvePose:
  // undistortion, resection and the full pose (f's pose, covariance and residual, and r); false
  // when there is no pose to judge (f rejected, saying why: no admissible solution, outside the
  // flight volume, degenerate). judgePose: the plausibility, attitude, photometric and shape
  // checks of that pose; f.status and f.detail anew, returns as solveTriple.
  bool resolvePose(Fix& f, bool recent, detail::ResectedTriple& r) const;
  bool judgePose(Fix& f, const detail::ResectedTriple& r, bool recent,
                 const std::optional<AttitudeObservation>& attitude, bool* marginal,
                 bool pose_only) const;
  // Why the pose `chosen` of blobs abc, chosen by a full-frame search, is not the only
  // explanation of the frame: a triple that shares two of its blobs (neighbourTriples) gives
  // another plausible pose, or a merged blob where its third LED may be does. `candidate` makes
  // the unresolved Fix of a triple (radii, refined centres). nullopt: no such neighbour; else
  // *rival_pose is the neighbour's pose.
  std::optional<std::string_view> neighbourRival(
      const Fix& chosen, const std::array<int, 3>& abc, bool recent,
      const std::optional<AttitudeObservation>& attitude,
      const std::function<Fix(const std::array<int, 3>&)>& candidate,
      AmbiguityMemory::Explanation* rival_pose) const;
  // Publishes a valid fix that starts a new track only once confirmed (else Implausible), and
  // keeps the last fix.
  void admitToTrack(Fix& fix);
  // Remembers a frame that two plausible poses explained; a fix within
  // RivalParams::ambiguity_memory_s after it that may be one of them left becomes AMBIGUOUS (one
  // explanation left proves nothing; AmbiguityMemory).
  void holdAmbiguity(Fix& fix);
  // Whether `fix` continues a track whose last fix was published after the latest remembered
  // ambiguous frame (then it is that track moved on, not a survivor of the ambiguity).
  bool continuesTrackSinceAmbiguity(const Fix& fix) const;
  // A valid tracked fix, or (every TrackingParams::audit_every_frames) the verdict of a
  // full-frame search on it: the same pose keeps it, anything else drops the track.
  std::optional<Fix> auditTrack(const cv::Mat& gray, const Fix& tracked, const FrameInfo& info);
  // The attitude that describes this frame, if any is current, as the flight controller gave it.
  std::optional<AttitudeObservation> currentAttitude(const FrameInfo& info) const;
  // That attitude corrected by the learned alignment once it is ready (what the gate sees).
  // Whether the last fix may seed this frame (tracking window, Newton start): few frames and
  // little time ago.
  bool lastFixRecent(std::int64_t stamp_ns) const;
  // Whether blobs (other than the triple abc) sit where the LEDs' floor reflections would appear
  // if `fix` were right, for every reflection in view.
  bool mirrorConfirmed(const Fix& fix, const std::array<int, 3>& abc) const;
  // Whether the pose `fix` of triple abc predicts every LED of one of the site's other sets
  // (VisionConfig::other_sets_world_m) that falls in the image, at least two, onto distinct blobs
  // of the frame outside abc (within the mirror's reach).
  bool otherSetConfirmed(const Fix& fix, const std::array<int, 3>& abc) const;
  struct Last;
  std::optional<AttitudeObservation> alignedAttitude(const FrameInfo& info) const;
  // Whether the track behind `last` is confident enough to learn the installation from (the
  // photometry, the camera-to-IMU alignment, the map of static sources): one rule for all three.
  bool confidentToLearnFrom(const Last& last) const;
  // Adds a confident fix (confidentToLearnFrom) to the learned photometry (and, with the frame's
  // raw attitude, to the learned alignment).
  void learnPhotometry(const Last& last);
  // Adds the non-LED blobs of a confident fix to the map of static sources.
  void learnStrays(const Last& last);
  // Why the pose of `x` (from blobs abc) contradicts the map of static sources: a mapped source
  // in clear view of the searched area with no blob where the pose puts it, or with an LED's blob
  // of the triple there. nullopt: no contradiction (or no map).
  std::optional<std::string_view> strayContradiction(const Fix& x,
                                                     const std::array<int, 3>& abc) const;

  VisionConfig config_;
  Pose tripod_from_world_;
  cv::Mat gray_;  // conversion buffer for colour input
  BlobWorkspace workspace_;
  std::vector<BrightBlock> bright_blocks_;  // from the threshold stage to the blob stage
  std::vector<Blob> blobs_;
  struct Last {
    Fix fix;                            // the last valid fix
    Eigen::Vector3d tripod_position_m;  // its position in the tripod frame
    std::uint64_t frames_since = 0;     // frames processed since it
    int track_frames = 1;               // consecutive fixes of its track, itself included
    // Largest image motion of an LED per frame from the track's fix before it, pixels (0 for a
    // track's first fix): the longest motion blur checkShape allows.
    double image_step_px = 0;
  };
  std::optional<Last> last_;
  int tracked_since_audit_ = 0;  // tracked fixes since the last full-frame audit
  // A new track after a loss, while it is confirmed (PlausibilityParams::confirm_frames).
  std::optional<TrackCandidate> candidate_;
  // locate() found a plausible pose that does not continue the track (TrackRelation::NewTrack).
  bool new_track_ = false;
  // The frame's attitude agreed with the chosen pose.
  bool attitude_confirmed_ = false;
  std::optional<AttitudeObservation> attitude_;  // from setAttitude
  // The explanations of the recent frames two plausible poses explained
  // (RivalParams::ambiguity_memory_s).
  AmbiguityMemory ambiguity_;
  bool rival_ambiguous_ = false;  // the last locate() found two plausible poses (AMBIGUOUS)
  // Those poses, when rival_ambiguous_ (empty: not known, every pose is held).
  std::vector<AmbiguityMemory::Explanation> ambiguous_poses_;
  PhotometricModel photometry_;             // learned from confirmed fixes
  AttitudeAlignment alignment_;             // learned from confirmed fixes with a current attitude
  StrayMap strays_;                         // static non-LED sources, learned from confirmed fixes
  std::vector<StraySource> mapped_strays_;  // strays_.mapped(), updated as it learns
  cv::Rect search_roi_;                     // the area the current locate() searches, pixels
  // The current frame's attitude as given (uncorrected), for learning the alignment.
  std::optional<AttitudeObservation> frame_attitude_;
  SharedSearch* shared_ = nullptr;  // from shareSearch
};

}  // namespace irpos::vision
