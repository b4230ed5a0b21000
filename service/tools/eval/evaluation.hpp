// Accuracy and reliability evaluation: runs frames with ground truth through a pipeline and
// summarises valid-fix rate, wrong-fix rate, 3-D error and time per scenario and distance group.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "handover.hpp"
#include "irpos/body/estimator.hpp"
#include "irpos/vision/fix.hpp"
#include "irpos/vision/geometry.hpp"
#include "irpos/vision/pipeline.hpp"
#include "irpos/vision/site.hpp"

namespace irpos::sim {
class Scenario;
}
namespace irpos::replay {
class ReplayReader;
}

namespace irpos::eval {

// One frame with what is known about it.
struct FrameSample {
  cv::Mat image;                                  // empty if it could not be read (see error)
  vision::FrameInfo info;                         // sequence and capture stamp
  std::optional<vision::Pose> world_from_camera;  // ground truth, if known
  double group_distance_m = 0;                    // row the frame is reported in (0: one row)
  bool fix_expected = true;                       // whether a valid fix is expected
  bool continues_previous = true;    // false: an independent snapshot, the processor restarts
  std::optional<std::string> error;  // why the frame is unusable
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const std::string& name() const = 0;
  virtual std::size_t size() const = 0;
  virtual FrameSample get(std::size_t index) const = 0;
};

// Borrows the scenario / reader, which must outlive the source.
std::unique_ptr<FrameSource> simSource(const sim::Scenario& scenario);
// continuous: the frames form a sequence (false: independent snapshots, the processor restarts).
std::unique_ptr<FrameSource> replaySource(const replay::ReplayReader& reader, std::string name,
                                          bool continuous = true);

// The thing under test: a frame in, a fix out. `restart`: forget earlier frames first (the
// frame does not continue the previous one).
using Processor =
    std::function<vision::Fix(const cv::Mat&, const vision::FrameInfo&, bool restart)>;

// The vehicle body's estimate (irpos_body: mounting, velocity filter) against the truth, when
// Options::body is set. The truth body pose is the true camera pose through the same mounting;
// the truth velocity is the central difference of the truth body positions of the neighbouring
// frames (error ~dt^2/6 * jerk, below 1e-4 m/s on the sim's paths).
// Only frames whose true range (camera to the tripod, or to the nearest LED set) is at most
// Options::body_max_range_m count in the velocity and position figures, when that is set.
struct BodyFigures {
  std::size_t velocity_frames = 0;  // frames with a valid velocity and both neighbours' truth
  double velocity_rms_mps = 0;      // RMS of |v - v_true| over those, m/s
  double velocity_max_mps = 0;      // largest |v - v_true|, m/s
  // Mean normalised estimation error squared, e^T P^-1 e with P the published velocity
  // covariance, over the same frames: 3 when the covariance is honest, larger when it claims
  // more than the filter achieves, smaller when it is too cautious.
  double velocity_nees = 0;
  // Frames with a valid fix whose velocity the estimator did not (yet) call valid.
  std::size_t velocity_invalid_frames = 0;
  double position_rms_m = 0;  // RMS body position error of the valid fixes, metres
  std::size_t restarts = 0;   // filter restarts (reset_counter steps) in this row, any range
  double max_range_m = 0;     // the range limit of these figures, metres (0: none)
};

// With Options::site: the valid fixes solved jointly from several LED sets (Fix::leds_in_pose >
// 3) that have truth, against the single-set fix each joint solve started from (the published
// set's own pose, Options::single_set_position) on the same frames.
struct JointFigures {
  std::size_t frames = 0;       // joint fixes with truth
  double rms_m = 0;             // RMS 3-D error of the joint fixes, metres
  double single_set_rms_m = 0;  // RMS 3-D error of the single-set poses of the same frames, metres
};

// One row of the report: a scenario, or one distance group of it.
struct Row {
  std::string name;                  // scenario or replay name
  double distance_m = 0;             // group (nominal distance); 0 when the scenario has no groups
  std::size_t frames = 0;            // frames processed
  std::size_t expected = 0;          // frames where a valid fix is expected
  std::size_t valid = 0;             // valid fixes on expected frames
  std::size_t valid_unexpected = 0;  // valid fixes where none was expected (e.g. a flash frame)
  std::size_t wrong = 0;             // valid fixes off by more than wrong_fraction of the range
  std::size_t unreadable = 0;        // frames the source could not deliver
  double valid_rate = 0;             // valid / expected
  double wrong_rate = 0;             // wrong / frames
  double rms_error_m = 0;            // RMS 3-D error of the valid fixes with truth, metres
  double rms_error_pct = 0;          // RMS of (3-D error / range), percent
  double max_error_m = 0;            // largest 3-D error of a valid fix, metres
  double median_time_us = 0;         // median wall time per frame in the processor, microseconds
  double p99_time_us = 0;            // 99th percentile of that
  std::map<std::string, std::size_t> statuses;  // fix status name -> count
  // "STATUS: detail" -> count, for frames where a fix was expected and none came (why not).
  std::map<std::string, std::size_t> missed;
  std::optional<BodyFigures> body;  // set when Options::body is
  // With Options::site: valid fixes whose set's LEDs, projected with the true pose, are not where
  // the fix found them (a wrong set, or no such set): each also counts as wrong.
  std::optional<std::size_t> identity_errors;
  // Frames where a fix would otherwise be expected (the truth's fix_expected) but the true camera
  // roll or pitch is beyond the bounds of Options::orientation: the pipeline refuses every pose
  // there by design, so no fix is expected (not in `expected`; a valid fix there is
  // valid_unexpected and is checked for wrong like any other).
  std::size_t beyond_attitude_bounds = 0;
  std::optional<HandoverFigures> handover;  // with Options::site: the hand-overs between sets
  std::optional<JointFigures> joint;        // with Options::site: joint vs single-set fixes
};

struct Options {
  std::size_t max_frames = 0;      // 0: all frames of the source
  double wrong_fraction = 0.05;    // a valid fix off by more than this fraction of range is wrong
  vision::Pose world_from_tripod;  // for the range of a frame
  // Several LED sets (sim::scenarioSite): the identity of every valid fix is checked (Row::
  // identity_errors) and the range is to the fix's set. `camera` projects the LEDs for that.
  std::optional<vision::SiteMap> site;
  vision::CameraModel camera = vision::CameraModel::reference();
  double identity_px = 3.0;  // the fix's image points within this of its set's true LEDs
  // The pipeline's level-flight prior (vision::OrientationPrior, its roll/pitch bounds): frames
  // whose true attitude it refuses are not counted as "fix possible" (Row::
  // beyond_attitude_bounds). The default bounds are none beyond the pipeline's own default.
  vision::OrientationPrior orientation;
  // With a site: for a joint fix, the position of the single-set fix it was solved from (the
  // pipeline's own result for Fix::led_set), for JointFigures; unset: no joint figures.
  std::function<std::optional<Eigen::Vector3d>(const vision::Fix&)> single_set_position;
  // A simulated flight-controller IMU: frames with ground truth get FrameInfo::attitude, the true
  // gravity direction turned by a fixed mounting error and by per-frame noise of this 1-sigma,
  // degrees. <= 0: no attitude (as without a flight-controller link).
  double imu_sigma_deg = 0;
  double imu_mount_error_deg = 1.0;  // fixed camera-to-IMU misalignment, degrees
  // The vehicle: mounting and filter of a body::BodyEstimator run over the fixes (reset where a
  // frame does not continue the previous one); unset: no body figures.
  std::optional<body::EstimatorParams> body;
  // > 0: the body figures count only frames whose true range is at most this, metres (the
  // issue's velocity target is stated for <= 8 m); the filter still runs on every frame.
  double body_max_range_m = 0;
  // Set: every frame's body estimate and truth appended as CSV rows (BodyTrack::writeCsv,
  // header kBodyCsvHeader); borrowed, the caller opens and closes it.
  std::FILE* body_csv = nullptr;
  // Called now and then with (frames done, frames total), for progress output.
  std::function<void(std::size_t, std::size_t)> progress;
  // Called for every wrong fix with (frame index, the frame, the fix), for diagnosis.
  std::function<void(std::size_t, const FrameSample&, const vision::Fix&)> on_wrong;
  // Called for each frame where a fix is expected and none is valid (its index, sample, fix).
  std::function<void(std::size_t, const FrameSample&, const vision::Fix&)> on_missed;
};

// The attitude a flight controller's IMU would report for a camera at world_from_camera (see
// Options::imu_sigma_deg); deterministic for a given frame index.
vision::AttitudeObservation simulatedImu(const vision::Pose& world_from_camera,
                                         std::int64_t stamp_ns, std::size_t index, double sigma_deg,
                                         double mount_error_deg);

std::vector<Row> evaluate(const FrameSource& source, const Processor& process,
                          const Options& options);

// Report formats. The JSON is {"pipeline": name, "scenarios": [ {row}, ... ]}.
std::string formatTable(const std::vector<Row>& rows);
std::string formatJson(const std::vector<Row>& rows, const std::string& pipeline_name);

}  // namespace irpos::eval
