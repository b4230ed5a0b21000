// validate() and resolveCamera(): the checks that need more than the YAML types.
#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string_view>

#include "irpos/app/config.hpp"
#include "irpos/app/site_map.hpp"
#include "irpos/app/source.hpp"
#include "irpos/body/mounting.hpp"
#include "irpos/common/excerpt.hpp"
#include "irpos/common/ros_name.hpp"

namespace irpos::app {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// An outside value in a message: quoted, control characters shown, cut when long.
std::string q(const std::string& v) {
  return common::quoteValue(v);
}

// A problem line stays readable whatever value it echoes (e.g. a 10 MB source URI).
constexpr std::size_t kMaxProblemChars = 400;

std::string fmt(const Eigen::Vector3d& v) {
  return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]";
}

std::vector<std::string> validateDashboard(const DashboardSettings& d) {
  std::vector<std::string> e;
  in6_addr ip{};
  if (inet_pton(AF_INET, d.address.c_str(), &ip) != 1 &&
      inet_pton(AF_INET6, d.address.c_str(), &ip) != 1) {
    e.push_back("dashboard.address: " + q(d.address) + " is not an IPv4 or IPv6 address");
  }
  if (d.port < 0 || d.port > 65535) {
    e.push_back("dashboard.port: " + std::to_string(d.port) + " is out of range 0..65535");
  }
  for (const char ch : d.token) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) &&
        std::string_view("._~-").find(ch) == std::string_view::npos) {
      e.push_back("dashboard.token: has " + q(std::string(1, ch)) +
                  "; use letters, digits and . _ ~ - only");
      break;
    }
  }
  for (const std::string& h : d.allowed_hosts) {
    in6_addr addr{};
    const bool is_ip = inet_pton(AF_INET6, h.c_str(), &addr) == 1;
    const bool name = !h.empty() && h.size() <= 253 && std::all_of(h.begin(), h.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '.';
    });
    if (!is_ip && !name) {
      e.push_back("dashboard.allowed_hosts: " + q(h) +
                  " is not a host name or address (letters, digits, '-', '.'; no port)");
    }
  }
  if (d.max_clients < 1 || d.max_clients > 1000) {
    e.push_back("dashboard.max_clients: " + std::to_string(d.max_clients) +
                " is out of range 1..1000");
  }
  std::error_code ec;
  if (!d.web_root.empty() && !std::filesystem::is_directory(d.web_root, ec)) {
    e.push_back("dashboard.web_root: " + q(d.web_root) + " is not a folder");
  }
  if (!(d.max_fps >= 0.1 && d.max_fps <= 120)) {
    e.push_back("dashboard.max_fps: " + fmt(d.max_fps) + " is out of range 0.1..120");
  }
  if (d.jpeg_quality < 1 || d.jpeg_quality > 100) {
    e.push_back("dashboard.jpeg_quality: " + std::to_string(d.jpeg_quality) +
                " is out of range 1..100");
  }
  return e;
}

// Checked whether or not attitude.enable is set: a file that turns it on later must not then
// fail on a key nobody looked at.
std::vector<std::string> validateAttitude(const AttitudeSettings& a) {
  std::vector<std::string> e;
  const std::string_view topic = a.topic;
  if (!topic.empty() && (topic.front() != '/' || !common::isValidRosName(topic.substr(1)))) {
    e.push_back(common::rosNameError("attitude.topic:", topic) +
                "; expected an absolute ROS 2 topic name such as /mavros/imu/data, or empty for "
                "/[<vehicle>/]<namespace>/imu");
  }
  const Eigen::Vector3d& rpy = a.camera_from_body_rpy_deg;
  if (!(rpy.array().abs() <= 180).all()) {  // also NaN
    e.push_back("attitude.camera_from_body_rpy_deg: " + fmt(rpy) +
                " must be [roll, pitch, yaw] within [-180, 180] degrees");
  }
  if (!(a.sigma_deg >= 0 && a.sigma_deg <= 45)) {
    e.push_back("attitude.sigma_deg: " + fmt(a.sigma_deg) + " must be in [0, 45] degrees");
  }
  return e;
}

// vehicle.*, odometry.* and px4.* (issue #14), checked whether or not an output is on.
std::vector<std::string> validateBody(const ServiceConfig& c) {
  std::vector<std::string> e;
  const VehicleSettings& v = c.vehicle;
  const std::string frame = v.body_frame_id;
  if (!common::isValidRosName(frame)) {
    e.push_back(common::rosNameError("vehicle.body_frame_id:", frame) +
                "; expected a tf frame name such as base_link");
  } else if (frame == c.dds.frame_id) {
    e.push_back("vehicle.body_frame_id: " + q(frame) +
                " is the world frame (dds.frame_id); the body needs a frame of its own");
  }
  if (v.rpy_deg && v.quaternion_xyzw) {
    e.push_back("vehicle.body_from_camera: both rpy_deg and quaternion are set; set one of them");
  }
  if (v.rpy_deg && !(v.rpy_deg->array().abs() <= 180).all()) {  // also NaN
    e.push_back("vehicle.body_from_camera.rpy_deg: " + fmt(*v.rpy_deg) +
                " must be [roll, pitch, yaw] within [-180, 180] degrees");
  }
  if (v.quaternion_xyzw) {
    const Eigen::Vector4d& qv = *v.quaternion_xyzw;
    if (!qv.allFinite() || !(std::abs(qv.norm() - 1.0) <= 1e-3)) {
      e.push_back("vehicle.body_from_camera.quaternion: [" + fmt(qv[0]) + ", " + fmt(qv[1]) + ", " +
                  fmt(qv[2]) + ", " + fmt(qv[3]) +
                  "] must be a unit quaternion [x, y, z, w] (norm 1 within 0.001)");
    }
  }
  if (!(v.offset_m.array().abs() <= 10).all()) {
    e.push_back("vehicle.body_from_camera.offset_m: " + fmt(v.offset_m) +
                " must be within 10 m of the body origin on each axis");
  }
  const double jerk = c.odometry.jerk_psd_m2ps5;
  if (!(jerk > 0 && jerk <= 1e4)) {
    e.push_back("odometry.jerk_psd_m2ps5: " + fmt(jerk) + " must be in (0, 10000] m^2/s^5");
  }
  const double valid_sigma = c.odometry.velocity_valid_sigma_mps;
  if (!(valid_sigma > 0 && valid_sigma <= 100)) {
    e.push_back("odometry.velocity_valid_sigma_mps: " + fmt(valid_sigma) +
                " must be in (0, 100] m/s");
  }
  if (!c.px4.ns.empty() && !common::isValidRosName(c.px4.ns)) {
    e.push_back(common::rosNameError("px4.namespace:", c.px4.ns) +
                "; expected a PX4 namespace such as px4_1, or empty");
  }
  if (c.px4.pose_frame != "frd" && c.px4.pose_frame != "ned") {
    e.push_back("px4.pose_frame: " + q(c.px4.pose_frame) + " must be frd or ned");
  }
  return e;
}

}  // namespace

std::vector<std::string> validate(const ServiceConfig& c) {
  std::vector<std::string> e;
  const auto range = [&e](const std::string& key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      e.push_back(key + ": " + fmt(v) + " is out of range " + fmt(lo) + ".." + fmt(hi));
    }
  };
  const auto finite = [&e](const std::string& key, double v) {
    if (!std::isfinite(v)) e.push_back(key + ": " + fmt(v) + " is not a finite number");
  };
  const auto finite3 = [&e](const std::string& key, const Eigen::Vector3d& v) {
    if (!v.allFinite()) e.push_back(key + ": " + fmt(v) + " is not finite");
  };

  try {
    const SourceUri uri = parseSourceUri(c.source);
    if (uri.kind->check != nullptr) {
      for (const std::string& p : uri.kind->check(uri.target)) {
        e.push_back("source: " + q(c.source) + " " + p);
      }
    }
    // Two site maps would be two scenes: the frames show the source's.
    if (!c.site.empty() && uri.kind->site != nullptr) {
      if (const auto own = uri.kind->site(uri.target)) {
        e.push_back("site: " + q(c.site) + " given, but source " + q(c.source) +
                    " brings its own site map (" + std::to_string(own->map.sets.size()) +
                    " LED sets): leave site empty");
      }
    }
  } catch (const SourceError& ex) {
    e.push_back(std::string("source: ") + ex.what());
  }
  if (!c.calibration.empty()) {
    try {
      vision::loadCameraModel(c.calibration);
    } catch (const std::exception& ex) {
      e.push_back("calibration: " + q(c.calibration) + ": " + ex.what());
    }
  }
  if (!c.site.empty()) {
    vision::SiteMap site;
    for (const std::string& p : loadSiteMap(c.site, site)) e.push_back("site: " + p);
  }
  // 0 turns the stall check off; otherwise from a tenth of a second (a few frames) to an hour.
  if (c.camera_stall_timeout_s != 0) {
    range("camera_stall_timeout_s", c.camera_stall_timeout_s, 0.1, 3600);
  }
  range("v4l2.exposure_us", c.v4l2.exposure_us, 1, 1000000);
  range("v4l2.gain", c.v4l2.gain, 0, 1000000);
  for (std::string& p : dds::validateDdsSettings(c.dds)) e.push_back(std::move(p));
  if (c.dds.frame_id.empty() || c.dds.frame_id.find_first_of(" \t\r\n") != std::string::npos) {
    e.push_back("dds.frame_id: " + q(c.dds.frame_id) + " must be non-empty without spaces");
  }
  range("status_period_s", c.status_period_s, 0.1, 60);
  range("record.queue_frames", c.record.queue_frames, 1, 10000);
  for (std::string& p : validateDashboard(c.dashboard)) e.push_back(std::move(p));
  for (std::string& p : validateAttitude(c.attitude)) e.push_back(std::move(p));
  range("photometry.save_period_s", c.photometry.save_period_s, 1, 86400);
  // A file's folder must exist: a typo would otherwise only show at the first save (a minute
  // in) or the first recorded frame.
  auto fileToWrite = [&](const std::string& key, const std::string& path) {
    if (path.empty()) return;
    const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      e.push_back(key + ": " + q(path) + " is a folder, not a file");
    } else if (!std::filesystem::is_directory(folder, ec)) {
      e.push_back(key + ": " + q(path) + " is in " + q(folder.string()) +
                  ", which is not a folder");
    }
  };
  fileToWrite("photometry.state_file", c.photometry.state_file);
  fileToWrite("record.mcap", c.record.mcap);
  for (std::string& p : validateBody(c)) e.push_back(std::move(p));
  // One camera, one mounting: the attitude prior and the body outputs must not disagree on it.
  const bool vehicle_rotation =
      c.vehicle.rpy_deg.has_value() || c.vehicle.quaternion_xyzw.has_value();
  if (vehicle_rotation && !c.attitude.camera_from_body_rpy_deg.isZero() &&
      c.attitude.camera_from_body_rpy_deg.allFinite()) {
    const Eigen::Quaterniond body = bodyEstimatorParams(c).mounting.body_from_camera.rotation;
    const Eigen::Quaterniond imu = body::bodyFromCameraRpy(c.attitude.camera_from_body_rpy_deg);
    if (body.coeffs().allFinite() && body.angularDistance(imu) > 1e-3) {
      e.push_back("attitude.camera_from_body_rpy_deg " + fmt(c.attitude.camera_from_body_rpy_deg) +
                  " and vehicle.body_from_camera are the same camera's mounting but differ; set "
                  "only vehicle.body_from_camera");
    }
  }
  // record.dir is not checked here: a folder that cannot be written is reported by the recorder
  // (path and reason) while the service goes on publishing.

  const VisionSettings& v = c.vision;
  finite3("vision.tripod.translation_m", v.tripod_translation_m);
  finite("vision.tripod.yaw_deg", v.tripod_yaw_deg);
  finite("vision.tripod.pitch_deg", v.tripod_pitch_deg);
  finite("vision.tripod.roll_deg", v.tripod_roll_deg);
  finite3("vision.leds.right_m", v.leds.right_m);
  finite3("vision.leds.front_m", v.leds.front_m);
  finite3("vision.leds.left_m", v.leds.left_m);
  if (v.leds.right_m.allFinite() && v.leds.left_m.allFinite() &&
      (v.leds.right_m - v.leds.left_m).norm() < 1e-3) {
    e.push_back("vision.leds: right_m " + fmt(v.leds.right_m) + " and left_m " +
                fmt(v.leds.left_m) + " coincide");
  }
  finite3("vision.volume_min_m", v.volume_min_m);
  finite3("vision.volume_max_m", v.volume_max_m);
  if (v.volume_min_m.allFinite() && v.volume_max_m.allFinite() &&
      !(v.volume_min_m.array() < v.volume_max_m.array()).all()) {
    e.push_back("vision.volume_min_m: " + fmt(v.volume_min_m) +
                " must be below vision.volume_max_m " + fmt(v.volume_max_m) + " on every axis");
  }
  if (!(v.max_speed_mps > 0) || !std::isfinite(v.max_speed_mps)) {
    e.push_back("vision.max_speed_mps: " + fmt(v.max_speed_mps) + " must be > 0");
  }
  if (!(v.led_height_above_floor_m >= 0) || !std::isfinite(v.led_height_above_floor_m)) {
    e.push_back("vision.led_height_above_floor_m: " + fmt(v.led_height_above_floor_m) +
                " must be >= 0 (0: no reflecting floor)");
  }
  const auto bounded = [&](const std::string& key, double value, double lo, double hi,
                           const std::string& what) {
    if (!(value >= lo && value <= hi)) e.push_back(key + ": " + fmt(value) + " " + what);
  };
  bounded("vision.loss_timeout_s", v.loss_timeout_s, 1e-3, 10, "must be in [0.001, 10] s");
  if (v.confirm_frames < 1 || v.confirm_frames > 3) {
    e.push_back("vision.confirm_frames: " + std::to_string(v.confirm_frames) +
                " must be 1..3 (fixes must be back within 3 frames)");
  }
  bounded("vision.max_abs_roll_deg", v.max_abs_roll_deg, 1, 180, "must be in [1, 180] degrees");
  bounded("vision.max_abs_pitch_deg", v.max_abs_pitch_deg, 1, 90, "must be in [1, 90] degrees");
  bounded("vision.max_elongation", v.max_elongation, 1, 100, "must be in [1, 100]");
  if (v.max_ranked_triples < 0 || v.max_ranked_triples > vision::TripletResult::kRankedCapacity) {
    e.push_back("vision.max_ranked_triples: " + std::to_string(v.max_ranked_triples) +
                " must be 0.." + std::to_string(vision::TripletResult::kRankedCapacity));
  }
  // A frame has at most BlobParams::max_blobs blobs, so a triple at most 3 (max_blobs - 3)
  // neighbours: a larger count is a typo, not a setting.
  const int most_neighbours = 3 * (vision::BlobParams{}.max_blobs - 3);
  if (v.max_neighbour_rivals < 0 || v.max_neighbour_rivals > most_neighbours) {
    e.push_back("vision.max_neighbour_rivals: " + std::to_string(v.max_neighbour_rivals) +
                " must be 0.." + std::to_string(most_neighbours) + " (0: off)");
  }
  if (!(v.max_spread_chi2 >= 0) || !std::isfinite(v.max_spread_chi2)) {
    e.push_back("vision.max_spread_chi2: " + fmt(v.max_spread_chi2) +
                " must be finite and >= 0 (0: off)");
  }
  bounded("vision.same_pose_m", v.same_pose_m, 0, 10, "must be in [0, 10] m");
  bounded("vision.same_pose_range_fraction", v.same_pose_range_fraction, 0, 1, "must be in [0, 1]");
  bounded("vision.evidence_margin", v.evidence_margin, 0, 10, "must be in [0, 10]");
  bounded("vision.ambiguity_memory_s", v.ambiguity_memory_s, 0, 10, "must be in [0, 10] s");
  if (v.stray_map_entries < 0 || v.stray_map_entries > 4096) {
    e.push_back("vision.stray_map_entries: " + std::to_string(v.stray_map_entries) +
                " must be 0..4096");
  }
  if (e.empty()) {
    // Anything the vision core refuses beyond the checks above (reported with its own names).
    std::istringstream why(vision::validate(toVisionConfig(c, vision::CameraModel::reference())));
    for (std::string line; std::getline(why, line);) {
      if (!line.empty()) e.push_back("vision: " + line);
    }
  }
  for (std::string& line : e) {
    if (line.size() > kMaxProblemChars) {
      line = line.substr(0, kMaxProblemChars) + "... (" + std::to_string(line.size()) + " bytes)";
    }
  }
  return common::capProblems(std::move(e));
}

vision::CameraModel resolveCamera(const ServiceConfig& c) {
  const SourceUri uri = parseSourceUri(c.source);
  std::string name = "calibration '" + c.calibration + "'";
  std::optional<vision::CameraModel> camera;
  if (!c.calibration.empty()) {
    camera = vision::loadCameraModel(c.calibration);
  } else if (uri.kind->calibration != nullptr && (camera = uri.kind->calibration(uri.target))) {
    name = "its calibration.yaml";
  } else {
    camera = vision::CameraModel::reference();
    name = "the reference camera (no calibration given, none in the folder)";
  }
  // Said once here, at start, rather than as BAD_INPUT on every frame without a log line.
  if (uri.kind->frame_size_problem != nullptr) {
    if (const auto why = uri.kind->frame_size_problem(uri.target, *camera, name)) {
      throw vision::CalibrationError(*why);
    }
  }
  return *camera;
}

}  // namespace irpos::app
