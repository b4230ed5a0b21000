#include "irpos/app/config.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>

#include "irpos/app/cli.hpp"

namespace irpos::app {
namespace {

bool mentions(const std::vector<std::string>& errors, const std::string& text) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const std::string& e) { return e.find(text) != std::string::npos; });
}

std::string join(const std::vector<std::string>& errors) {
  std::string s;
  for (const auto& e : errors) s += e + "\n";
  return s;
}

std::string loadError(const std::string& yaml) {
  try {
    parseConfig(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreValid) {
  const ServiceConfig c;
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  EXPECT_EQ(c.source, "sim:figure_eight");
  EXPECT_EQ(c.dds.domain_id, 0);
  EXPECT_EQ(c.dds.ns, "irpos");
  EXPECT_EQ(c.dds.frame_id, "irpos_tripod");
}

TEST(Config, ExampleFileIsTheDefaults) {
  const ServiceConfig c = loadConfig(IRPOS_APP_EXAMPLE_YAML);
  const ServiceConfig d;
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  EXPECT_EQ(c.source, d.source);
  EXPECT_EQ(c.calibration, d.calibration);
  EXPECT_EQ(c.sim_loop, d.sim_loop);
  EXPECT_EQ(c.v4l2.exposure_us, d.v4l2.exposure_us);
  EXPECT_EQ(c.v4l2.gain, d.v4l2.gain);
  EXPECT_EQ(c.dds.domain_id, d.dds.domain_id);
  EXPECT_EQ(c.dds.ns, d.dds.ns);
  EXPECT_EQ(c.dds.vehicle, d.dds.vehicle);
  EXPECT_EQ(c.dds.frame_id, d.dds.frame_id);
  EXPECT_EQ(c.dds.udp_only, d.dds.udp_only);
  EXPECT_EQ(c.dds.xml_profiles, d.dds.xml_profiles);
  // Commented out in the file: a shipped `enable: false` would override ROS_SECURITY_ENABLE.
  EXPECT_FALSE(c.dds.security.enable);
  EXPECT_FALSE(c.dds.security.keystore);
  EXPECT_FALSE(c.dds.security.enclave);
  EXPECT_FALSE(c.dds.security.strategy);
  EXPECT_EQ(c.status_period_s, d.status_period_s);
  EXPECT_EQ(c.vision.tripod_translation_m, d.vision.tripod_translation_m);
  EXPECT_EQ(c.vision.leds.right_m, d.vision.leds.right_m);
  EXPECT_EQ(c.vision.leds.front_m, d.vision.leds.front_m);
  EXPECT_EQ(c.vision.leds.left_m, d.vision.leds.left_m);
  EXPECT_EQ(c.vision.volume_min_m, d.vision.volume_min_m);
  EXPECT_EQ(c.vision.volume_max_m, d.vision.volume_max_m);
  EXPECT_EQ(c.vision.max_speed_mps, d.vision.max_speed_mps);
  EXPECT_EQ(c.vision.tracking, d.vision.tracking);
  EXPECT_EQ(c.vision.led_height_above_floor_m, d.vision.led_height_above_floor_m);
  EXPECT_EQ(c.vision.evidence_margin, d.vision.evidence_margin);
  EXPECT_EQ(c.vision.ambiguity_memory_s, d.vision.ambiguity_memory_s);
  EXPECT_EQ(c.vision.max_ranked_triples, d.vision.max_ranked_triples);
  EXPECT_EQ(c.vision.max_neighbour_rivals, d.vision.max_neighbour_rivals);
  EXPECT_EQ(c.vision.max_spread_chi2, d.vision.max_spread_chi2);
  EXPECT_EQ(c.record.dir, d.record.dir);
  EXPECT_EQ(c.record.mcap, d.record.mcap);
  EXPECT_EQ(c.record.queue_frames, d.record.queue_frames);
  EXPECT_EQ(c.dashboard.enabled, d.dashboard.enabled);
  EXPECT_EQ(c.dashboard.address, d.dashboard.address);
  EXPECT_EQ(c.dashboard.port, d.dashboard.port);
  EXPECT_EQ(c.dashboard.token, d.dashboard.token);
  EXPECT_EQ(c.dashboard.tls_cert, d.dashboard.tls_cert);
  EXPECT_EQ(c.dashboard.tls_key, d.dashboard.tls_key);
  EXPECT_EQ(c.dashboard.tls_redirect_http, d.dashboard.tls_redirect_http);
  EXPECT_EQ(c.dashboard.allowed_hosts, d.dashboard.allowed_hosts);
  EXPECT_EQ(c.dashboard.max_clients, d.dashboard.max_clients);
  EXPECT_EQ(c.dashboard.web_root, d.dashboard.web_root);
  EXPECT_EQ(c.dashboard.max_fps, d.dashboard.max_fps);
  EXPECT_EQ(c.dashboard.jpeg_quality, d.dashboard.jpeg_quality);
  EXPECT_EQ(c.attitude.enable, d.attitude.enable);
  EXPECT_EQ(c.attitude.topic, d.attitude.topic);
  EXPECT_EQ(c.attitude.camera_from_body_rpy_deg, d.attitude.camera_from_body_rpy_deg);
  EXPECT_EQ(c.attitude.sigma_deg, d.attitude.sigma_deg);
}

TEST(Config, DdsSecurityKeys) {
  const ServiceConfig c = parseConfig(R"(
dds:
  security: {enable: true, keystore: /srv/ks, enclave: /irpos/v1/service, strategy: Enforce}
)");
  EXPECT_EQ(c.dds.security.enable, true);
  EXPECT_EQ(c.dds.security.keystore, "/srv/ks");
  EXPECT_EQ(c.dds.security.enclave, "/irpos/v1/service");
  EXPECT_EQ(c.dds.security.strategy, dds::security::Strategy::Enforce);
  // Left out or empty: unset, so the ROS_SECURITY_* variables decide.
  const ServiceConfig p = parseConfig("dds:\n  security: {strategy: Permissive, keystore: ''}\n");
  EXPECT_EQ(p.dds.security.strategy, dds::security::Strategy::Permissive);
  EXPECT_FALSE(p.dds.security.keystore);
  EXPECT_FALSE(p.dds.security.enable);
  EXPECT_FALSE(p.dds.security.enclave);

  const std::string lower = loadError("dds:\n  security: {strategy: enforce}\n");
  EXPECT_NE(lower.find("test.yaml: dds.security.strategy: expected Enforce or Permissive, got "
                       "'enforce'"),
            std::string::npos)
      << lower;
  const std::string not_bool = loadError("dds:\n  security: {enable: maybe}\n");
  EXPECT_NE(not_bool.find("dds.security.enable: expected true or false, got 'maybe'"),
            std::string::npos)
      << not_bool;
  const std::string typo = loadError("dds:\n  security: {enclav: /irpos/service}\n");
  EXPECT_NE(typo.find("dds.security.enclav: unknown key"), std::string::npos) << typo;
}

TEST(Config, DdsSecurityKeysWinOverTheEnvironment) {
  const ServiceConfig c = parseConfig(R"(
dds:
  security: {enable: false}
)");
  const auto env = [](const char* name) -> std::optional<std::string> {
    if (std::string(name) == "ROS_SECURITY_ENABLE") return "true";
    if (std::string(name) == "ROS_SECURITY_STRATEGY") return "Enforce";
    return std::nullopt;
  };
  // dds.security.enable: false wins over ROS_SECURITY_ENABLE=true: no plan, no error.
  const auto off = dds::security::planSecurity(c.dds.security, env, "/irpos/service");
  ASSERT_TRUE(off.plan) << off.error;
  EXPECT_TRUE(off.plan->properties.empty());
  // Without the key, the variable turns security on, and Enforce refuses the missing keystore.
  const auto on = dds::security::planSecurity(parseConfig("").dds.security, env, "/irpos/service");
  EXPECT_FALSE(on.plan);
  EXPECT_NE(on.error.find("no keystore"), std::string::npos) << on.error;
  EXPECT_NE(on.error.find("ROS_SECURITY_STRATEGY: Enforce"), std::string::npos) << on.error;
}

TEST(Config, DashboardKeysFlagsAndChecks) {
  ServiceConfig c = parseConfig(
      "dashboard: {enabled: false, address: 0.0.0.0, port: 0, token: ab.c-1, max_clients: 3, "
      "max_fps: 5, jpeg_quality: 60}\n");
  EXPECT_FALSE(c.dashboard.enabled);
  EXPECT_EQ(c.dashboard.address, "0.0.0.0");
  EXPECT_EQ(c.dashboard.port, 0);
  EXPECT_EQ(c.dashboard.token, "ab.c-1");
  EXPECT_EQ(c.dashboard.max_clients, 3);
  EXPECT_EQ(c.dashboard.max_fps, 5);
  EXPECT_EQ(c.dashboard.jpeg_quality, 60);
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  EXPECT_NE(loadError("dashboard: {prot: 1}\n").find("dashboard.prot: unknown key"),
            std::string::npos);
  EXPECT_NE(loadError("dashboard: {port: eighty}\n").find("dashboard.port: expected"),
            std::string::npos);

  c.dashboard.address = "localhost";
  c.dashboard.port = 70000;
  c.dashboard.token = "a b";
  c.dashboard.max_clients = 0;
  c.dashboard.web_root = "/nonexistent/web";
  c.dashboard.max_fps = 0;
  c.dashboard.jpeg_quality = 101;
  const auto e = validate(c);
  EXPECT_TRUE(mentions(e, "dashboard.address: 'localhost' is not an IPv4 or IPv6 address"))
      << join(e);
  EXPECT_TRUE(mentions(e, "dashboard.port: 70000 is out of range 0..65535")) << join(e);
  EXPECT_TRUE(mentions(e, "dashboard.token: has ' '")) << join(e);
  EXPECT_TRUE(mentions(e, "dashboard.max_clients: 0 is out of range 1..1000")) << join(e);
  EXPECT_TRUE(mentions(e, "dashboard.web_root: '/nonexistent/web' is not a folder")) << join(e);
  EXPECT_TRUE(mentions(e, "dashboard.max_fps: 0 is out of range 0.1..120")) << join(e);
  EXPECT_TRUE(mentions(e, "dashboard.jpeg_quality: 101 is out of range 1..100")) << join(e);

  CLI::App app;
  std::string path;
  Overrides o;
  addConfigOptions(app, path, o);
  // Reversed, as CLI11 takes a vector: --dashboard-port 7 --dashboard-address ::1 --no-dashboard
  app.parse(std::vector<std::string>{"--no-dashboard", "::1", "--dashboard-address", "7",
                                     "--dashboard-port"});
  ServiceConfig f;
  applyOverrides(f, o);
  EXPECT_FALSE(f.dashboard.enabled);
  EXPECT_EQ(f.dashboard.address, "::1");
  EXPECT_EQ(f.dashboard.port, 7);
}

TEST(Config, AttitudeKeys) {
  const ServiceConfig d;
  EXPECT_FALSE(d.attitude.enable) << "no IMU unless asked for";
  EXPECT_EQ(d.attitude.topic, "");
  EXPECT_EQ(d.attitude.sigma_deg, 2.0);
  ServiceConfig c = parseConfig(
      "attitude: {enable: true, topic: /mavros/imu/data, camera_from_body_rpy_deg: [0, 30, -90], "
      "sigma_deg: 1.5}\n");
  EXPECT_TRUE(c.attitude.enable);
  EXPECT_EQ(c.attitude.topic, "/mavros/imu/data");
  EXPECT_EQ(c.attitude.camera_from_body_rpy_deg, Eigen::Vector3d(0, 30, -90));
  EXPECT_EQ(c.attitude.sigma_deg, 1.5);
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  EXPECT_NE(loadError("attitude: {enabel: true}\n").find("attitude.enabel: unknown key"),
            std::string::npos);
  const std::string rpy = loadError("attitude: {camera_from_body_rpy_deg: [0, 30]}\n");
  EXPECT_NE(rpy.find("attitude.camera_from_body_rpy_deg: expected [roll, pitch, yaw] in degrees"),
            std::string::npos)
      << rpy;
  EXPECT_NE(loadError("attitude: {sigma_deg: small}\n").find("attitude.sigma_deg: expected"),
            std::string::npos);
}

TEST(Config, EachBadAttitudeKeyIsNamed) {
  for (const char* bad : {"mavros/imu/data", "/mavros//imu", "/imu data", "/"}) {
    ServiceConfig c;
    c.attitude.topic = bad;
    EXPECT_TRUE(mentions(validate(c), std::string("attitude.topic: '") + bad + "'"))
        << bad << ": " << join(validate(c));
  }
  ServiceConfig c;
  c.attitude.camera_from_body_rpy_deg = {0, std::numeric_limits<double>::quiet_NaN(), 0};
  c.attitude.sigma_deg = -1;
  auto e = validate(c);
  EXPECT_TRUE(mentions(e, "attitude.camera_from_body_rpy_deg: [0, nan, 0] must be")) << join(e);
  EXPECT_TRUE(mentions(e, "attitude.sigma_deg: -1 must be in [0, 45] degrees")) << join(e);
  EXPECT_EQ(e.size(), 2u) << join(e);
  c.attitude.camera_from_body_rpy_deg = {0, 0, 270};
  c.attitude.sigma_deg = 90;
  e = validate(c);
  EXPECT_TRUE(mentions(e, "attitude.camera_from_body_rpy_deg: [0, 0, 270] must be")) << join(e);
  EXPECT_TRUE(mentions(e, "attitude.sigma_deg: 90 must be")) << join(e);
}

// The TLS files are checked when the dashboard starts (dashboard/src/tls.cpp, exit 2); here
// only that the keys are read, with their types.
TEST(Config, DashboardTlsKeys) {
  const ServiceConfig c = parseConfig(
      "dashboard:\n  tls_cert: /etc/irpos/tls/dashboard.crt\n  tls_key: /etc/irpos/tls/k.pem\n"
      "  tls_redirect_http: false\n");
  EXPECT_EQ(c.dashboard.tls_cert, "/etc/irpos/tls/dashboard.crt");
  EXPECT_EQ(c.dashboard.tls_key, "/etc/irpos/tls/k.pem");
  EXPECT_FALSE(c.dashboard.tls_redirect_http);
  EXPECT_TRUE(parseConfig("").dashboard.tls_redirect_http);
  EXPECT_TRUE(parseConfig("").dashboard.tls_cert.empty());
  const std::string bad = loadError("dashboard:\n  tls_redirect_http: sometimes\n");
  EXPECT_NE(bad.find("dashboard.tls_redirect_http"), std::string::npos) << bad;
}

TEST(Config, DashboardAllowedHosts) {
  const ServiceConfig c =
      parseConfig("dashboard:\n  allowed_hosts: [irpos-lab.local, 10.0.0.5, 'fe80::1']\n");
  EXPECT_EQ(c.dashboard.allowed_hosts,
            (std::vector<std::string>{"irpos-lab.local", "10.0.0.5", "fe80::1"}));
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  EXPECT_TRUE(parseConfig("").dashboard.allowed_hosts.empty());
  const ServiceConfig bad = parseConfig("dashboard:\n  allowed_hosts: ['lab:8080', '']\n");
  EXPECT_TRUE(mentions(validate(bad), "dashboard.allowed_hosts: 'lab:8080' is not a host name"))
      << join(validate(bad));
  EXPECT_TRUE(mentions(validate(bad), "dashboard.allowed_hosts: '' is not a host name"))
      << join(validate(bad));
  const std::string nested = loadError("dashboard:\n  allowed_hosts: [[a]]\n");
  EXPECT_NE(nested.find("dashboard.allowed_hosts[0]: expected a name, got a sequence"),
            std::string::npos)
      << nested;
}

TEST(Config, RecordKeysAndFlag) {
  ServiceConfig c = parseConfig("record: {dir: /var/lib/irpos/rec, queue_frames: 200}\n");
  EXPECT_EQ(c.record.dir, "/var/lib/irpos/rec");
  EXPECT_EQ(c.record.queue_frames, 200);
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  c.record.queue_frames = 0;
  EXPECT_TRUE(mentions(validate(c), "record.queue_frames: 0 is out of range 1..10000"))
      << join(validate(c));
  EXPECT_NE(loadError("record: {dri: x}\n").find("record.dri: unknown key"), std::string::npos);

  CLI::App app;
  std::string path;
  Overrides o;
  addConfigOptions(app, path, o);
  // reversed, as CLI11 takes them
  app.parse(std::vector<std::string>{"/tmp/f.mcap", "--record-mcap", "/tmp/rec", "--record"});
  applyOverrides(c, o);
  EXPECT_EQ(c.record.dir, "/tmp/rec");
  EXPECT_EQ(c.record.mcap, "/tmp/f.mcap");
}

TEST(Config, RecordMcapKeyAndItsChecks) {
  ServiceConfig c = parseConfig("record: {mcap: /tmp/flight.mcap}\n");
  EXPECT_EQ(c.record.mcap, "/tmp/flight.mcap");
  EXPECT_TRUE(validate(c).empty()) << join(validate(c));
  c.record.mcap = "/no/such/folder/flight.mcap";
  EXPECT_TRUE(mentions(validate(c),
                       "record.mcap: '/no/such/folder/flight.mcap' is in "
                       "'/no/such/folder', which is not a folder"))
      << join(validate(c));
  c.record.mcap = "/tmp";
  EXPECT_TRUE(mentions(validate(c), "record.mcap: '/tmp' is a folder, not a file"))
      << join(validate(c));
  EXPECT_NE(loadError("record: {mcap: [a]}\n").find("record.mcap"), std::string::npos);
}

TEST(Config, ReadsValues) {
  const ServiceConfig c = parseConfig(R"(
source: dir:/tmp/x
sim: {loop: false}
v4l2: {exposure_us: 250, gain: 16}
dds: {domain_id: 7, namespace: lab, vehicle: mav1, udp_only: true}
vision:
  tripod: {translation_m: [1, 2, 0.5], yaw_deg: 90}
  volume_max_m: [10, 10, 2]
  tracking: off
)");
  EXPECT_EQ(c.source, "dir:/tmp/x");
  EXPECT_FALSE(c.sim_loop);
  EXPECT_EQ(c.v4l2.exposure_us, 250);
  EXPECT_EQ(c.v4l2.gain, 16);
  EXPECT_EQ(c.dds.domain_id, 7);
  EXPECT_EQ(c.dds.ns, "lab");
  EXPECT_EQ(c.dds.vehicle, "mav1");
  EXPECT_TRUE(c.dds.udp_only);
  EXPECT_EQ(c.vision.volume_max_m, Eigen::Vector3d(10, 10, 2));
  EXPECT_FALSE(c.vision.tracking);
  const vision::VisionConfig vc = toVisionConfig(c, vision::CameraModel::reference());
  EXPECT_FALSE(vc.tracking.enabled);
  EXPECT_EQ(vc.plausibility.volume_max_m, Eigen::Vector3d(10, 10, 2));
  // Yaw 90 deg: the tripod's x axis points along the world's y axis.
  EXPECT_TRUE((vc.world_from_tripod * Eigen::Vector3d(1, 0, 0))
                  .isApprox(Eigen::Vector3d(1, 3, 0.5), 1e-12));
}

TEST(Config, UnknownKeysAreErrors) {
  const std::string e = loadError("dds:\n  domian_id: 3\ncalibartion: x\n");
  EXPECT_NE(e.find("test.yaml: dds.domian_id: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("calibartion: unknown key"), std::string::npos) << e;
  const std::string d = loadError("source: sim:roll\nsource: sim:occlusion\n");
  EXPECT_NE(d.find("test.yaml: source: duplicate key"), std::string::npos) << d;
}

TEST(Config, WrongTypesNameTheKey) {
  std::string e = loadError("dds: {domain_id: abc}");
  EXPECT_NE(e.find("dds.domain_id: expected an integer, got 'abc'"), std::string::npos) << e;
  e = loadError("vision: {volume_min_m: [1, 2]}");
  EXPECT_NE(e.find("vision.volume_min_m: expected [x, y, z]"), std::string::npos) << e;
  e = loadError("sim: {loop: maybe}");
  EXPECT_NE(e.find("sim.loop: expected true or false, got 'maybe'"), std::string::npos) << e;
  e = loadError("dds: 5");
  EXPECT_NE(e.find("dds: expected a mapping"), std::string::npos) << e;
  e = loadError("source: [unclosed");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_THROW(loadConfig("/nonexistent/irpos.yaml"), ConfigError);
}

TEST(Config, EachBadValueIsNamed) {
  ServiceConfig c;
  c.dds.domain_id = 300;
  c.dds.ns = "9lives";
  c.dds.vehicle = "a b";
  c.dds.frame_id = "";
  c.dds.xml_profiles = "/nonexistent/profiles.xml";
  c.v4l2.exposure_us = 0;
  c.v4l2.gain = -1;
  c.status_period_s = 0;
  c.vision.max_speed_mps = -1;
  c.vision.led_height_above_floor_m = -0.5;
  c.vision.volume_min_m = Eigen::Vector3d(0, 0, 5);
  c.vision.tripod_yaw_deg = std::numeric_limits<double>::quiet_NaN();
  c.calibration = "/nonexistent/cal.yaml";
  const auto e = validate(c);
  EXPECT_TRUE(mentions(e, "dds.domain_id: 300 is out of range 0..232")) << join(e);
  EXPECT_TRUE(mentions(e, "dds.namespace: '9lives'")) << join(e);
  EXPECT_TRUE(mentions(e, "dds.vehicle: 'a b'")) << join(e);
  EXPECT_TRUE(mentions(e, "dds.frame_id: ''")) << join(e);
  EXPECT_TRUE(mentions(e, "dds.xml_profiles: '/nonexistent/profiles.xml'")) << join(e);
  EXPECT_TRUE(mentions(e, "v4l2.exposure_us: 0 is out of range")) << join(e);
  EXPECT_TRUE(mentions(e, "v4l2.gain: -1 is out of range")) << join(e);
  EXPECT_TRUE(mentions(e, "status_period_s: 0 is out of range")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.max_speed_mps: -1")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.led_height_above_floor_m: -0.5")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.volume_min_m: [0, 0, 5] must be below")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.tripod.yaw_deg: nan")) << join(e);
  EXPECT_TRUE(mentions(e, "calibration: '/nonexistent/cal.yaml'")) << join(e);
  EXPECT_EQ(e.size(), 13u) << join(e);
}

TEST(Config, EachBadEvidenceKeyIsNamed) {
  ServiceConfig c;
  c.vision.loss_timeout_s = 0;
  c.vision.confirm_frames = 4;
  c.vision.max_abs_roll_deg = 200;
  c.vision.max_abs_pitch_deg = 0;
  c.vision.max_elongation = 0.5;
  c.vision.same_pose_m = -1;
  c.vision.same_pose_range_fraction = 2;
  c.vision.evidence_margin = std::numeric_limits<double>::quiet_NaN();
  c.vision.ambiguity_memory_s = -0.5;
  c.vision.max_ranked_triples = 129;
  c.vision.stray_map_entries = -1;
  const auto e = validate(c);
  EXPECT_TRUE(mentions(e, "vision.loss_timeout_s: 0 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.confirm_frames: 4 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.max_abs_roll_deg: 200 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.max_abs_pitch_deg: 0 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.max_elongation: 0.5 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.same_pose_m: -1 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.same_pose_range_fraction: 2 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.evidence_margin: nan ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.ambiguity_memory_s: -0.5 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.max_ranked_triples: 129 ")) << join(e);
  EXPECT_TRUE(mentions(e, "vision.stray_map_entries: -1 ")) << join(e);
  EXPECT_EQ(e.size(), 11u) << join(e);
}

TEST(Config, EvidenceKeysReachTheVisionConfig) {
  const ServiceConfig c = parseConfig(
      "vision:\n  loss_timeout_s: 0.2\n  confirm_frames: 3\n  max_abs_roll_deg: 40\n"
      "  max_abs_pitch_deg: 30\n  max_elongation: 2.5\n  same_pose_m: 0.2\n"
      "  same_pose_range_fraction: 0.03\n  evidence_margin: 0.2\n  ambiguity_memory_s: 0.25\n"
      "  max_ranked_triples: 64\n  stray_map_entries: 8\n",
      "test.yaml");
  const vision::VisionConfig vc = toVisionConfig(c, vision::CameraModel::reference());
  EXPECT_EQ(vc.plausibility.loss_timeout_s, 0.2);
  EXPECT_EQ(vc.plausibility.confirm_frames, 3);
  EXPECT_EQ(vc.orientation.max_abs_roll_deg, 40);
  EXPECT_EQ(vc.orientation.max_abs_pitch_deg, 30);
  EXPECT_EQ(vc.triplet.max_elongation, 2.5);
  EXPECT_EQ(vc.rivals.same_pose_m, 0.2);
  EXPECT_EQ(vc.rivals.same_pose_range_fraction, 0.03);
  EXPECT_EQ(vc.rivals.evidence_margin, 0.2);
  EXPECT_EQ(vc.rivals.ambiguity_memory_s, 0.25);
  EXPECT_EQ(vc.triplet.max_ranked, 64);
  EXPECT_EQ(vc.stray_map.max_entries, 8);
}

// The vision core's configuration that a service YAML text gives.
vision::VisionConfig visionConfigOf(const std::string& yaml) {
  return toVisionConfig(parseConfig(yaml, "test.yaml"), vision::CameraModel::reference());
}

// vision.max_neighbour_rivals: read into TripletParams (the default where it is not given), and
// a count below 0 or beyond the neighbours a frame can have is refused, naming the key.
TEST(Config, MaxNeighbourRivalsIsReadAndChecked) {
  EXPECT_EQ(visionConfigOf("vision:\n  max_neighbour_rivals: 16\n").triplet.max_neighbour_rivals,
            16);
  EXPECT_EQ(visionConfigOf("vision:\n  max_neighbour_rivals: 0\n").triplet.max_neighbour_rivals, 0);
  EXPECT_EQ(visionConfigOf("vision:\n  tracking: true\n").triplet.max_neighbour_rivals,
            vision::TripletParams{}.max_neighbour_rivals);
  for (const int bad : {-1, 1528}) {
    ServiceConfig c;
    c.vision.max_neighbour_rivals = bad;
    const auto e = validate(c);
    EXPECT_TRUE(mentions(e, "vision.max_neighbour_rivals: " + std::to_string(bad) + " must be"))
        << join(e);
    EXPECT_EQ(e.size(), 1u) << join(e);
  }
  ServiceConfig most;
  most.vision.max_neighbour_rivals = 1527;  // 3 (512 - 3): every neighbour a frame can have
  EXPECT_TRUE(validate(most).empty()) << join(validate(most));
}

// vision.max_spread_chi2: read into PhotometricParams (the default where it is not given), and a
// negative or non-finite bound is refused, naming the key.
TEST(Config, MaxSpreadChi2IsReadAndChecked) {
  EXPECT_EQ(visionConfigOf("vision:\n  max_spread_chi2: 20.5\n").photometry.max_spread_chi2, 20.5);
  EXPECT_EQ(visionConfigOf("vision:\n  max_spread_chi2: 0\n").photometry.max_spread_chi2, 0.0);
  EXPECT_EQ(visionConfigOf("vision:\n  tracking: true\n").photometry.max_spread_chi2,
            vision::PhotometricParams{}.max_spread_chi2);
  for (const double bad :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    ServiceConfig c;
    c.vision.max_spread_chi2 = bad;
    const auto e = validate(c);
    EXPECT_TRUE(mentions(e, "vision.max_spread_chi2: ")) << join(e);
    EXPECT_EQ(e.size(), 1u) << join(e);
  }
}

TEST(Config, BadSourcesAreNamed) {
  ServiceConfig c;
  c.source = "rtsp://camera";
  EXPECT_TRUE(mentions(validate(c), "unknown scheme 'rtsp'")) << join(validate(c));
  c.source = "sim:figure_nine";
  EXPECT_TRUE(mentions(validate(c), "unknown scenario 'figure_nine'")) << join(validate(c));
  c.source = "nothing";
  EXPECT_TRUE(mentions(validate(c), "source: source 'nothing' has no scheme")) << join(validate(c));
  c.source = "dir:";
  EXPECT_TRUE(mentions(validate(c), "names no dir")) << join(validate(c));
}

TEST(Config, CoincidingLedsAreNamed) {
  ServiceConfig c;
  c.vision.leds.left_m = c.vision.leds.right_m;
  EXPECT_TRUE(mentions(validate(c), "vision.leds: right_m [0, -0.5, 0] and left_m"))
      << join(validate(c));
}

TEST(Config, OverridesReplaceOnlyWhatIsSet) {
  ServiceConfig c = parseConfig("dds: {domain_id: 5, vehicle: a}");
  Overrides o;
  o.source = "v4l2:/dev/video3";
  o.dds.domain_id = 9;
  o.tracking = false;
  applyOverrides(c, o);
  EXPECT_EQ(c.source, "v4l2:/dev/video3");
  EXPECT_EQ(c.dds.domain_id, 9);
  EXPECT_EQ(c.dds.vehicle, "a");  // not overridden
  EXPECT_FALSE(c.vision.tracking);
  EXPECT_EQ(c.v4l2.exposure_us, 100);
}

TEST(Config, CliFlagsFillOverrides) {
  CLI::App app;
  std::string path;
  Overrides o;
  addConfigOptions(app, path, o);
  std::vector<std::string> args{"--no-tracking", "--domain-id", "42",     "-s",
                                "sim:roll",      "-c",          "my.yaml"};
  std::reverse(args.begin(), args.end());  // CLI11 takes them in reverse
  app.parse(args);
  EXPECT_EQ(path, "my.yaml");
  EXPECT_EQ(o.dds.domain_id, 42);
  EXPECT_EQ(o.source, "sim:roll");
  EXPECT_EQ(o.tracking, false);
  EXPECT_FALSE(o.dds.vehicle.has_value());
  EXPECT_FALSE(o.sim_loop.has_value());
}

TEST(Config, ResolveCamera) {
  ServiceConfig c;
  EXPECT_EQ(resolveCamera(c).fx_px, vision::CameraModel::reference().fx_px);
  c.source = std::string("dir:") + IRPOS_TEST_DATA_DIR + "/golden";
  EXPECT_GT(resolveCamera(c).width_px, 0);
  c.calibration = "/nonexistent/cal.yaml";
  EXPECT_THROW(resolveCamera(c), vision::CalibrationError);
}

}  // namespace
}  // namespace irpos::app
