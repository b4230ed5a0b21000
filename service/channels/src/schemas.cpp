#include "schemas.hpp"

#include <stdexcept>
#include <vector>

namespace irpos::channels::detail {
namespace {

// One ROS 2 message: its .msg text (as ROS 2's own .msg files, comments left out) and the types
// it uses directly, in the order they first appear. Field for field the IDL of idl/ (the channel
// test decodes our CDR bytes, so a field missing here would not go unnoticed in Foxglove).
struct MsgType {
  std::string_view name;  // "package/msg/Type"
  std::string_view text;
  std::vector<std::string_view> uses;
};

const std::vector<MsgType>& msgTypes() {
  static const std::vector<MsgType> types = {
      {"builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec\n", {}},
      {"std_msgs/msg/Header",
       "builtin_interfaces/Time stamp\nstring frame_id\n",
       {"builtin_interfaces/msg/Time"}},
      {"geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z\n", {}},
      {"geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z\n", {}},
      {"geometry_msgs/msg/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n", {}},
      {"geometry_msgs/msg/Pose",
       "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
       {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}},
      {"geometry_msgs/msg/PoseWithCovariance",
       "geometry_msgs/Pose pose\nfloat64[36] covariance\n",
       {"geometry_msgs/msg/Pose"}},
      {"geometry_msgs/msg/PoseWithCovarianceStamped",
       "std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n",
       {"std_msgs/msg/Header", "geometry_msgs/msg/PoseWithCovariance"}},
      {"geometry_msgs/msg/Transform",
       "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
       {"geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion"}},
      {"geometry_msgs/msg/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
       {"std_msgs/msg/Header", "geometry_msgs/msg/Transform"}},
      {"tf2_msgs/msg/TFMessage",
       "geometry_msgs/TransformStamped[] transforms\n",
       {"geometry_msgs/msg/TransformStamped"}},
      {"sensor_msgs/msg/CompressedImage",
       "std_msgs/Header header\nstring format\nuint8[] data\n",
       {"std_msgs/msg/Header"}},
  };
  return types;
}

const MsgType& msgType(std::string_view name) {
  for (const MsgType& t : msgTypes()) {
    if (t.name == name) return t;
  }
  throw std::invalid_argument("channels: no ros2msg definition of " + std::string(name));
}

// "package/msg/Type" -> "package/Type", the form .msg files and "MSG:" lines use.
std::string shortName(std::string_view name) {
  const std::size_t slash = name.find("/msg/");
  if (slash == std::string_view::npos) return std::string(name);
  return std::string(name.substr(0, slash)) + "/" + std::string(name.substr(slash + 5));
}

// Depth-first, each type once, in first-use order.
void collect(std::string_view name, std::vector<std::string_view>& seen) {
  for (std::string_view used : msgType(name).uses) {
    bool known = false;
    for (std::string_view s : seen) known = known || s == used;
    if (known) continue;
    seen.push_back(used);
    collect(used, seen);
  }
}

}  // namespace

std::string_view msgDefinition(std::string_view type) {
  return msgType(type).text;
}

std::string ros2msgSchema(std::string_view type) {
  std::string out(msgType(type).text);
  std::vector<std::string_view> deps;
  collect(type, deps);
  for (std::string_view d : deps) {
    out += std::string(80, '=');
    out += "\nMSG: " + shortName(d) + "\n";
    out += msgType(d).text;
  }
  return out;
}

const std::string_view kFixJsonSchema = R"json({
  "title": "irpos fix (the dashboard's /ws fix message, dashboard/README.md)",
  "type": "object",
  "properties": {
    "type": {"type": "string", "const": "fix"},
    "seq": {"type": "integer", "description": "source frame sequence number"},
    "stamp_ns": {"type": "integer", "description": "capture time, system clock, ns since the epoch"},
    "status": {"type": "string", "description": "ok, no_leds, implausible, ... (why there is no fix)"},
    "valid": {"type": "boolean"},
    "position_m": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3,
                   "description": "camera position, world frame, m"},
    "orientation_q": {"type": ["array", "null"], "items": {"type": "number"},
                      "description": "world_from_camera, [w, x, y, z]"},
    "range_m": {"type": "number", "description": "tripod origin to camera, m"},
    "led_set": {"type": ["integer", "null"], "description": "LED set of the pose (site map id)"},
    "joint_led_set": {"type": ["integer", "null"],
                      "description": "second LED set solved jointly with led_set's (site map id)"},
    "leds_in_pose": {"type": "integer",
                     "description": "LEDs the pose rests on: 3 (one set), 6 (two), 0 (no pose)"},
    "sigma_m": {"type": "array", "items": {"type": "number"}, "description": "position sigma, m"},
    "residual_px": {"type": "number", "description": "RMS reprojection error, px"},
    "image_points_px": {"type": "array", "items": {"type": "array", "items": {"type": "number"}},
                        "description": "LEDs A, B, C in the image, px"},
    "latency_ms": {"type": "number", "description": "capture to the dashboard, ms"},
    "processing_ms": {"type": "number", "description": "pipeline time of the frame, ms"},
    "truth_m": {"type": ["array", "null"], "items": {"type": "number"},
                "description": "the simulator's true camera position, m"}
  }
})json";

const std::string_view kStatusJsonSchema = R"json({
  "title": "irpos status (the dashboard's /ws status message, dashboard/README.md)",
  "type": "object",
  "properties": {
    "type": {"type": "string", "const": "status"},
    "fps_in": {"type": "number", "description": "camera frames in per second"},
    "fps_out": {"type": "number", "description": "fixes out per second"},
    "dropped": {"type": "integer", "description": "frames dropped since start"},
    "camera_state": {"type": "string"},
    "last_error": {"type": "string"},
    "fix_counts": {"type": "object", "additionalProperties": {"type": "integer"}},
    "uptime_s": {"type": "number"},
    "clients": {"type": "object", "additionalProperties": {"type": "integer"}},
    "can": {"type": ["object", "null"]},
    "recorder": {"type": "object"}
  }
})json";

// foxglove.SceneUpdate as Foxglove's own JSON schema has it, cut to what the site map fills
// (entities with spheres and texts); Foxglove draws it by the schema name.
const std::string_view kSceneUpdateSchema = R"json({
  "title": "foxglove.SceneUpdate",
  "type": "object",
  "properties": {
    "deletions": {"type": "array", "items": {"type": "object"}},
    "entities": {
      "type": "array",
      "items": {
        "type": "object",
        "properties": {
          "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
          "frame_id": {"type": "string"},
          "id": {"type": "string"},
          "lifetime": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
          "frame_locked": {"type": "boolean"},
          "metadata": {"type": "array", "items": {"type": "object"}},
          "spheres": {"type": "array", "items": {"type": "object"}},
          "texts": {"type": "array", "items": {"type": "object"}}
        }
      }
    }
  }
})json";

}  // namespace irpos::channels::detail
