#include "irpos/vision/site.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace irpos::vision {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr std::array<const char*, 3> kLedKeys{"right_m", "front_m", "left_m"};

std::array<Eigen::Vector3d, 3> ledsOf(const LedLayout& l) {
  return {l.right_m, l.front_m, l.left_m};
}

std::string metres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v << " m";
  return s.str();
}

std::string setKey(std::size_t i) {
  return "sets[" + std::to_string(i) + "]";
}

// Side lengths of the LED triangle, sorted: congruent triangles have the same three.
std::array<double, 3> sides(const LedLayout& l) {
  const auto p = ledsOf(l);
  std::array<double, 3> s{(p[0] - p[1]).norm(), (p[1] - p[2]).norm(), (p[2] - p[0]).norm()};
  std::sort(s.begin(), s.end());
  return s;
}

bool congruent(const LedLayout& a, const LedLayout& b, double tolerance_m) {
  const auto sa = sides(a), sb = sides(b);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(sa[i] - sb[i]) > tolerance_m) return false;
  }
  return true;
}

double maxSigmaOf(const Eigen::Matrix3d& cov) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

bool hasPose(const Fix& f) {
  return f.status == FixStatus::Ok || f.status == FixStatus::Implausible ||
         f.status == FixStatus::Ambiguous;
}

// How much a failure says about the frame, most first: the one published when no set gives a fix.
int failureRank(FixStatus s) {
  switch (s) {
    case FixStatus::Ambiguous:
      return 0;
    case FixStatus::Implausible:
      return 1;
    case FixStatus::NoSolution:
      return 2;
    case FixStatus::NoTriplet:
      return 3;
    case FixStatus::TooManyBlobs:
      return 4;
    case FixStatus::Saturated:
      return 5;
    case FixStatus::NoLeds:
      return 6;
    case FixStatus::BadInput:
    case FixStatus::Ok:
      break;
  }
  return 7;
}

// Two sets' fixes are one camera pose: positions (samePose) and orientations agree.
bool sameCameraPose(const Fix& a, const Fix& b, const RivalParams& rivals,
                    const SiteParams& params) {
  return samePose(a.position_m, b.position_m, std::min(a.range_m, b.range_m), rivals) &&
         a.orientation.angularDistance(b.orientation) * kRadToDeg <= params.turn_margin_deg;
}

// Of the indices `ks` (all one pose), the track's set if among them, else the most precise.
int pickOne(std::span<const Fix> per_set, const std::vector<int>& ks,
            const std::optional<SiteTrack>& track) {
  if (track && std::find(ks.begin(), ks.end(), track->set_index) != ks.end()) {
    return track->set_index;
  }
  return *std::min_element(ks.begin(), ks.end(), [&](int a, int b) {
    return maxSigmaOf(per_set[static_cast<std::size_t>(a)].position_cov_m2) <
           maxSigmaOf(per_set[static_cast<std::size_t>(b)].position_cov_m2);
  });
}

// Whether every fix of `ks` is the same pose as the first.
bool onePose(std::span<const Fix> per_set, const std::vector<int>& ks, const RivalParams& rivals,
             const SiteParams& params) {
  for (const int k : ks) {
    if (!sameCameraPose(per_set[static_cast<std::size_t>(ks.front())],
                        per_set[static_cast<std::size_t>(k)], rivals, params)) {
      return false;
    }
  }
  return true;
}

// `ks` with `first` moved to the front.
std::vector<int> firstOf(std::vector<int> ks, int first) {
  const auto it = std::find(ks.begin(), ks.end(), first);
  if (it != ks.end()) std::rotate(ks.begin(), it, it + 1);
  return ks;
}

}  // namespace

std::vector<std::string> validate(const SiteMap& site, const SiteParams& params) {
  std::vector<std::string> why;
  if (site.sets.empty()) {
    why.push_back("sets: the site map needs at least one LED set");
    return why;
  }
  for (std::size_t i = 0; i < site.sets.size(); ++i) {
    const LedSet& s = site.sets[i];
    const std::string key = setKey(i);
    if (s.id < 0 || s.id > kMaxLedSetId) {
      why.push_back(key + ".id: " + std::to_string(s.id) + " is out of range 0.." +
                    std::to_string(kMaxLedSetId));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (site.sets[j].id == s.id) {
        why.push_back(key + ".id: " + std::to_string(s.id) + " is already the id of " + setKey(j));
        break;
      }
    }
    if (!s.world_from_set.translation.allFinite()) {
      why.push_back(key + ".translation_m: must be finite");
    }
    const Eigen::Quaterniond& q = s.world_from_set.rotation;
    if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6) {
      why.push_back(key + ": the rotation must be a finite unit quaternion");
    } else if ((q * Eigen::Vector3d::UnitZ()).z() <= 0) {
      // The resection labels the LEDs with the camera upright over the LED plane (roll within
      // +-90 deg); a set tilted past the vertical is seen upside down.
      why.push_back(key +
                    ": the set is tilted 90 deg or more (pitch or roll): its LEDs are seen "
                    "upside down");
    }
    const auto leds = ledsOf(s.leds);
    bool finite = true;
    for (std::size_t a = 0; a < 3; ++a) {
      if (!leds[a].allFinite()) {
        why.push_back(key + ".leds." + kLedKeys[a] + ": must be finite");
        finite = false;
      }
    }
    if (!finite) continue;
    for (std::size_t a = 0; a < 3; ++a) {
      for (std::size_t b = a + 1; b < 3; ++b) {
        const double d = (leds[a] - leds[b]).norm();
        if (d < params.min_led_gap_m) {
          why.push_back(key + ".leds." + kLedKeys[b] + ": " + metres(d) + " from " + kLedKeys[a] +
                        " (LEDs closer than " + metres(params.min_led_gap_m) + " overlap)");
        }
      }
    }
    const double twice_area = (leds[1] - leds[0]).cross(leds[2] - leds[0]).norm();
    if (twice_area < params.min_led_gap_m * params.min_led_gap_m) {
      why.push_back(key + ".leds: the three LEDs lie on one line (no pose can be resected)");
    }
  }
  // Across sets: overlapping LEDs, and look-alike sets too close for continuity to tell apart.
  for (std::size_t i = 0; i < site.sets.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const LedSet& a = site.sets[j];
      const LedSet& b = site.sets[i];
      if (!a.world_from_set.translation.allFinite() || !b.world_from_set.translation.allFinite()) {
        continue;
      }
      const auto la = ledsOf(a.leds), lb = ledsOf(b.leds);
      bool overlap = false;
      for (std::size_t x = 0; x < 3 && !overlap; ++x) {
        for (std::size_t y = 0; y < 3 && !overlap; ++y) {
          const double d = (a.world_from_set * la[y] - b.world_from_set * lb[x]).norm();
          if (d < params.min_led_gap_m) {
            why.push_back(setKey(i) + ".leds." + kLedKeys[x] + ": overlaps " + setKey(j) +
                          ".leds." + kLedKeys[y] + " (" + metres(d) + " apart in the world)");
            overlap = true;
          }
        }
      }
      const double apart = (a.world_from_set.translation - b.world_from_set.translation).norm();
      if (!overlap && congruent(a.leds, b.leds, params.congruent_m) &&
          apart < params.min_lookalike_separation_m) {
        why.push_back(setKey(i) + ".translation_m: " + metres(apart) + " from " + setKey(j) +
                      ", which has the same LED geometry: look-alike sets closer than " +
                      metres(params.min_lookalike_separation_m) + " cannot be told apart");
      }
    }
  }
  return why;
}

namespace {

// Where B lies relative to A and C seen from direction `towards_camera` (unit, set frame), far
// field: t along A->C and the distance off the line as a fraction of |AC| (as orderAsLeds).
struct MiddleView {
  double t = 0;
  double offset = 0;
};
std::optional<MiddleView> middleView(const LedLayout& leds, const Eigen::Vector3d& towards_camera) {
  const auto p = leds.imageOrder();
  // The image plane: the component of each point perpendicular to the viewing direction.
  const auto flat = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(v - v.dot(towards_camera) * towards_camera);
  };
  const Eigen::Vector3d ac = flat(p[2] - p[0]);
  const Eigen::Vector3d ab = flat(p[1] - p[0]);
  const double span2 = ac.squaredNorm();
  if (span2 < 1e-12) return std::nullopt;
  return MiddleView{ab.dot(ac) / span2, ab.cross(ac).norm() / span2};
}

}  // namespace

TripletParams setTripletParams(const TripletParams& configured, const LedLayout& configured_leds,
                               const LedLayout& set_leds) {
  if (configured_leds.imageOrder() == set_leds.imageOrder()) return configured;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  double cfg_offset = 0, cfg_t_min = 1, cfg_t_max = 0;
  double set_offset = 0, set_t_min = 1, set_t_max = 0;
  bool any = false;
  // Every view direction of the hemisphere in front of the set (1 deg steps in azimuth and
  // elevation; the set's front is +x).
  for (int az = -89; az <= 89; ++az) {
    for (int el = -89; el <= 89; ++el) {
      const Eigen::Vector3d d(std::cos(el * kDeg) * std::cos(az * kDeg),
                              std::cos(el * kDeg) * std::sin(az * kDeg), std::sin(el * kDeg));
      const auto c = middleView(configured_leds, d);
      if (!c || c->t < configured.min_middle_t || c->t > configured.max_middle_t ||
          c->offset > configured.max_middle_offset) {
        continue;
      }
      const auto s = middleView(set_leds, d);
      if (!s) continue;
      any = true;
      cfg_offset = std::max(cfg_offset, c->offset);
      cfg_t_min = std::min(cfg_t_min, c->t);
      cfg_t_max = std::max(cfg_t_max, c->t);
      set_offset = std::max(set_offset, s->offset);
      set_t_min = std::min(set_t_min, s->t);
      set_t_max = std::max(set_t_max, s->t);
    }
  }
  TripletParams p = configured;
  if (!any || cfg_offset <= 0) return p;
  p.max_middle_offset = configured.max_middle_offset * std::max(1.0, set_offset / cfg_offset);
  p.min_middle_t = std::max(0.0, configured.min_middle_t - std::max(0.0, cfg_t_min - set_t_min));
  p.max_middle_t = std::min(1.0, configured.max_middle_t + std::max(0.0, set_t_max - cfg_t_max));
  return p;
}

SiteMap singleSetSite(const VisionConfig& config) {
  return SiteMap{{LedSet{0, config.world_from_tripod, config.leds}}};
}

bool continuesSite(const Fix& fix, const SiteTrack& track, const PlausibilityParams& plausibility,
                   const SiteParams& params) {
  const double dt = static_cast<double>(fix.stamp_ns - track.stamp_ns) * 1e-9;
  if (!(dt > 0 && dt <= params.continuity_s)) return false;
  // Not motionBoundM: that one stops growing at loss_timeout_s (for the track of one set); the
  // identity holds as long as the vehicle cannot have reached the position another set gives.
  const double reach =
      plausibility.max_speed_mps * dt + 4.0 * std::sqrt(2.0) * maxSigmaOf(fix.position_cov_m2);
  const double turn_deg = params.max_turn_rate_dps * dt + params.turn_margin_deg;
  return (fix.position_m - track.position_m).norm() <= reach &&
         fix.orientation.angularDistance(track.orientation) * kRadToDeg <= turn_deg;
}

SiteChoice resolveSite(std::span<const Fix> per_set, const std::optional<SiteTrack>& track,
                       const PlausibilityParams& plausibility, const RivalParams& rivals,
                       const SiteParams& params) {
  if (per_set.size() == 1) return {0, true, false, {0}};
  std::vector<int> valid, continuing, too_fast;
  int ambiguous = -1;
  for (std::size_t k = 0; k < per_set.size(); ++k) {
    const Fix& f = per_set[k];
    if (f.valid()) {
      const bool continues = track && continuesSite(f, *track, plausibility, params);
      const double dt = track ? static_cast<double>(f.stamp_ns - track->stamp_ns) * 1e-9 : 0.0;
      if (!continues && track && dt > 0 && dt <= plausibility.loss_timeout_s) {
        // A jump since a fix this recent is impossible (the one-set pipeline's TooFast).
        too_fast.push_back(static_cast<int>(k));
        continue;
      }
      valid.push_back(static_cast<int>(k));
      if (continues) continuing.push_back(static_cast<int>(k));
    } else if (f.status == FixStatus::Ambiguous && ambiguous < 0) {
      ambiguous = static_cast<int>(k);
    }
  }
  // 1. Continuity: a wrong set puts the camera where it cannot have flown since the last fix.
  if (!continuing.empty()) {
    if (onePose(per_set, continuing, rivals, params)) {
      const int k = pickOne(per_set, continuing, track);
      return {k, true, false, firstOf(continuing, k)};
    }
    return {continuing.front(), false, false, {}};
  }
  if (valid.empty()) {
    int best = -1;
    for (std::size_t k = 0; k < per_set.size(); ++k) {
      // A set out of view says nothing about the frame.
      if (per_set[k].valid() || per_set[k].detail == kOutOfViewDetail) continue;
      if (best < 0 || failureRank(per_set[k].status) <
                          failureRank(per_set[static_cast<std::size_t>(best)].status)) {
        best = static_cast<int>(k);
      }
    }
    if (best < 0) return {too_fast.front(), true, true, {}};
    return {best, true, false, {}};
  }
  // 2. Geometry and volume: each set's Pipeline rejected what its geometry cannot explain. A set
  // whose geometry fits the frame in two ways could be the one in view too.
  if (ambiguous < 0 && onePose(per_set, valid, rivals, params)) {
    const int k = pickOne(per_set, valid, track);
    return {k, true, false, firstOf(valid, k)};
  }
  // 3. More than one explanation, nothing to choose by: no fix, never a guess.
  return {valid.front(), false, false, {}};
}

std::optional<Fix> joinSets(const Fix& chosen, std::span<const Fix> per_set,
                            std::span<const int> same_pose, const SiteMap& site,
                            const VisionConfig& config, const SiteParams& params) {
  if (!chosen.valid() || same_pose.size() < 2) return std::nullopt;
  std::vector<JointPoint> points;
  std::vector<int> joined;
  for (const int k : same_pose) {
    const Fix& f = per_set[static_cast<std::size_t>(k)];
    if (!f.valid()) continue;
    // A blob is one LED: a set whose triple shares a blob with a set already taken is a mixed
    // explanation of the image, not a second view of the pose.
    bool own_blobs = true;
    for (const JointPoint& q : points) {
      for (const cv::Point2d& px : f.image_points_px) {
        own_blobs = own_blobs && cv::norm(px - q.image_px) >= params.joint_min_point_gap_px;
      }
    }
    if (!own_blobs) continue;
    const LedSet& set = site.sets[static_cast<std::size_t>(k)];
    const auto leds = set.leds.imageOrder();
    for (std::size_t i = 0; i < 3; ++i) {
      points.push_back({set.world_from_set * leds[i], f.image_points_px[i]});
    }
    joined.push_back(k);
  }
  if (joined.size() < 2) return std::nullopt;
  JointParams jp;
  jp.centroid_sigma_px = config.centroid_sigma_px;
  const auto pose =
      solveJoint(config.camera, points, Pose{chosen.orientation, chosen.position_m}, jp);
  if (!pose || pose->residual_px > config.plausibility.max_residual_px) return std::nullopt;
  Fix j = chosen;
  j.position_m = pose->world_from_camera.translation;
  j.orientation = pose->world_from_camera.rotation;
  if (!insideVolume(j.position_m, config.plausibility) ||
      !sameCameraPose(j, chosen, config.rivals, params)) {
    return std::nullopt;
  }
  // The chosen set's own pose is a measurement of this one: the joint pose must agree with it
  // within its uncertainty, else the other set sees another pose (or a biased triple).
  const Eigen::Vector3d moved = j.position_m - chosen.position_m;
  const Eigen::LDLT<Eigen::Matrix3d> cov(chosen.position_cov_m2);
  if (cov.info() != Eigen::Success || !(cov.vectorD().minCoeff() > 0) ||
      moved.dot(cov.solve(moved)) > params.joint_max_sigmas * params.joint_max_sigmas) {
    return std::nullopt;
  }
  j.position_cov_m2 = pose->position_cov_m2;
  j.position_sigma_m = maxSigmaOf(j.position_cov_m2);
  j.residual_px = pose->residual_px;
  j.range_m = (j.position_m -
               site.sets[static_cast<std::size_t>(joined.front())].world_from_set.translation)
                  .norm();
  j.joint_led_set = static_cast<std::uint8_t>(site.sets[static_cast<std::size_t>(joined[1])].id);
  j.leds_in_pose = static_cast<std::uint8_t>(points.size());
  return j;
}

std::optional<Fix> predictedFix(const LedSet& set, const SiteTrack& track,
                                const CameraModel& camera) {
  const Pose camera_from_world = Pose{track.orientation, track.position_m}.inverse();
  const auto leds = set.leds.imageOrder();
  Fix f;
  f.sequence = track.sequence;
  f.stamp_ns = track.stamp_ns;
  f.status = FixStatus::Ok;
  f.position_m = track.position_m;
  f.orientation = track.orientation;
  f.position_sigma_m = track.position_sigma_m;
  f.position_cov_m2 = Eigen::Matrix3d::Identity() * track.position_sigma_m * track.position_sigma_m;
  f.range_m = (track.position_m - set.world_from_set.translation).norm();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto px = project(camera, camera_from_world * (set.world_from_set * leds[i]));
    if (!px || px->x < 0 || px->y < 0 || px->x > camera.width_px - 1.0 ||
        px->y > camera.height_px - 1.0) {
      return std::nullopt;
    }
    f.image_points_px[i] = *px;
  }
  return f;
}

double predictedImageStepPx(const LedSet& set, const SiteTrack& before, const SiteTrack& after,
                            const CameraModel& camera) {
  if (after.sequence <= before.sequence) return 0;
  const auto a = predictedFix(set, before, camera);
  const auto b = predictedFix(set, after, camera);
  if (!a || !b) return 0;
  double step = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    step = std::max(step, cv::norm(b->image_points_px[i] - a->image_points_px[i]));
  }
  return step / static_cast<double>(after.sequence - before.sequence);
}

double maxViewAngleRad(const CameraModel& camera) {
  double widest = 0;
  const double w = camera.width_px - 1.0, h = camera.height_px - 1.0;
  for (const cv::Point2d& px : {cv::Point2d(0, 0), cv::Point2d(w, 0), cv::Point2d(0, h),
                                cv::Point2d(w, h), cv::Point2d(w / 2, 0), cv::Point2d(w / 2, h),
                                cv::Point2d(0, h / 2), cv::Point2d(w, h / 2)}) {
    widest = std::max(widest, std::atan(undistortPoint(camera, px).normalized.norm()));
  }
  return widest;
}

bool setMayBeInView(const LedSet& set, const SiteTrack& track, double dt_s, double view_angle_rad,
                    const PlausibilityParams& plausibility, const SiteParams& params) {
  constexpr double kDegToRad = 1.0 / kRadToDeg;
  const double reach_m =
      plausibility.max_speed_mps * std::max(dt_s, 0.0) + 4.0 * track.position_sigma_m;
  const double turn_rad =
      (params.max_turn_rate_dps * std::max(dt_s, 0.0) + params.turn_margin_deg) * kDegToRad;
  const Eigen::Vector3d axis = track.orientation * Eigen::Vector3d::UnitZ();
  for (const Eigen::Vector3d& led : ledsOf(set.leds)) {
    const Eigen::Vector3d to = set.world_from_set * led - track.position_m;
    const double d = to.norm();
    if (d <= reach_m) continue;  // the camera may be anywhere around it: no bound
    const double parallax = std::asin(reach_m / d);
    const double off_axis = std::acos(std::clamp(axis.dot(to) / d, -1.0, 1.0));
    if (off_axis > view_angle_rad + turn_rad + parallax) return false;
  }
  return true;
}

SitePipeline::SitePipeline(const VisionConfig& base, SiteMap site, SiteParams params)
    : site_(std::move(site)), params_(params) {
  std::string why;
  for (const std::string& p : validate(site_, params_)) why += "site: " + p + "\n";
  if (!why.empty()) throw std::invalid_argument("invalid site map:\n" + why);
  for (const LedSet& s : site_.sets) {
    VisionConfig c = base;
    c.leds = s.leds;
    c.world_from_tripod = s.world_from_set;
    c.triplet = setTripletParams(base.triplet, base.leds, s.leds);
    for (const LedSet& other : site_.sets) {
      if (&other == &s) continue;
      const auto leds = other.leds.imageOrder();
      c.other_sets_world_m.push_back({other.world_from_set * leds[0],
                                      other.world_from_set * leds[1],
                                      other.world_from_set * leds[2]});
    }
    pipelines_.push_back(std::make_unique<Pipeline>(c));
    pipelines_.back()->shareSearch(&shared_);
  }
  results_.resize(pipelines_.size());
  ran_.assign(pipelines_.size(), 1);
  view_angle_rad_ = maxViewAngleRad(base.camera);
}

const std::vector<Blob>& SitePipeline::lastBlobs() const {
  static const std::vector<Blob> kNone;
  return none_in_view_ ? kNone : pipelines_[last_index_]->lastBlobs();
}

SitePipeline::SitePipeline(const VisionConfig& config)
    : SitePipeline(config, singleSetSite(config)) {}

void SitePipeline::setPhotometry(const PhotometricModel& model) {
  for (auto& p : pipelines_) p->setPhotometry(model);
}

void SitePipeline::setAttitudeAlignment(const AttitudeAlignment& alignment) {
  for (auto& p : pipelines_) p->setAttitudeAlignment(alignment);
}

void SitePipeline::setAttitude(const AttitudeObservation& attitude) {
  for (auto& p : pipelines_) p->setAttitude(attitude);
}

void SitePipeline::reset() {
  for (auto& p : pipelines_) p->reset();
  track_.reset();
  previous_track_.reset();
  ran_.assign(pipelines_.size(), 1);
}

std::optional<SitePipeline::Continuation> SitePipeline::continuationOf(
    std::size_t k, const FrameInfo& info) const {
  if (!track_ || info.sequence <= track_->sequence) return std::nullopt;
  const VisionConfig& c = config();
  // Only a fix recent enough for a set's own track to be tracked from (Pipeline::recentFix).
  const double dt = static_cast<double>(info.stamp_ns - track_->stamp_ns) * 1e-9;
  const std::uint64_t frames_since = info.sequence - track_->sequence - 1;
  if (!(dt > 0 && dt <= c.plausibility.loss_timeout_s) ||
      frames_since >= static_cast<std::uint64_t>(c.tracking.max_age_frames)) {
    return std::nullopt;
  }
  const LedSet& set = site_.sets[k];
  auto predicted = predictedFix(set, *track_, c.camera);
  if (!predicted) return std::nullopt;
  // A set whose own track continues the site fix keeps it (the published set's own pose, or
  // another set tracked alongside it); one with no track, or a track of another pose (one the
  // site refused: a wrong triple that did not continue the fix), follows the site fix.
  if (const auto own = pipelines_[k]->recentFix(info.stamp_ns)) {
    if (sameCameraPose(*own, *predicted, c.rivals, params_)) return std::nullopt;
  }
  const double step =
      previous_track_ ? predictedImageStepPx(set, *previous_track_, *track_, c.camera) : 0.0;
  return Continuation{*predicted, frames_since, step};
}

Fix SitePipeline::process(const cv::Mat& frame, const FrameInfo& info) {
  if (pipelines_.size() == 1) {
    // Today's one-set path, untouched.
    Fix f = pipelines_.front()->process(frame, info);
    last_index_ = 0;
    f.led_set = hasPose(f) ? static_cast<std::uint8_t>(site_.sets.front().id) : kNoLedSet;
    f.leds_in_pose = hasPose(f) ? 3 : 0;
    return f;
  }
  const VisionConfig& c = config();
  // Continuity: while the last site fix is recent, a set whose LEDs cannot be in view since it
  // gives no fix, and its Pipeline is not run (only a wrong assignment could come of it).
  std::vector<char> run(pipelines_.size(), 1);
  const double dt = track_ ? static_cast<double>(info.stamp_ns - track_->stamp_ns) * 1e-9 : 0.0;
  const bool continuity = track_ && dt > 0 && dt <= params_.continuity_s;
  if (continuity) {
    for (std::size_t k = 0; k < pipelines_.size(); ++k) {
      run[k] = setMayBeInView(site_.sets[k], *track_, dt, view_angle_rad_, c.plausibility, params_);
    }
  }
  ++shared_.frame;
  StageTimings spent;
  none_in_view_ = std::none_of(run.begin(), run.end(), [](char r) { return r != 0; });
  for (std::size_t k = 0; k < pipelines_.size(); ++k) {
    if (!run[k]) {
      results_[k] = Fix{};
      results_[k].sequence = info.sequence;
      results_[k].stamp_ns = info.stamp_ns;
      results_[k].status = FixStatus::NoTriplet;
      results_[k].detail = kOutOfViewDetail;
      continue;
    }
    if (!ran_[k] && continuity) {
      // Coming into view after frames out of it: the set's own track is stale, and its
      // confirmation of a new track is the site's continuity now (resolveSite: the pose must
      // continue the site fix), which is stronger. The learned photometry stays.
      pipelines_[k]->reset();
    }
    if (const auto from = continuationOf(k, info)) {
      pipelines_[k]->continueFrom(from->fix, from->frames_since, from->image_step_px);
    }
    results_[k] = pipelines_[k]->process(frame, info);
    const StageTimings& t = results_[k].timings;
    spent.threshold_us += t.threshold_us;
    spent.blobs_us += t.blobs_us;
    spent.triplet_us += t.triplet_us;
    spent.undistort_us += t.undistort_us;
    spent.resection_us += t.resection_us;
    spent.pose_us += t.pose_us;
    spent.plausibility_us += t.plausibility_us;
    spent.total_us += t.total_us;
  }
  ran_ = run;
  if (none_in_view_) {
    last_index_ = 0;
    return results_.front();
  }
  const SiteChoice choice = resolveSite(results_, track_, c.plausibility, c.rivals, params_);
  last_index_ = static_cast<std::size_t>(choice.index);
  Fix f = results_[last_index_];
  f.timings = spent;
  if (!choice.identified) {
    f.status = FixStatus::Ambiguous;
    f.detail = kUnknownSetDetail;
    f.led_set = kNoLedSet;
    return f;
  }
  if (choice.too_fast) {
    f.status = FixStatus::Implausible;
    f.detail = "moved faster than max_speed_mps since the last fix";
  }
  f.led_set = hasPose(f) ? static_cast<std::uint8_t>(site_.sets[last_index_].id) : kNoLedSet;
  f.leds_in_pose = hasPose(f) ? 3 : 0;
  if (f.valid() && params_.joint_solve && choice.same_pose.size() > 1) {
    // Two (or more) sets in view give this pose: all their LEDs together.
    if (auto j = joinSets(f, results_, choice.same_pose, site_, c, params_)) f = *j;
  }
  if (f.valid()) {
    previous_track_ = track_;
    track_ = SiteTrack{
        f.position_m, f.orientation, f.stamp_ns, choice.index, maxSigmaOf(f.position_cov_m2),
        info.sequence};
  }
  return f;
}

}  // namespace irpos::vision
