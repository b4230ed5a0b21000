// Several LED sets over one flight area (issue #16): the site map and the layer that tells which
// set a camera sees.
//
// Three points fit any triangle (P3P always has exact solutions), so which set is in view cannot
// come from the resection of one triple. SitePipeline runs today's one-set Pipeline once per set
// (each with that set's geometry and pose; its own track, tracking window and photometry) and
// decides between their answers (resolveSite):
//  1. continuity: while the last site fix is recent (SiteParams::continuity_s), only the sets
//     whose pose continues it (position within the motion bound, orientation within the turn
//     bound) count; one pose among them is the fix (a hand-over when it is another set's). A pose
//     that does not continue a fix less than PlausibilityParams::loss_timeout_s old is too fast
//     and no candidate at all;
//  2. otherwise geometry and the flight volume: every set's Pipeline has already rejected poses
//     outside the flight volume or the roll/pitch bounds, which is what a wrong assignment gives
//     when the sets differ in geometry or height (docs/vision.md, "Several LED sets"); if exactly
//     one pose is left (several sets may give it: two sets in view), it is the fix;
//  3. else no fix: status Ambiguous, detail kUnknownSetDetail (or the Pipeline's own Ambiguous).
// When rule 1 or 2 finds one pose given by several sets (two sets in view), the fix is solved
// jointly from all their LEDs (joint.hpp, SitePipeline::process): Fix::joint_led_set and
// Fix::leds_in_pose say so.
// With one set the result is that set's Pipeline's, unchanged, with Fix::led_set set.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "irpos/vision/joint.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::vision {

// One LED set of the site.
struct LedSet {
  int id = 0;           // 0..kMaxLedSetId; goes on the wire as Fix::led_set
  Pose world_from_set;  // the set's frame (the tripod frame of geometry.hpp) in the world
  LedLayout leds;       // LED positions in the set's frame, metres (default: the 0.5 m tripod)
};

inline constexpr int kMaxLedSetId = 254;  // kNoLedSet (fix.hpp) is 255

struct SiteMap {
  std::vector<LedSet> sets;  // at least one
};

// Rules for a usable map and for identification.
struct SiteParams {
  // Two sets whose LED triangles are congruent within congruent_m (side lengths, metres) are
  // look-alikes: only continuity and the volume tell them apart, so their origins must be at
  // least min_lookalike_separation_m apart (else a wrong assignment continues the track).
  double congruent_m = 0.05;
  double min_lookalike_separation_m = 1.0;
  double min_led_gap_m = 0.05;  // two LEDs (of any sets) closer than this overlap, metres
  // The last site fix predicts the set for this long, seconds; after a longer loss the identity
  // must come from geometry and the volume again.
  double continuity_s = 0.5;
  double max_turn_rate_dps = 360.0;  // orientation change bound for continuity, degrees/second
  double turn_margin_deg = 5.0;      // added to it (noise of two fixes), degrees
  // Solve jointly from the LEDs of every set that gives the published pose (joint.hpp); false:
  // the pose of one set, as before the joint solve.
  bool joint_solve = true;
  // Two sets' image points closer than this are one blob taken by both: they are not joined,
  // pixels (a blob is one LED).
  double joint_min_point_gap_px = 2.0;
  // The joint pose must lie within this many sigmas (Mahalanobis distance, the single-set fix's
  // position covariance) of the single-set fix it starts from: a second set that pulls the pose
  // further does not see the same pose (a biased or wrong triple), and is not joined.
  double joint_max_sigmas = 4.0;
};

// Every problem of the map, one per entry, each starting with its key ("sets[1].id: ...").
std::vector<std::string> validate(const SiteMap& site, const SiteParams& params = {});

// A map of one set: the tripod of `config` (id 0).
SiteMap singleSetSite(const VisionConfig& config);

// The triplet stage's geometry gates (TripletParams::max_middle_offset, min_middle_t,
// max_middle_t) for a set whose LEDs are `set_leds`, when `configured` are the gates for
// `configured_leds` (VisionConfig::leds, default the 0.5 m tripod). The gates bound where the
// front LED B appears relative to A and C in the image, which depends on the geometry: the mast
// (B 0.4 m out and 0.3 m up between 0.6 m arms) seen from 20 deg below lies 0.53 |AC| off the
// line AC, beyond the tripod's 0.5. So: the views (directions from the set, far field) in which
// the configured layout's own triple passes the configured gates are found, and each gate is
// widened by as much as the set's triple exceeds the configured layout's over those views (the
// offset in proportion, t by the difference) — the set is then found from the same views as the
// configured layout, never from fewer (gates are never narrowed). Every other field is
// `configured`'s. Equal layouts give `configured` unchanged.
TripletParams setTripletParams(const TripletParams& configured, const LedLayout& configured_leds,
                               const LedLayout& set_leds);

// The detail of an Ambiguous fix whose LEDs could belong to more than one set.
inline constexpr std::string_view kUnknownSetDetail =
    "several LED sets explain the frame: which one is in view cannot be known";

// The detail of a set's result when its LEDs cannot be in view after the last site fix (its
// Pipeline did not run), and of the frame when no set's can.
inline constexpr std::string_view kOutOfViewDetail = "no LED set can be in view after the last fix";

// The last site fix, as continuity sees it.
struct SiteTrack {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();             // world frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world_from_camera
  std::int64_t stamp_ns = 0;                                        // capture time
  int set_index = -1;                                               // its set (index into map)
  double position_sigma_m = 0;  // its largest position 1-sigma, metres
  std::uint64_t sequence = 0;   // its frame's sequence number (FrameInfo::sequence)
};

// Set `set`'s LEDs as the camera pose of `track` sees them: a fix of that pose (stamp, sequence,
// position sigma of the track) whose image points are the LEDs' projections and whose range is
// the distance to the set, or nullopt when an LED does not project into the image. What
// Pipeline::continueFrom takes: the pose of one set predicts where another set's LEDs are.
std::optional<Fix> predictedFix(const LedSet& set, const SiteTrack& track,
                                const CameraModel& camera);

// The largest image motion per frame of `set`'s LEDs between the site fixes `before` and
// `after` (their projections, over the frames between their sequence numbers), pixels; 0 when
// an LED does not project into the image at either pose or the sequence numbers do not increase.
double predictedImageStepPx(const LedSet& set, const SiteTrack& before, const SiteTrack& after,
                            const CameraModel& camera);

// Whether `fix` continues `track` (SiteParams, motion bound of PlausibilityParams).
bool continuesSite(const Fix& fix, const SiteTrack& track, const PlausibilityParams& plausibility,
                   const SiteParams& params);

// The decision of the rules above on each set's Pipeline result (index = set index). Returns the
// index of the result to publish and, when `identified` is false, the frame gives no fix
// (the result is returned as Ambiguous with kUnknownSetDetail, or as the best failure).
struct SiteChoice {
  int index = 0;           // the result to publish
  bool identified = true;  // false: several sets explain the frame (Ambiguous)
  // The result is a valid pose that does not continue a fix less than loss_timeout_s old: too
  // fast (Implausible), as the one-set pipeline says of a jump.
  bool too_fast = false;
  // Every set (index) whose valid result is the published pose, `index` first: more than one
  // when several sets in view give the same camera pose (the sets the joint solve may join).
  std::vector<int> same_pose;
};
SiteChoice resolveSite(std::span<const Fix> per_set, const std::optional<SiteTrack>& track,
                       const PlausibilityParams& plausibility, const RivalParams& rivals,
                       const SiteParams& params);

// The joint pose of `chosen` (the published single-set fix, from per_set[same_pose[0]]) and the
// other sets of `same_pose` (index into `site` and `per_set`), or nullopt when nothing may be
// joined: each set's three image points must be its own blobs (no point within
// joint_min_point_gap_px of another set's), and the joint pose must fit every point
// (JointPose::residual_px <= PlausibilityParams::max_residual_px), lie inside the flight volume,
// within joint_max_sigmas of the chosen fix (its covariance) and still be its camera pose
// (samePose, turn_margin_deg). Otherwise the chosen
// fix stands alone: a joined set can refine the pose, never move it to another one.
std::optional<Fix> joinSets(const Fix& chosen, std::span<const Fix> per_set,
                            std::span<const int> same_pose, const SiteMap& site,
                            const VisionConfig& config, const SiteParams& params);

// The largest angle between the optical axis and the ray of any pixel of the image (its corners,
// through the distortion), radians: what a camera can see off its axis.
double maxViewAngleRad(const CameraModel& camera);

// Whether all three LEDs of `set` may be in view of a camera `dt_s` seconds after the site fix
// `track` (camera with the half-angle of view `view_angle_rad`): each LED within that angle of
// the track's optical axis plus the turn the vehicle can make in dt_s (SiteParams) and the
// parallax of the distance it can fly (PlausibilityParams::max_speed_mps, 4 sigma of the track's
// position). False: no fix from this set is possible, so the set's Pipeline need not run
// (continuity: "the set predicted in view by the last fix and the motion").
bool setMayBeInView(const LedSet& set, const SiteTrack& track, double dt_s, double view_angle_rad,
                    const PlausibilityParams& plausibility, const SiteParams& params);

class SitePipeline {
 public:
  // `base` gives everything but the LEDs and their pose, which come from each set. Throws
  // std::invalid_argument naming every problem of the map or the configuration.
  SitePipeline(const VisionConfig& base, SiteMap site, SiteParams params = {});
  // One set: the tripod of `config` (exactly Pipeline(config), with Fix::led_set = 0).
  explicit SitePipeline(const VisionConfig& config);

  Fix process(const cv::Mat& frame, const FrameInfo& info);
  void reset();  // every set's Pipeline and the site track

  // The photometry of the LEDs: learned by each set's Pipeline; the first set's is returned (and
  // saved by the service), a given one starts every set.
  const PhotometricModel& photometry() const { return pipelines_.front()->photometry(); }
  void setPhotometry(const PhotometricModel& model);
  // The camera-to-IMU alignment (one camera, one IMU: every set's Pipeline learns the same
  // thing); the first set's is returned, a given one starts every set.
  const AttitudeAlignment& attitudeAlignment() const {
    return pipelines_.front()->attitudeAlignment();
  }
  void setAttitudeAlignment(const AttitudeAlignment& alignment);
  void setAttitude(const AttitudeObservation& attitude);

  const VisionConfig& config() const { return pipelines_.front()->config(); }
  const SiteMap& site() const { return site_; }
  // Blobs of the last frame, from the Pipeline whose result was published (none when no set could
  // be in view).
  const std::vector<Blob>& lastBlobs() const;
  // Whether the Pipeline of set `index` (map order) ran on the last frame: false when its LEDs
  // could not be in view after the last site fix (setMayBeInView).
  bool ranSet(std::size_t index) const { return ran_.at(index) != 0; }
  // What the Pipeline of set `index` gave on the last frame (before the site's decision), for
  // diagnosis.
  const Fix& setResult(std::size_t index) const { return results_.at(index); }

 private:
  // The site fix's prediction of set k's LEDs, for its Pipeline to continue from
  // (Pipeline::continueFrom), when the site fix is recent and the set's own track is not of its
  // pose; nullopt: the set's Pipeline keeps its own state.
  struct Continuation {
    Fix fix;                     // predictedFix of the set at the site fix
    std::uint64_t frames_since;  // frames processed since the site fix
    double image_step_px;        // predictedImageStepPx from the site fix before it
  };
  std::optional<Continuation> continuationOf(std::size_t k, const FrameInfo& info) const;

  SiteMap site_;
  SiteParams params_;
  std::vector<std::unique_ptr<Pipeline>> pipelines_;  // one per set, in map order
  std::vector<Fix> results_;                          // this frame's result per set
  std::optional<SiteTrack> track_;                    // the last valid site fix
  std::optional<SiteTrack> previous_track_;           // the valid site fix before it
  std::size_t last_index_ = 0;                        // the set whose result was published
  SharedSearch shared_;                               // the full-frame stages, shared by the sets
  std::vector<char> ran_;      // per set: its Pipeline ran on this frame (else out of view)
  double view_angle_rad_ = 0;  // maxViewAngleRad of the camera
  bool none_in_view_ = false;  // the last frame: no set could be in view, no Pipeline ran
};

}  // namespace irpos::vision
