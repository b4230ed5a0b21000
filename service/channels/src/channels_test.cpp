// The channel table: every row well formed, every CDR message decoded back field for field with
// the fastddsgen types, the ros2msg texts checked against idl/, the JSON rows parsed.
#include "irpos/channels/channels.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../src/schemas.hpp"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "irpos/body/body_pose.hpp"
#include "irpos/body/mounting.hpp"
#include "irpos/vision/site.hpp"
#include "sensor_msgs/msg/CompressedImage.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace irpos::channels {
namespace {

constexpr std::int64_t kStamp = 1'700'000'123'456'789'012;

vision::Fix validFix() {
  vision::Fix f;
  f.status = vision::FixStatus::Ok;
  f.sequence = 42;
  f.position_m = {1.25, -2.5, 0.75};
  f.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);  // w, x, y, z
  f.position_cov_m2 << 1e-4, 2e-6, 3e-6, 2e-6, 4e-4, 5e-6, 3e-6, 5e-6, 9e-4;
  return f;
}

Context context() {
  Context c;
  c.world_frame = "world";
  c.body_frame = "body";
  c.camera_frame = "cam";
  c.mounting.body_from_camera.translation = {0.1, 0.0, -0.05};
  return c;
}

const Channel& row(std::string_view topic) {
  const Channel* c = findChannel(topic);
  if (c == nullptr) throw std::runtime_error("no channel " + std::string(topic));
  return *c;
}

template <class Msg>
Msg fromCdr(Bytes bytes) {
  EXPECT_GE(bytes.size(), 4u);
  // CDR_LE encapsulation, options 0 (what Foxglove's CDR reader and every ROS 2 rmw expect).
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);
  EXPECT_EQ(bytes[2], 0x00);
  EXPECT_EQ(bytes[3], 0x00);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(bytes.data()), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.read_encapsulation();
  Msg m;
  m.deserialize(cdr);
  EXPECT_EQ(cdr.getSerializedDataLength(), bytes.size()) << "bytes left after the message";
  return m;
}

Bytes encode(const Channel& c, const Sample& s, const Context& ctx = context()) {
  Bytes out;
  EXPECT_TRUE(c.encode(ctx, s, out)) << c.topic;
  return out;
}

void expectStamp(const std_msgs::msg::Header& h, std::string_view frame) {
  EXPECT_EQ(h.stamp().sec(), 1'700'000'123);
  EXPECT_EQ(h.stamp().nanosec(), 456'789'012u);
  EXPECT_EQ(h.frame_id(), frame);
}

void expectPose(const geometry_msgs::msg::Pose& p, const Eigen::Vector3d& t,
                const Eigen::Quaterniond& q) {
  EXPECT_EQ(p.position().x(), t.x());
  EXPECT_EQ(p.position().y(), t.y());
  EXPECT_EQ(p.position().z(), t.z());
  EXPECT_NEAR(p.orientation().w(), q.w(), 1e-15);
  EXPECT_NEAR(p.orientation().x(), q.x(), 1e-15);
  EXPECT_NEAR(p.orientation().y(), q.y(), 1e-15);
  EXPECT_NEAR(p.orientation().z(), q.z(), 1e-15);
}

TEST(Channels, EveryRowIsWellFormedAndTopicsAreUnique) {
  std::set<std::string> topics;
  ASSERT_FALSE(channels().empty());
  for (const Channel& c : channels()) {
    EXPECT_TRUE(topics.insert(c.topic).second) << "twice: " << c.topic;
    EXPECT_EQ(c.topic.front(), '/') << c.topic;
    EXPECT_FALSE(c.schema_name.empty()) << c.topic;
    EXPECT_FALSE(c.schema.empty()) << c.topic;
    EXPECT_NE(c.encode, nullptr) << c.topic;
    // The two pairs Foxglove and MCAP readers know; no other mix.
    const bool ros = c.schema_encoding == "ros2msg" && c.message_encoding == "cdr";
    const bool js = c.schema_encoding == "jsonschema" && c.message_encoding == "json";
    EXPECT_TRUE(ros || js) << c.topic << ": " << c.schema_encoding << "/" << c.message_encoding;
    if (js) {
      EXPECT_FALSE(nlohmann::json::parse(c.schema, nullptr, false).is_discarded()) << c.topic;
    }
  }
  EXPECT_EQ(findChannel("/nowhere"), nullptr);
}

TEST(Channels, CameraPoseDecodesToTheFix) {
  const vision::Fix f = validFix();
  const auto m = fromCdr<geometry_msgs::msg::PoseWithCovarianceStamped>(
      encode(row("/irpos/pose_cov"), fixSample(f, kStamp)));
  expectStamp(m.header(), "world");
  expectPose(m.pose().pose(), f.position_m, f.orientation);
  const auto& cov = m.pose().covariance();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(cov[static_cast<std::size_t>(6 * r + c)], f.position_cov_m2(r, c)) << r << c;
    }
  }
  EXPECT_EQ(cov[21], 1e6);  // orientation unknown (dds/convert.hpp)
}

TEST(Channels, BodyPoseDecodesToTheMountedBody) {
  const vision::Fix f = validFix();
  const Context ctx = context();
  const body::BodyPose b = body::bodyPose(f, ctx.mounting);
  const auto m = fromCdr<geometry_msgs::msg::PoseWithCovarianceStamped>(
      encode(row("/irpos/body_pose_cov"), fixSample(f, kStamp), ctx));
  expectStamp(m.header(), "world");
  expectPose(m.pose().pose(), b.position_m, b.orientation.normalized());
  EXPECT_NE(b.position_m, f.position_m);  // the lever arm moved it: not the camera's pose
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      EXPECT_EQ(m.pose().covariance()[static_cast<std::size_t>(6 * r + c)], b.covariance(r, c));
    }
  }
}

TEST(Channels, TransformsAreWorldToBodyAndWorldToCamera) {
  const vision::Fix f = validFix();
  const Context ctx = context();
  const body::BodyPose b = body::bodyPose(f, ctx.mounting);
  const auto m = fromCdr<tf2_msgs::msg::TFMessage>(encode(row("/tf"), fixSample(f, kStamp), ctx));
  ASSERT_EQ(m.transforms().size(), 2u);
  const auto& body = m.transforms()[0];
  const auto& cam = m.transforms()[1];
  expectStamp(body.header(), "world");
  expectStamp(cam.header(), "world");
  EXPECT_EQ(body.child_frame_id(), "body");
  EXPECT_EQ(cam.child_frame_id(), "cam");
  const auto check = [](const geometry_msgs::msg::Transform& t, const Eigen::Vector3d& p,
                        const Eigen::Quaterniond& q) {
    geometry_msgs::msg::Pose pose;
    pose.position().x(t.translation().x());
    pose.position().y(t.translation().y());
    pose.position().z(t.translation().z());
    pose.orientation(t.rotation());
    expectPose(pose, p, q);
  };
  check(body.transform(), b.position_m, b.orientation.normalized());
  check(cam.transform(), f.position_m, f.orientation);
}

TEST(Channels, PoseChannelsGiveNothingForAnInvalidFix) {
  vision::Fix f = validFix();
  f.status = vision::FixStatus::NoLeds;
  for (const Channel& c : channels()) {
    if (c.input != Input::kFix) continue;
    Bytes out;
    EXPECT_FALSE(c.encode(context(), fixSample(f, kStamp), out)) << c.topic;
  }
}

TEST(Channels, ImageCarriesTheJpegBytesAsTheyAre) {
  const Bytes jpeg = {0xff, 0xd8, 0xff, 0xe0, 1, 2, 3, 0xff, 0xd9};
  const auto m = fromCdr<sensor_msgs::msg::CompressedImage>(
      encode(row("/irpos/camera/image/compressed"), imageSample(jpeg, kStamp)));
  expectStamp(m.header(), "cam");
  EXPECT_EQ(m.format(), "jpeg");
  EXPECT_EQ(m.data(), jpeg);
  Bytes out;
  EXPECT_FALSE(
      row("/irpos/camera/image/compressed").encode(context(), imageSample({}, kStamp), out));
}

TEST(Channels, JsonRowsCarryTheProducersText) {
  const std::string fix = R"({"type":"fix","seq":1})";
  const Bytes out = encode(row("/irpos/fix_json"), textSample(Input::kFixJson, fix, kStamp));
  EXPECT_EQ(std::string(out.begin(), out.end()), fix);
  const std::string status = R"({"type":"status"})";
  const Bytes st =
      encode(row("/irpos/status_json"), textSample(Input::kStatusJson, status, kStamp));
  EXPECT_EQ(std::string(st.begin(), st.end()), status);
}

TEST(Channels, SiteMapIsOneEntityPerLedSetWithItsLedsInTheWorld) {
  Context ctx = context();
  vision::LedSet a;
  a.id = 3;
  a.world_from_set.translation = {1, 2, 0.5};
  vision::LedSet b;
  b.id = 7;
  b.world_from_set.translation = {10, 0, 2.6};
  b.world_from_set.rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  ctx.site.sets = {a, b};
  const Bytes out = encode(row("/irpos/site_map"), siteMapSample(kStamp), ctx);
  const auto j = nlohmann::json::parse(std::string(out.begin(), out.end()));
  ASSERT_EQ(j["entities"].size(), 2u);
  const auto& e = j["entities"][1];
  EXPECT_EQ(e["id"], "led_set_7");
  EXPECT_EQ(e["frame_id"], "world");
  EXPECT_EQ(e["timestamp"]["sec"], 1'700'000'123);
  EXPECT_EQ(e["timestamp"]["nsec"], 456'789'012);
  ASSERT_EQ(e["spheres"].size(), 3u);
  const auto leds = b.leds.imageOrder();
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3d w = b.world_from_set * leds[i];
    const auto& p = e["spheres"][i]["pose"]["position"];
    EXPECT_NEAR(p["x"].get<double>(), w.x(), 1e-12);
    EXPECT_NEAR(p["y"].get<double>(), w.y(), 1e-12);
    EXPECT_NEAR(p["z"].get<double>(), w.z(), 1e-12);
  }
  EXPECT_EQ(e["texts"][0]["text"], "LED set 7");
  Bytes none;
  EXPECT_FALSE(row("/irpos/site_map").encode(context(), siteMapSample(kStamp), none));
}

// The member names of `type`'s struct in idl/, in order (the IDL files are one member a line).
std::vector<std::string> idlMembers(std::string_view type) {
  std::ifstream in(std::string(IRPOS_IDL_DIR) + "/" + std::string(type) + ".idl");
  EXPECT_TRUE(in) << type;
  std::vector<std::string> names;
  std::string line;
  bool in_struct = false;
  while (std::getline(in, line)) {
    const std::string code = line.substr(0, line.find("//"));
    if (code.find("struct ") != std::string::npos) {
      in_struct = true;
      continue;
    }
    if (!in_struct) continue;
    if (code.find("};") != std::string::npos) break;
    const std::size_t semi = code.find(';');
    if (semi == std::string::npos) continue;
    std::string decl = code.substr(0, semi);
    if (const std::size_t b = decl.find('['); b != std::string::npos) decl.resize(b);
    names.push_back(decl.substr(decl.find_last_of(" \t>") + 1));
  }
  return names;
}

TEST(Channels, Ros2msgDefinitionsNameTheIdlMembersInOrder) {
  for (const char* type :
       {"builtin_interfaces/msg/Time", "std_msgs/msg/Header", "geometry_msgs/msg/Point",
        "geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion", "geometry_msgs/msg/Pose",
        "geometry_msgs/msg/PoseWithCovariance", "geometry_msgs/msg/PoseWithCovarianceStamped",
        "geometry_msgs/msg/Transform", "geometry_msgs/msg/TransformStamped",
        "tf2_msgs/msg/TFMessage", "sensor_msgs/msg/CompressedImage"}) {
    std::istringstream text{std::string(detail::msgDefinition(type))};
    std::vector<std::string> names;
    std::string field_type;
    std::string name;
    while (text >> field_type >> name) names.push_back(name);
    EXPECT_EQ(names, idlMembers(type)) << type;
  }
}

TEST(Channels, Ros2msgSchemaListsEveryUsedTypeOnce) {
  const std::string s = detail::ros2msgSchema("tf2_msgs/msg/TFMessage");
  EXPECT_EQ(s.rfind("geometry_msgs/TransformStamped[] transforms\n", 0), 0u) << s;
  for (const char* dep :
       {"geometry_msgs/TransformStamped", "std_msgs/Header", "builtin_interfaces/Time",
        "geometry_msgs/Transform", "geometry_msgs/Vector3", "geometry_msgs/Quaternion"}) {
    const std::string line = "\nMSG: " + std::string(dep) + "\n";
    const std::size_t at = s.find(line);
    EXPECT_NE(at, std::string::npos) << dep;
    EXPECT_EQ(s.find(line, at + 1), std::string::npos) << dep << " twice";
    EXPECT_EQ(s.substr(at - 80, 80), std::string(80, '=')) << dep;
  }
  EXPECT_THROW((void)detail::ros2msgSchema("nav_msgs/msg/Nothing"), std::invalid_argument);
}

TEST(Channels, ContextForTheServiceTakesItsFramesMountingAndSite) {
  app::ServiceConfig config;
  config.dds.frame_id = "hall";
  config.vehicle.body_frame_id = "uav";
  config.vision.tripod_translation_m = {1, 2, 3};
  const Context c = contextFor(config, {});
  EXPECT_EQ(c.world_frame, "hall");
  EXPECT_EQ(c.body_frame, "uav");
  EXPECT_TRUE(c.mounting.body_from_camera.rotation.isApprox(
      app::bodyEstimatorParams(config).mounting.body_from_camera.rotation));
  ASSERT_EQ(c.site.sets.size(), 1u);  // no site map: the one tripod, set 0
  EXPECT_EQ(c.site.sets[0].id, 0);
  EXPECT_EQ(c.site.sets[0].world_from_set.translation, Eigen::Vector3d(1, 2, 3));

  vision::SiteMap site;
  site.sets.resize(2);
  site.sets[1].id = 9;
  const Context s = contextFor(config, site);
  ASSERT_EQ(s.site.sets.size(), 2u);
  EXPECT_EQ(s.site.sets[1].id, 9);
}

}  // namespace
}  // namespace irpos::channels
