#include "irpos/channels/channels.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <nlohmann/json.hpp>

#include "irpos/body/body_pose.hpp"
#include "irpos/body/estimator.hpp"
#include "irpos/dds/body_convert.hpp"
#include "irpos/dds/convert.hpp"
#include "schemas.hpp"
#include "sensor_msgs/msg/CompressedImage.h"

namespace irpos::channels {
namespace {

// The CDR bytes ROS 2 and Foxglove read: the 4-byte encapsulation header (CDR_LE, XCDR1, as
// Fast DDS writes on the wire, service/dds/src/wire_test.cpp) and the message, little-endian.
template <class Msg>
void toCdr(const Msg& m, Bytes& out) {
  out.resize(Msg::getCdrSerializedSize(m) + 4);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out.data()), out.size());
  eprosima::fastcdr::Cdr ser(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  m.serialize(ser);
  out.resize(ser.getSerializedDataLength());
}

void toBytes(std::string_view text, Bytes& out) {
  out.assign(text.begin(), text.end());
}

// The body estimate of one fix as far as the pose channels need it: its body pose (no velocity:
// that needs the filter's history, which a stateless encoder has not).
body::BodyEstimate bodyOf(const Context& c, const vision::Fix& fix) {
  body::BodyEstimate e;
  e.frame_sequence = fix.sequence;
  e.status = fix.status;
  e.pose = body::bodyPose(fix, c.mounting);
  return e;
}

bool encodeCameraPose(const Context& c, const Sample& s, Bytes& out) {
  if (s.fix == nullptr || !s.fix->valid()) return false;
  toCdr(dds::toPoseWithCovarianceStamped(*s.fix, c.world_frame, dds::toTime(s.stamp_ns)), out);
  return true;
}

bool encodeBodyPose(const Context& c, const Sample& s, Bytes& out) {
  if (s.fix == nullptr || !s.fix->valid()) return false;
  toCdr(
      dds::toBodyPoseMsg(bodyOf(c, *s.fix), {c.world_frame, c.body_frame}, dds::toTime(s.stamp_ns)),
      out);
  return true;
}

// world -> body and world -> camera, both from the one fix (the /tf writer's message, plus the
// camera: the camera pose is what irpos measures, the body follows from the mounting).
bool encodeTransforms(const Context& c, const Sample& s, Bytes& out) {
  if (s.fix == nullptr || !s.fix->valid()) return false;
  const builtin_interfaces::msg::Time stamp = dds::toTime(s.stamp_ns);
  tf2_msgs::msg::TFMessage m =
      dds::toTfMessage(bodyOf(c, *s.fix), {c.world_frame, c.body_frame}, stamp);
  body::BodyEstimate camera;
  camera.status = s.fix->status;
  camera.pose.position_m = s.fix->position_m;
  camera.pose.orientation = s.fix->orientation;
  const tf2_msgs::msg::TFMessage cm =
      dds::toTfMessage(camera, {c.world_frame, c.camera_frame}, stamp);
  m.transforms().insert(m.transforms().end(), cm.transforms().begin(), cm.transforms().end());
  toCdr(m, out);
  return true;
}

bool encodeImage(const Context& c, const Sample& s, Bytes& out) {
  if (s.jpeg.empty()) return false;
  sensor_msgs::msg::CompressedImage m;
  m.header().stamp(dds::toTime(s.stamp_ns));
  m.header().frame_id(c.camera_frame);
  m.format("jpeg");
  m.data().assign(s.jpeg.begin(), s.jpeg.end());
  toCdr(m, out);
  return true;
}

bool encodeText(const Context& /*c*/, const Sample& s, Bytes& out) {
  if (s.text.empty()) return false;
  toBytes(s.text, out);
  return true;
}

nlohmann::json timeJson(std::int64_t ns) {
  const builtin_interfaces::msg::Time t = dds::toTime(ns);
  return {{"sec", t.sec()}, {"nsec", t.nanosec()}};
}

nlohmann::json pointPose(const Eigen::Vector3d& p) {
  return {{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}}};
}

// foxglove.SceneUpdate: per LED set an entity with a 10 cm sphere at each LED (world frame) and
// the set's id as a text above its origin; lifetime 0 (until replaced).
bool encodeSiteMap(const Context& c, const Sample& s, Bytes& out) {
  if (c.site.sets.empty()) return false;
  using nlohmann::json;
  json entities = json::array();
  for (const vision::LedSet& set : c.site.sets) {
    json spheres = json::array();
    for (const Eigen::Vector3d& led : set.leds.imageOrder()) {
      spheres.push_back({{"pose", pointPose(set.world_from_set * led)},
                         {"size", {{"x", 0.1}, {"y", 0.1}, {"z", 0.1}}},
                         {"color", {{"r", 1.0}, {"g", 0.3}, {"b", 0.1}, {"a", 1.0}}}});
    }
    const Eigen::Vector3d label = set.world_from_set * Eigen::Vector3d(0, 0, 0.3);
    const json text{{"pose", pointPose(label)},
                    {"billboard", true},
                    {"font_size", 14.0},
                    {"scale_invisible", true},
                    {"color", {{"r", 1.0}, {"g", 1.0}, {"b", 1.0}, {"a", 1.0}}},
                    {"text", "LED set " + std::to_string(set.id)}};
    entities.push_back({{"timestamp", timeJson(s.stamp_ns)},
                        {"frame_id", c.world_frame},
                        {"id", "led_set_" + std::to_string(set.id)},
                        {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                        {"frame_locked", false},
                        {"metadata", json::array()},
                        {"arrows", json::array()},
                        {"cubes", json::array()},
                        {"spheres", spheres},
                        {"cylinders", json::array()},
                        {"lines", json::array()},
                        {"triangles", json::array()},
                        {"texts", json::array({text})},
                        {"models", json::array()}});
  }
  const json update{{"deletions", json::array()}, {"entities", entities}};
  toBytes(update.dump(), out);
  return true;
}

Channel ros2Channel(std::string topic, std::string_view type, Input input, Encoder encode) {
  return {std::move(topic),
          std::string(type),
          "ros2msg",
          detail::ros2msgSchema(type),
          "cdr",
          input,
          encode};
}

Channel jsonChannel(std::string topic, std::string name, std::string_view schema, Input input,
                    Encoder encode) {
  return {std::move(topic), std::move(name), "jsonschema", std::string(schema),
          "json",           input,           encode};
}

}  // namespace

Context contextFor(const app::ServiceConfig& config, vision::SiteMap site) {
  Context c;
  c.world_frame = config.dds.frame_id;
  c.body_frame = config.vehicle.body_frame_id;
  c.mounting = app::bodyEstimatorParams(config).mounting;
  if (site.sets.empty()) {
    vision::LedSet tripod;
    tripod.id = 0;
    tripod.world_from_set = app::worldFromTripod(config.vision);
    tripod.leds = config.vision.leds;
    site.sets.push_back(tripod);
  }
  c.site = std::move(site);
  return c;
}

std::span<const Channel> channels() {
  static const std::vector<Channel> table = {
      // The annotated frame. sensor_msgs/CompressedImage in CDR rather than foxglove's JSON
      // CompressedImage: JSON would carry the JPEG in base64 (a third more bytes, and an encode
      // per frame); Foxglove's Image panel shows this ROS type as it is, and ROS 2 bags carry it.
      ros2Channel("/irpos/camera/image/compressed", "sensor_msgs/msg/CompressedImage",
                  Input::kImage, encodeImage),
      // The camera pose with its covariance: the bytes of DDS rt/irpos/pose_cov (same type, same
      // conversion), so Foxglove and ROS 2 see one message under one name.
      ros2Channel("/irpos/pose_cov", "geometry_msgs/msg/PoseWithCovarianceStamped", Input::kFix,
                  encodeCameraPose),
      // The vehicle body's pose with covariance (what irpos/odom's pose holds), a ROS type.
      ros2Channel("/irpos/body_pose_cov", "geometry_msgs/msg/PoseWithCovarianceStamped",
                  Input::kFix, encodeBodyPose),
      // world -> body and world -> camera: tf2_msgs/TFMessage is what Foxglove's 3D panel builds
      // its frame tree from.
      ros2Channel("/tf", "tf2_msgs/msg/TFMessage", Input::kFix, encodeTransforms),
      // The fix as the dashboard sends it: every frame, valid or not, with the status, residual,
      // image points and latency, none of which a ROS pose type carries; already JSON (/ws).
      jsonChannel("/irpos/fix_json", "irpos.Fix", detail::kFixJsonSchema, Input::kFixJson,
                  encodeText),
      // The service's health as the dashboard sends it (rates, drops, camera, CAN, recorder):
      // JSON already, and readable in Foxglove's Raw Messages and Plot panels by field name.
      jsonChannel("/irpos/status_json", "irpos.Status", detail::kStatusJsonSchema,
                  Input::kStatusJson, encodeText),
      // The LED sets as Foxglove scene entities: foxglove.SceneUpdate exists as JSON schema in
      // Foxglove (its protobuf/flatbuffer forms would need a library we do not have) and has no
      // ROS type; once per run.
      jsonChannel("/irpos/site_map", "foxglove.SceneUpdate", detail::kSceneUpdateSchema,
                  Input::kSiteMap, encodeSiteMap),
  };
  return table;
}

const Channel* findChannel(std::string_view topic) {
  for (const Channel& c : channels()) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

}  // namespace irpos::channels
