// Configuration of irpos-service: one YAML file (see service/app/irpos.yaml for every key and its
// default), CLI flags on top, and validate() naming every bad key and value before anything opens.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "irpos/app/source.hpp"
#include "irpos/body/estimator.hpp"
#include "irpos/dds/dds_settings.hpp"
#include "irpos/vision/pipeline.hpp"

namespace irpos::app {

// The `dds` section: what every irpos binary on the domain reads (dds::DdsSettings), plus the
// service's own key.
struct DdsSettings : dds::DdsSettings {
  std::string frame_id = "irpos_tripod";  // header.frame_id of the published poses
};

// Defaults: a setting that a library also has takes the library's default (from its option
// struct or constant), so a default lives in one place; DEVELOPERS.md, "Configuration".

// Manual camera controls for v4l2: sources. The paper relies on a very short manual exposure, so
// the LEDs are the only bright things in the image; auto exposure would wash them out.
struct V4l2Settings {
  int exposure_us = kDefaultExposureUs;  // exposure time, microseconds (1..1000000)
  int gain = kDefaultGain;  // analogue gain, device units (>= 0; the driver clamps to its range)
};

// The vision parameters that matter in the field, mapped onto vision::VisionConfig (defaults:
// vision::PlausibilityParams, vision::TrackingParams, vision::VisionConfig).
struct VisionSettings {
  Eigen::Vector3d tripod_translation_m = Eigen::Vector3d::Zero();  // tripod origin, world frame
  // Tripod orientation in the world frame, degrees, applied as R = Rz(yaw) Ry(pitch) Rx(roll).
  double tripod_yaw_deg = 0;
  double tripod_pitch_deg = 0;
  double tripod_roll_deg = 0;
  vision::LedLayout leds;  // LED positions, tripod frame, metres
  // Flight volume lower and upper corner, world frame, metres.
  Eigen::Vector3d volume_min_m = vision::PlausibilityParams{}.volume_min_m;
  Eigen::Vector3d volume_max_m = vision::PlausibilityParams{}.volume_max_m;
  double max_speed_mps = vision::PlausibilityParams{}.max_speed_mps;  // faster: implausible, m/s
  bool tracking = vision::TrackingParams{}.enabled;  // search near the last fix first
  // LED plane above a reflecting floor, metres (0: no floor).
  double led_height_above_floor_m = vision::VisionConfig{}.led_height_above_floor_m;
  // Re-acquisition (vision::PlausibilityParams): a loss longer than loss_timeout_s (s) ends the
  // track; a new one is published after confirm_frames (1..3) consistent frames.
  double loss_timeout_s = vision::PlausibilityParams{}.loss_timeout_s;
  int confirm_frames = vision::PlausibilityParams{}.confirm_frames;
  // Camera roll about its optical axis and pitch of the axis, bounds, degrees (orientation prior).
  double max_abs_roll_deg = vision::OrientationPrior{}.max_abs_roll_deg;
  double max_abs_pitch_deg = vision::OrientationPrior{}.max_abs_pitch_deg;
  // Rounder than this to be an LED (vision::TripletParams).
  double max_elongation = vision::TripletParams{}.max_elongation;
  // Every rival resected (vision::TripletParams::max_ranked): 0 off (default), 1..128: the rivals
  // of the best plausible triple are resected down to this rank, and a frame whose rivals go on
  // beyond it gives no fix.
  int max_ranked_triples = vision::TripletParams{}.max_ranked;
  // Neighbour rivals (vision::TripletParams::max_neighbour_rivals): after a full-frame search
  // chose a pose, up to this many triples sharing two of its blobs are resected whatever their
  // rank, and another plausible pose among them makes the frame AMBIGUOUS. 0: off.
  int max_neighbour_rivals = vision::TripletParams{}.max_neighbour_rivals;
  // Spread check (vision::PhotometricParams::max_spread_chi2): the chi^2 (2 degrees of freedom)
  // of the part of the three blobs' size excesses they do not share, at most; above it the pose
  // is no fix but a rival (a stray standing in for a hidden LED). 0: off.
  double max_spread_chi2 = vision::PhotometricParams{}.max_spread_chi2;
  // Ambiguity rule (vision::RivalParams): poses closer than same_pose_m + same_pose_range_fraction
  // * range are one pose; a rival within evidence_margin of the best evidence makes it ambiguous.
  double same_pose_m = vision::RivalParams{}.same_pose_m;
  double same_pose_range_fraction = vision::RivalParams{}.same_pose_range_fraction;
  double evidence_margin = vision::RivalParams{}.evidence_margin;
  // After a frame two plausible poses explained, no fix for this long, seconds (0: off): the
  // survivor of the two may be the look-alike (vision::RivalParams::ambiguity_memory_s).
  double ambiguity_memory_s = vision::RivalParams{}.ambiguity_memory_s;
  // Entries of the learned map of static IR sources (vision::StrayMapParams::max_entries, 0: no
  // map): a pose that puts a mapped source where no blob is, or an LED where one appears, is no
  // fix.
  int stray_map_entries = vision::StrayMapParams{}.max_entries;
};

// Recording of the processed frames into a replay folder and/or an MCAP file
// (runtime::RecorderSink, one per target).
struct RecordSettings {
  std::string dir;        // replay folder to record into; empty: no recording
  std::string mcap;       // MCAP file to record into (created or replaced); empty: none
  int queue_frames = 64;  // frames waiting for the disk at most (1..10000); more are dropped
};

// The embedded dashboard server (dashboard/README.md).
struct DashboardSettings {
  bool enabled = true;                // serve the dashboard at all
  std::string address = "127.0.0.1";  // IP address to bind; beyond loopback is an explicit choice
  int port = 8080;                    // TCP port, 0..65535 (0: ephemeral, logged)
  std::string token;                  // access token ([A-Za-z0-9._~-]); empty: none
  std::string tls_cert;  // HTTPS/WSS: PEM certificate (chain) file; empty (and tls_key): HTTP
  std::string tls_key;   // its unencrypted PEM private key file
  bool tls_redirect_http = true;  // with TLS: plain HTTP requests get 308 to https://, else 400
  // Host names the browser may use besides localhost, 127.0.0.1, ::1 and `address` (the Host
  // and Origin checks against DNS rebinding and cross-site requests).
  std::vector<std::string> allowed_hosts;
  int max_clients = 16;   // TCP connections at once (1..1000)
  std::string web_root;   // folder of the page; empty: installed or source dashboard/web
  double max_fps = 15;    // MJPEG rate cap per client and for the encoder (0.1..120)
  int jpeg_quality = 80;  // JPEG quality of the stream (1..100)
};

// The vehicle's attitude from its flight controller's IMU (ROS 2 sensor_msgs/Imu, e.g. MAVROS
// /mavros/imu/data), for the vision core's orientation prior (docs/vision.md). Body frame as
// REP 103: x forward, y left, z up (FLU); world z up (ENU, as MAVROS publishes).
struct AttitudeSettings {
  bool enable = false;  // subscribe at all
  // Absolute ROS 2 topic name, e.g. "/mavros/imu/data"; empty: /[<vehicle>/]<namespace>/imu.
  std::string topic;
  // The camera's mounting in the body frame, [roll, pitch, yaw], degrees, applied as
  // R = Rz(yaw) Ry(pitch) Rx(roll) to a camera that at [0, 0, 0] looks along body x with image x
  // along body -y and image y along body -z (level, forward). Pitch +30: looks 30 deg down.
  Eigen::Vector3d camera_from_body_rpy_deg = Eigen::Vector3d::Zero();
  // 1-sigma of the attitude, degrees, for messages whose orientation_covariance is all zero
  // ("unknown" in ROS); a message's own roll/pitch variance is used otherwise.
  double sigma_deg = 2.0;
};

// The installation's learned LED photometry (docs/vision.md "Learned photometry"), kept across
// restarts: without it the model is unlearned, and its check off, for the first hundred fixes.
struct PhotometrySettings {
  // JSON file the learned model is loaded from at start and saved to while it learns and at
  // stop (written atomically). Empty: learned afresh on every start. A file that exists but
  // cannot be used stops the start (exit 2); a missing one is a first start.
  std::string state_file;
  double save_period_s = 60;  // at most one save per this many seconds while learning (1..86400)
};

// The vehicle the camera is mounted on (issue #14): irpos/body, irpos/odom, /tf and PX4's topic
// carry the pose of its body frame (REP 103 FLU: x forward, y left, z up) in the world frame
// (dds.frame_id, ENU), derived from the camera's through this mounting. irpos/fix stays the
// camera's.
struct VehicleSettings {
  std::string body_frame_id = "base_link";  // child_frame_id of the body outputs (tf frame)
  // body_from_camera's rotation, one of the two (neither: the forward-looking camera):
  // [roll, pitch, yaw] degrees, R = Rz(yaw) Ry(pitch) Rx(roll) applied to the forward-looking
  // camera (body::bodyFromCameraRpy, as attitude.camera_from_body_rpy_deg) ...
  std::optional<Eigen::Vector3d> rpy_deg;
  // ... or the rotation of the optical frame (x right, y down, z forward) into the body frame as
  // a unit quaternion [x, y, z, w] (the ROS order); the forward-looking camera is
  // [-0.5, 0.5, -0.5, 0.5].
  std::optional<Eigen::Vector4d> quaternion_xyzw;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // camera optical centre in the body, m
};

// The ROS 2 odometry outputs of the body estimate.
struct OdometrySettings {
  bool enable = true;  // publish irpos/odom (nav_msgs/Odometry) for every valid fix
  bool tf = false;     // publish /tf (tf2_msgs/TFMessage): world -> body for every valid fix
  // The velocity filter's jerk noise density, m^2/s^5 (body::VelocityFilterParams); its stale
  // timeout is vision.loss_timeout_s.
  double jerk_psd_m2ps5 = body::VelocityFilterParams{}.jerk_psd_m2ps5;
  // The velocity counts as valid only while its largest 1-sigma is at most this, m/s
  // (body::VelocityFilterParams::valid_sigma_mps); otherwise every output marks it unknown.
  double velocity_valid_sigma_mps = body::VelocityFilterParams{}.valid_sigma_mps;
};

// PX4 over DDS: px4_msgs/VehicleOdometry on [<namespace>/]fmu/in/vehicle_visual_odometry, the
// topic PX4's uXRCE-DDS bridge feeds to EKF2 as external vision.
struct Px4Settings {
  bool enable = false;  // publish the topic
  // PX4 multi-vehicle namespace, e.g. px4_1 (UXRCE_DDS_NS / the instance); empty: none.
  std::string ns;
  // POSE_FRAME_ of the message: "frd" (world-fixed, arbitrary heading: our world frame's y axis
  // becomes x) or "ned" (only when the world frame's y axis points to true north).
  std::string pose_frame = "frd";
};

struct ServiceConfig {
  // Frame source: sim:<scenario>, dir:<replay folder>, file:<video>, v4l2:/dev/videoN.
  std::string source = "sim:figure_eight";
  // Camera calibration file (vision::loadCameraModel); empty: a replay folder's calibration.yaml,
  // else the reference camera.
  std::string calibration;
  // Site map file (app/site_map.hpp): several LED sets over one flight area; empty: the one
  // tripod of `vision` (vision.tripod, vision.leds), as without a map.
  std::string site;
  bool sim_loop = true;  // YAML sim.loop: restart a sim: scenario at its end (run until stopped)
  // A source that is not live (sim:, dir:, file:; source.hpp's table) waits for the vision thread,
  // so every frame is processed (a replay gives the recorded fixes). true: it runs at its own
  // pace like a camera, and frames the vision thread has not taken are dropped (latest wins).
  // Live sources always drop.
  bool drop_late_frames = false;
  // A camera (v4l2:, gst:) that gives no frame for this long is lost and reopened with backoff:
  // a network camera that stops sending without closing the stream, seconds (0: never; 0.1..3600).
  double camera_stall_timeout_s = kDefaultCameraStallTimeoutS;
  V4l2Settings v4l2;              // manual exposure and gain for v4l2: sources
  DdsSettings dds;                // DDS domain, topic names, transport
  double status_period_s = 1.0;   // period of the status topic, seconds (0.1..60)
  VisionSettings vision;          // tripod pose, LEDs, flight volume, speed, tracking, floor
  RecordSettings record;          // --record, --record-mcap: a replay folder, an MCAP file
  DashboardSettings dashboard;    // the embedded HTTP/WebSocket dashboard
  AttitudeSettings attitude;      // the vehicle's IMU attitude in, for the orientation prior
  VehicleSettings vehicle;        // the camera's mounting on the vehicle, the body frame's name
  OdometrySettings odometry;      // irpos/odom and /tf
  Px4Settings px4;                // PX4's vehicle_visual_odometry over DDS
  PhotometrySettings photometry;  // the learned LED photometry's file
};

// A config file that cannot be read or has unknown keys or wrongly typed values. The message has
// one line per problem, each naming the file and the YAML key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a YAML file; keys left out keep their defaults. Unknown keys are errors (a typo must not
// be silently ignored). Ranges are checked by validate(), not here.
ServiceConfig loadConfig(const std::string& path);
// The same for YAML text; `name` stands for the file in messages.
ServiceConfig parseConfig(const std::string& yaml, const std::string& name = "<config>");

// CLI flags that override the file; unset fields leave the config as it is.
struct Overrides {
  std::optional<std::string> source;
  std::optional<std::string> calibration;
  std::optional<std::string> site;
  std::optional<bool> sim_loop;
  std::optional<bool> drop_late_frames;
  std::optional<int> exposure_us;
  std::optional<int> gain;
  dds::DdsOverrides dds;  // --domain-id, --namespace, --vehicle, --udp-only, --xml-profiles
  std::optional<std::string> frame_id;
  std::optional<double> status_period_s;
  std::optional<bool> tracking;
  std::optional<std::string> record_dir;
  std::optional<std::string> record_mcap;
  std::optional<bool> dashboard_enabled;
  std::optional<std::string> dashboard_address;
  std::optional<int> dashboard_port;
  std::optional<std::string> dashboard_token;
  std::optional<std::string> dashboard_web_root;
  std::optional<double> dashboard_max_fps;
};
void applyOverrides(ServiceConfig& config, const Overrides& overrides);

// Every problem, one entry each, naming the YAML key and the bad value, e.g.
// "dds.domain_id: 300 is out of range 0..232". Empty if the config is usable. Loads the
// calibration file to check it.
std::vector<std::string> validate(const ServiceConfig& config);

// The tripod pose in the world frame from translation and yaw/pitch/roll.
vision::Pose worldFromTripod(const VisionSettings& vision);
// The camera of the frames: the calibration file if set, else a dir: source's calibration.yaml,
// else the reference camera. Throws vision::CalibrationError (or replay::ReplayError).
vision::CameraModel resolveCamera(const ServiceConfig& config);
// The options for the service's source: loop, exposure and gain from the config; the camera and
// tripod of the pipeline (resolveCamera), so simulated frames match what the pipeline expects.
SourceOptions sourceOptions(const ServiceConfig& config, const vision::CameraModel& camera);
// A source that defines its own flight area (SourceScheme::site, e.g. sim:hall): its flight
// volume, level-flight bounds and floor replace the config's (config.vision), and its site map
// is returned for the pipeline; nullopt (config unchanged) for any other source. For a
// validated config (validate() refuses a site map file beside such a source).
std::optional<vision::SiteMap> applySourceSite(ServiceConfig& config);
// Whether frames the vision thread has not taken yet are dropped (latest wins): for a live source,
// or when drop_late_frames asks for it. Otherwise the source waits (back-pressure).
bool dropsLateFrames(const ServiceConfig& config);
// The body estimator's mounting (vehicle.*) and filter (odometry.jerk_psd_m2ps5,
// vision.loss_timeout_s as the stale timeout). For a validated config.
body::EstimatorParams bodyEstimatorParams(const ServiceConfig& config);
// vision::VisionConfig for the pipeline: defaults, with the settings above and the camera.
vision::VisionConfig toVisionConfig(const ServiceConfig& config, const vision::CameraModel& camera);

}  // namespace irpos::app
