// The schema texts of the channel table: ROS 2 message definitions (ros2msg) and JSON Schemas.
#pragma once

#include <string>
#include <string_view>

namespace irpos::channels::detail {

// The ros2msg schema of `type` ("geometry_msgs/msg/PoseWithCovarianceStamped"): its own .msg
// text, then every type it uses, each after a line of 80 '=' and "MSG: package/Type", as
// ros2 bag / MCAP writers concatenate them. Only the types of idl/ that channels use are known;
// another throws std::invalid_argument naming it.
std::string ros2msgSchema(std::string_view type);

// The .msg text of one type (no dependencies), fully qualified type names ("geometry_msgs/Pose").
std::string_view msgDefinition(std::string_view type);

extern const std::string_view kFixJsonSchema;      // the dashboard's fix message (fixJson)
extern const std::string_view kStatusJsonSchema;   // its status message (statusJson)
extern const std::string_view kSceneUpdateSchema;  // foxglove.SceneUpdate, the parts we fill

}  // namespace irpos::channels::detail
