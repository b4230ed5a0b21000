#include "messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "irpos/channels/channels.hpp"

namespace irpos::dashboard {
namespace {

using nlohmann::json;

TEST(Messages, StatusNamesAreLowerCaseVisionNames) {
  EXPECT_EQ(statusName(vision::FixStatus::Ok), "ok");
  EXPECT_EQ(statusName(vision::FixStatus::NoLeds), "no_leds");
  EXPECT_EQ(statusName(vision::FixStatus::TooManyBlobs), "too_many_blobs");
}

TEST(Messages, FixRecordAndJson) {
  vision::Fix fix;
  fix.status = vision::FixStatus::Ok;
  fix.sequence = 42;
  fix.position_m = {3, -1, 0.5};
  fix.orientation = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5);
  fix.position_cov_m2.diagonal() << 0.0004, 0.0009, 0.0016;
  fix.range_m = 3.2;
  fix.led_set = 2;
  fix.residual_px = 0.1;
  fix.image_points_px = {cv::Point2d(1, 2), cv::Point2d(3, 4), cv::Point2d(5, 6)};
  fix.timings.total_us = 250;
  const cv::Mat image;
  const std::vector<vision::Blob> blobs;
  const Eigen::Vector3d truth(3.01, -1, 0.5);
  const FrameView frame{image, fix, blobs, 1'000'000'000, &truth};
  const FixRecord r = toFixRecord(frame, 1'004'000'000);
  const json j = json::parse(fixJson(r));
  EXPECT_EQ(j["type"], "fix");
  EXPECT_EQ(j["seq"], 42);
  EXPECT_EQ(j["stamp_ns"], 1'000'000'000);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["position_m"], json::array({3.0, -1.0, 0.5}));
  EXPECT_EQ(j["orientation_q"], json::array({0.5, 0.5, 0.5, 0.5}));
  EXPECT_DOUBLE_EQ(j["range_m"].get<double>(), 3.2);
  EXPECT_EQ(j["led_set"], 2);
  EXPECT_TRUE(j["joint_led_set"].is_null());  // one set's LEDs
  EXPECT_EQ(j["leds_in_pose"], 0);
  EXPECT_NEAR(j["sigma_m"][0].get<double>(), 0.02, 1e-12);
  EXPECT_NEAR(j["sigma_m"][2].get<double>(), 0.04, 1e-12);
  EXPECT_EQ(j["image_points_px"][2], json::array({5.0, 6.0}));
  EXPECT_DOUBLE_EQ(j["latency_ms"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["processing_ms"].get<double>(), 0.25);
  EXPECT_EQ(j["truth_m"], json::array({3.01, -1.0, 0.5}));

  const FrameView no_truth{image, fix, blobs, 0, nullptr};
  EXPECT_TRUE(json::parse(fixJson(toFixRecord(no_truth, 0)))["truth_m"].is_null());
}

// A pose from two sets' LEDs says so (issue #16: the joint fields on the dashboard and in
// Foxglove), and every field of the fix message is described by the Foxglove channel's schema.
TEST(Messages, JointFixNamesBothSetsAndTheSchemaDescribesEveryField) {
  vision::Fix fix;
  fix.status = vision::FixStatus::Ok;
  fix.led_set = 1;
  fix.joint_led_set = 2;
  fix.leds_in_pose = 6;
  const cv::Mat image;
  const std::vector<vision::Blob> blobs;
  const json j = json::parse(fixJson(toFixRecord({image, fix, blobs, 0, nullptr}, 0)));
  EXPECT_EQ(j["led_set"], 1);
  EXPECT_EQ(j["joint_led_set"], 2);
  EXPECT_EQ(j["leds_in_pose"], 6);

  const channels::Channel* row = channels::findChannel("/irpos/fix_json");
  ASSERT_NE(row, nullptr);
  const json schema = json::parse(row->schema);
  for (const auto& [key, value] : j.items()) {
    EXPECT_TRUE(schema["properties"].contains(key)) << key << " is not in the fix_json schema";
  }
}

TEST(Messages, HelloAndStatus) {
  SceneInfo s;
  s.version = "0.1.0";
  s.source = "sim:figure_eight";
  s.simulator = true;
  s.width_px = 752;
  s.height_px = 480;
  s.leds_m = {Eigen::Vector3d(0, -0.5, 0), Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0.5, 0)};
  s.volume_min_m = {0.2, -20, -1.2};
  s.volume_max_m = {20, 20, 1.8};
  const json h = json::parse(helloJson(s));
  EXPECT_EQ(h["type"], "hello");
  EXPECT_EQ(h["camera"]["width"], 752);
  EXPECT_EQ(h["tripod"]["leds_m"][1], json::array({0.5, 0.0, 0.0}));
  EXPECT_EQ(h["volume"]["max_m"], json::array({20.0, 20.0, 1.8}));
  EXPECT_EQ(h["simulator"], true);
  EXPECT_EQ(h["site"]["sets"], json::array());  // no sets in the context: none to draw

  // The LED sets of the channels' context, each with its id and LEDs in the world frame.
  vision::LedSet a;
  a.id = 2;
  a.world_from_set.translation = {10, 5, 1};
  vision::LedSet b;
  b.id = 7;
  b.world_from_set.rotation = Eigen::Quaterniond(std::sqrt(0.5), 0, 0, std::sqrt(0.5));  // yaw 90
  b.leds.front_m = {0.4, 0, 0.3};
  s.channels.site.sets = {a, b};
  const json sets = json::parse(helloJson(s))["site"]["sets"];
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0]["id"], 2);
  EXPECT_EQ(sets[0]["leds_m"][0], json::array({10.0, 4.5, 1.0}));
  EXPECT_EQ(sets[1]["id"], 7);
  ASSERT_EQ(sets[1]["leds_m"].size(), 3u);
  EXPECT_NEAR(sets[1]["leds_m"][1][0].get<double>(), 0.0, 1e-12);  // front LED turned onto +y
  EXPECT_NEAR(sets[1]["leds_m"][1][1].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(sets[1]["leds_m"][1][2].get<double>(), 0.3, 1e-12);

  StatusFigures f;
  f.stats.fps_in = 60;
  f.stats.dropped = 3;
  f.source.state = app::SourceState::kStreaming;
  f.source.last_error = "bad \xff byte";  // not UTF-8: replaced, never a throw
  f.fix_counts = {{"ok", 5}, {"no_leds", 1}};
  f.ws_clients = 2;
  f.foxglove_clients = 3;
  json st = json::parse(statusJson(f));
  EXPECT_EQ(st["type"], "status");
  EXPECT_EQ(st["camera_state"], "streaming");
  EXPECT_EQ(st["fix_counts"]["ok"], 5);
  EXPECT_EQ(st["clients"]["ws"], 2);
  EXPECT_EQ(st["clients"]["foxglove"], 3);
  EXPECT_TRUE(st["can"].is_null());
  f.can = CanStatus{"ok", 10, 1, 0, 2, "can0", "", "conflict", 12, 1, 40, 29};
  f.can_age_s = 0.5;
  st = json::parse(statusJson(f));
  EXPECT_EQ(st["can"]["state"], "ok");
  EXPECT_EQ(st["can"]["sent"], 10);
  EXPECT_EQ(st["can"]["reconnects"], 2);
  EXPECT_EQ(st["can"]["interface"], "can0");
  EXPECT_EQ(st["can"]["last_error"], "");
  EXPECT_DOUBLE_EQ(st["can"]["age_s"].get<double>(), 0.5);
  EXPECT_EQ(st["can"]["writer_state"], "conflict");
  EXPECT_EQ(st["can"]["refused"], 12);
  EXPECT_EQ(st["can"]["foreign_writers"], 1);
  EXPECT_EQ(st["can"]["received"], 40);
  EXPECT_EQ(st["can"]["skipped"], 29);
}

// The recorder's counters, as irpos/status and /metrics have them (issue 17: its drops must show).
TEST(Messages, StatusJsonHasTheRecorderCounters) {
  StatusFigures f;
  json st = json::parse(statusJson(f));
  EXPECT_EQ(st["recorder"]["active"], false);
  EXPECT_EQ(st["recorder"]["frames_written"], 0);
  f.stats.recorder = {true, 1200, 7, 3, true};
  st = json::parse(statusJson(f));
  EXPECT_EQ(st["recorder"]["active"], true);
  EXPECT_EQ(st["recorder"]["frames_written"], 1200);
  EXPECT_EQ(st["recorder"]["frames_dropped"], 7);
  EXPECT_EQ(st["recorder"]["frames_unrecorded"], 3);
  EXPECT_EQ(st["recorder"]["failed"], true);
}

TEST(Messages, TimestampText) {
  EXPECT_EQ(timestampText(1'700'000'000'123'456'789), "1700000000.123456");
  EXPECT_EQ(timestampText(0), "0.000000");
}

// A quaternion whose squared norm overflows (1e300² = inf) is normalised by its largest
// component first, so it stays the rotation it is; one that cannot be (NaN, inf, zero) is sent
// as null and the fix as not valid, never as a silent identity or a non-unit quaternion.
TEST(Messages, OrientationIsNormalisedWithoutOverflowOrMarkedInvalid) {
  FixRecord r;
  r.status = vision::FixStatus::Ok;
  r.orientation = Eigen::Quaterniond(1e300, 1e300, 0, 0);
  json j = json::parse(fixJson(r));
  ASSERT_TRUE(j["orientation_q"].is_array()) << j.dump();
  EXPECT_NEAR(j["orientation_q"][0].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(j["orientation_q"][1].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(j["orientation_q"][2].get<double>(), 0.0);
  EXPECT_EQ(j["valid"], true);
  r.orientation = Eigen::Quaterniond(1e-300, 0, -1e-300, 0);  // squared norm underflows to 0
  j = json::parse(fixJson(r));
  ASSERT_TRUE(j["orientation_q"].is_array()) << j.dump();
  EXPECT_NEAR(j["orientation_q"][2].get<double>(), -std::sqrt(0.5), 1e-12);
  for (const auto& bad : {Eigen::Quaterniond(0, 0, 0, 0), Eigen::Quaterniond(std::nan(""), 0, 0, 1),
                          Eigen::Quaterniond(std::numeric_limits<double>::infinity(), 0, 0, 0)}) {
    r.orientation = bad;
    j = json::parse(fixJson(r));
    EXPECT_TRUE(j["orientation_q"].is_null()) << j.dump();
    EXPECT_EQ(j["valid"], false) << j.dump();
  }
}

}  // namespace
}  // namespace irpos::dashboard
