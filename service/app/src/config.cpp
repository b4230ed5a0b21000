// Table-driven YAML reading (irpos/yaml/table.hpp): every section lists its keys.
#include "irpos/app/config.hpp"

#include "irpos/yaml/table.hpp"

namespace irpos::app {
namespace {

using yaml::Errors;
using yaml::Handler;
using yaml::scalar;
using yaml::section;
using yaml::Table;

Handler vector3(Eigen::Vector3d& out, Errors& errors,
                const char* expected = "[x, y, z] in metres") {
  return [&out, &errors, expected](const YAML::Node& n, const std::string& key) {
    try {
      if (!n.IsSequence() || n.size() != 3) throw YAML::BadConversion(n.Mark());
      for (std::size_t i = 0; i < 3; ++i) out[static_cast<Eigen::Index>(i)] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      errors.push_back(key + ": expected " + expected + ", got " + yaml::describe(n));
    }
  };
}

// An optional fixed-size list of numbers (set when the key is there).
template <int N>
Handler optionalVector(std::optional<Eigen::Matrix<double, N, 1>>& out, Errors& errors,
                       const char* expected) {
  return [&out, &errors, expected](const YAML::Node& n, const std::string& key) {
    try {
      if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) {
        throw YAML::BadConversion(n.Mark());
      }
      Eigen::Matrix<double, N, 1> v;
      for (int i = 0; i < N; ++i) v[i] = n[static_cast<std::size_t>(i)].as<double>();
      out = v;
    } catch (const YAML::Exception&) {
      errors.push_back(key + ": expected " + expected + ", got " + yaml::describe(n));
    }
  };
}

// A list of strings ([a, b] or a block sequence); a single string is a one-name list.
Handler stringList(std::vector<std::string>& out, Errors& errors) {
  return [&out, &errors](const YAML::Node& n, const std::string& key) {
    out.clear();
    if (n.IsNull()) return;
    if (n.IsScalar()) {
      out.push_back(n.Scalar());
      return;
    }
    if (!n.IsSequence()) {
      errors.push_back(key + ": expected a list of names, got " + yaml::describe(n));
      return;
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) {
        errors.push_back(key + "[" + std::to_string(i) + "]: expected a name, got " +
                         yaml::describe(n[i]));
        continue;
      }
      out.push_back(n[i].Scalar());
    }
  };
}

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

}  // namespace

ServiceConfig parseConfig(const std::string& yaml, const std::string& name) {
  ServiceConfig c;
  Errors errors;
  VisionSettings& v = c.vision;
  const Table tripod{{"translation_m", vector3(v.tripod_translation_m, errors)},
                     {"yaw_deg", scalar(v.tripod_yaw_deg, errors)},
                     {"pitch_deg", scalar(v.tripod_pitch_deg, errors)},
                     {"roll_deg", scalar(v.tripod_roll_deg, errors)}};
  const Table leds{{"right_m", vector3(v.leds.right_m, errors)},
                   {"front_m", vector3(v.leds.front_m, errors)},
                   {"left_m", vector3(v.leds.left_m, errors)}};
  const Table vision{{"tripod", section(tripod, errors)},
                     {"leds", section(leds, errors)},
                     {"volume_min_m", vector3(v.volume_min_m, errors)},
                     {"volume_max_m", vector3(v.volume_max_m, errors)},
                     {"max_speed_mps", scalar(v.max_speed_mps, errors)},
                     {"tracking", scalar(v.tracking, errors)},
                     {"led_height_above_floor_m", scalar(v.led_height_above_floor_m, errors)},
                     {"loss_timeout_s", scalar(v.loss_timeout_s, errors)},
                     {"confirm_frames", scalar(v.confirm_frames, errors)},
                     {"max_abs_roll_deg", scalar(v.max_abs_roll_deg, errors)},
                     {"max_abs_pitch_deg", scalar(v.max_abs_pitch_deg, errors)},
                     {"max_elongation", scalar(v.max_elongation, errors)},
                     {"max_ranked_triples", scalar(v.max_ranked_triples, errors)},
                     {"max_neighbour_rivals", scalar(v.max_neighbour_rivals, errors)},
                     {"max_spread_chi2", scalar(v.max_spread_chi2, errors)},
                     {"same_pose_m", scalar(v.same_pose_m, errors)},
                     {"same_pose_range_fraction", scalar(v.same_pose_range_fraction, errors)},
                     {"evidence_margin", scalar(v.evidence_margin, errors)},
                     {"ambiguity_memory_s", scalar(v.ambiguity_memory_s, errors)},
                     {"stray_map_entries", scalar(v.stray_map_entries, errors)}};
  Table dds = dds::ddsSettingsRows(c.dds, errors);
  dds.emplace("frame_id", scalar(c.dds.frame_id, errors));
  const Table sim{{"loop", scalar(c.sim_loop, errors)}};
  const Table record{{"dir", scalar(c.record.dir, errors)},
                     {"mcap", scalar(c.record.mcap, errors)},
                     {"queue_frames", scalar(c.record.queue_frames, errors)}};
  const Table dashboard{{"enabled", scalar(c.dashboard.enabled, errors)},
                        {"address", scalar(c.dashboard.address, errors)},
                        {"port", scalar(c.dashboard.port, errors)},
                        {"token", scalar(c.dashboard.token, errors)},
                        {"tls_cert", scalar(c.dashboard.tls_cert, errors)},
                        {"tls_key", scalar(c.dashboard.tls_key, errors)},
                        {"tls_redirect_http", scalar(c.dashboard.tls_redirect_http, errors)},
                        {"allowed_hosts", stringList(c.dashboard.allowed_hosts, errors)},
                        {"max_clients", scalar(c.dashboard.max_clients, errors)},
                        {"web_root", scalar(c.dashboard.web_root, errors)},
                        {"max_fps", scalar(c.dashboard.max_fps, errors)},
                        {"jpeg_quality", scalar(c.dashboard.jpeg_quality, errors)}};
  const Table v4l2{{"exposure_us", scalar(c.v4l2.exposure_us, errors)},
                   {"gain", scalar(c.v4l2.gain, errors)}};
  const Table attitude{
      {"enable", scalar(c.attitude.enable, errors)},
      {"topic", scalar(c.attitude.topic, errors)},
      {"camera_from_body_rpy_deg",
       vector3(c.attitude.camera_from_body_rpy_deg, errors, "[roll, pitch, yaw] in degrees")},
      {"sigma_deg", scalar(c.attitude.sigma_deg, errors)}};
  const Table photometry{{"state_file", scalar(c.photometry.state_file, errors)},
                         {"save_period_s", scalar(c.photometry.save_period_s, errors)}};
  const Table body_from_camera{
      {"rpy_deg", optionalVector<3>(c.vehicle.rpy_deg, errors, "[roll, pitch, yaw] in degrees")},
      {"quaternion",
       optionalVector<4>(c.vehicle.quaternion_xyzw, errors, "a quaternion [x, y, z, w]")},
      {"offset_m", vector3(c.vehicle.offset_m, errors)}};
  const Table vehicle{{"body_frame_id", scalar(c.vehicle.body_frame_id, errors)},
                      {"body_from_camera", section(body_from_camera, errors)}};
  const Table odometry{
      {"enable", scalar(c.odometry.enable, errors)},
      {"tf", scalar(c.odometry.tf, errors)},
      {"jerk_psd_m2ps5", scalar(c.odometry.jerk_psd_m2ps5, errors)},
      {"velocity_valid_sigma_mps", scalar(c.odometry.velocity_valid_sigma_mps, errors)}};
  const Table px4{{"enable", scalar(c.px4.enable, errors)},
                  {"namespace", scalar(c.px4.ns, errors)},
                  {"pose_frame", scalar(c.px4.pose_frame, errors)}};
  const Table top{{"source", scalar(c.source, errors)},
                  {"calibration", scalar(c.calibration, errors)},
                  {"site", scalar(c.site, errors)},
                  {"sim", section(sim, errors)},
                  {"drop_late_frames", scalar(c.drop_late_frames, errors)},
                  {"camera_stall_timeout_s", scalar(c.camera_stall_timeout_s, errors)},
                  {"v4l2", section(v4l2, errors)},
                  {"dds", section(dds, errors)},
                  {"status_period_s", scalar(c.status_period_s, errors)},
                  {"vision", section(vision, errors)},
                  {"record", section(record, errors)},
                  {"dashboard", section(dashboard, errors)},
                  {"attitude", section(attitude, errors)},
                  {"photometry", section(photometry, errors)},
                  {"vehicle", section(vehicle, errors)},
                  {"odometry", section(odometry, errors)},
                  {"px4", section(px4, errors)}};
  const std::string problems = yaml::readDocument(yaml, name, top, errors);
  if (!problems.empty()) throw ConfigError(problems);
  return c;
}

ServiceConfig loadConfig(const std::string& path) {
  return parseConfig(yaml::readConfigFile<ConfigError>(path), path);
}

void applyOverrides(ServiceConfig& c, const Overrides& o) {
  const auto set = [](auto& field, const auto& value) {
    if (value) field = *value;
  };
  set(c.source, o.source);
  set(c.calibration, o.calibration);
  set(c.site, o.site);
  set(c.sim_loop, o.sim_loop);
  set(c.drop_late_frames, o.drop_late_frames);
  set(c.v4l2.exposure_us, o.exposure_us);
  set(c.v4l2.gain, o.gain);
  dds::applyDdsOverrides(c.dds, o.dds);
  set(c.dds.frame_id, o.frame_id);
  set(c.status_period_s, o.status_period_s);
  set(c.vision.tracking, o.tracking);
  set(c.record.dir, o.record_dir);
  set(c.record.mcap, o.record_mcap);
  set(c.dashboard.enabled, o.dashboard_enabled);
  set(c.dashboard.address, o.dashboard_address);
  set(c.dashboard.port, o.dashboard_port);
  set(c.dashboard.token, o.dashboard_token);
  set(c.dashboard.web_root, o.dashboard_web_root);
  set(c.dashboard.max_fps, o.dashboard_max_fps);
}

vision::Pose worldFromTripod(const VisionSettings& v) {
  vision::Pose p;
  p.rotation = Eigen::AngleAxisd(v.tripod_yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(v.tripod_pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(v.tripod_roll_deg * kDegToRad, Eigen::Vector3d::UnitX());
  p.translation = v.tripod_translation_m;
  return p;
}

SourceOptions sourceOptions(const ServiceConfig& config, const vision::CameraModel& camera) {
  SourceOptions o;
  o.loop = config.sim_loop;
  o.exposure_us = config.v4l2.exposure_us;
  o.gain = config.v4l2.gain;
  o.stall_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(config.camera_stall_timeout_s));
  o.camera = camera;
  o.leds = config.vision.leds;
  o.world_from_tripod = worldFromTripod(config.vision);
  return o;
}

std::optional<vision::SiteMap> applySourceSite(ServiceConfig& config) {
  const SourceUri uri = parseSourceUri(config.source);
  if (uri.kind->site == nullptr) return std::nullopt;
  std::optional<SourceSite> own = uri.kind->site(uri.target);
  if (!own) return std::nullopt;
  VisionSettings& v = config.vision;
  v.volume_min_m = own->volume_min_m;
  v.volume_max_m = own->volume_max_m;
  v.max_abs_roll_deg = own->max_abs_roll_deg;
  v.max_abs_pitch_deg = own->max_abs_pitch_deg;
  v.led_height_above_floor_m = own->led_height_above_floor_m;
  return std::move(own->map);
}

bool dropsLateFrames(const ServiceConfig& config) {
  return config.drop_late_frames || parseSourceUri(config.source).kind->live;
}

body::EstimatorParams bodyEstimatorParams(const ServiceConfig& c) {
  body::EstimatorParams p;
  const VehicleSettings& v = c.vehicle;
  Eigen::Quaterniond rotation = body::forwardLookingCamera();
  if (v.quaternion_xyzw) {
    const Eigen::Vector4d& q = *v.quaternion_xyzw;
    rotation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
  } else if (v.rpy_deg) {
    rotation = body::bodyFromCameraRpy(*v.rpy_deg);
  }
  p.mounting.body_from_camera = {rotation, v.offset_m};
  p.filter.jerk_psd_m2ps5 = c.odometry.jerk_psd_m2ps5;
  p.filter.valid_sigma_mps = c.odometry.velocity_valid_sigma_mps;
  p.filter.stale_timeout_s = c.vision.loss_timeout_s;
  return p;
}

vision::VisionConfig toVisionConfig(const ServiceConfig& c, const vision::CameraModel& camera) {
  vision::VisionConfig vc;
  vc.camera = camera;
  vc.leds = c.vision.leds;
  vc.world_from_tripod = worldFromTripod(c.vision);
  vc.plausibility.volume_min_m = c.vision.volume_min_m;
  vc.plausibility.volume_max_m = c.vision.volume_max_m;
  vc.plausibility.max_speed_mps = c.vision.max_speed_mps;
  vc.tracking.enabled = c.vision.tracking;
  vc.led_height_above_floor_m = c.vision.led_height_above_floor_m;
  vc.plausibility.loss_timeout_s = c.vision.loss_timeout_s;
  vc.plausibility.confirm_frames = c.vision.confirm_frames;
  vc.orientation.max_abs_roll_deg = c.vision.max_abs_roll_deg;
  vc.orientation.max_abs_pitch_deg = c.vision.max_abs_pitch_deg;
  vc.triplet.max_elongation = c.vision.max_elongation;
  vc.triplet.max_ranked = c.vision.max_ranked_triples;
  vc.triplet.max_neighbour_rivals = c.vision.max_neighbour_rivals;
  vc.photometry.max_spread_chi2 = c.vision.max_spread_chi2;
  vc.rivals.same_pose_m = c.vision.same_pose_m;
  vc.rivals.same_pose_range_fraction = c.vision.same_pose_range_fraction;
  vc.rivals.evidence_margin = c.vision.evidence_margin;
  vc.rivals.ambiguity_memory_s = c.vision.ambiguity_memory_s;
  vc.stray_map.max_entries = c.vision.stray_map_entries;
  return vc;
}

}  // namespace irpos::app
