// The one ROS name rule of irpos (topic namespace, vehicle name), used by irpos-service,
// irpos-can-bridge, irpos-dds-echo and the topic names themselves.
//
// A name is one or more tokens joined by '/': each token [A-Za-z0-9_]+ not starting with a
// digit, no leading, trailing or double '/' (ROS 2's rules for the relative parts of a
// namespace; "loc/ir" gives the topics rt/loc/ir/fix...). Not allowed: '~', '{}' substitutions
// and a leading '/' (the topic names are always made absolute here).
#pragma once

#include <string>
#include <string_view>

namespace irpos::common {

bool isValidRosName(std::string_view name);

// What the rule is, for error messages.
inline constexpr std::string_view kRosNameRule =
    "tokens of [A-Za-z0-9_] not starting with a digit, joined by '/'";

// "<what> '<name>' is not a ROS name (<rule>)", e.g. for "dds.namespace", "loc//ir".
std::string rosNameError(std::string_view what, std::string_view name);

}  // namespace irpos::common
