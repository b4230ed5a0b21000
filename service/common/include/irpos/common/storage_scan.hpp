// A cheap pre-scan of calibration text (OpenCV FileStorage YAML, JSON or XML, ROS camera_info)
// for what OpenCV's parsers cannot take: they recurse once per nesting level (about 25 000
// levels overflow an 8 MB stack: SIGSEGV, a systemd restart loop) and read integers as 32-bit
// int, truncating silently (image_width: 1099511627776 reads as 0, 4294967297 as 1).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace irpos::common {

// Upper bound on the nesting a calibration may have. Real ones have fewer than 30.
inline constexpr std::size_t kMaxStorageNesting = 1000;

// An upper bound on how deep OpenCV's parsers can nest in `text`: every '[', '{' and '<' of the
// whole text, plus the deepest chain of YAML block levels (lines indented under one another,
// each counting 2 plus its '-', '?' and ':'). A bound rather than the depth, so it needs no
// string, comment or escape rules and no crafted text can hide a level from it; text far from
// the limit (all real calibrations) is never refused by it.
std::size_t storageNestingBound(std::string_view text);

// Why `text` must not be given to OpenCV's FileStorage, or nullopt: a NUL byte, a nesting bound
// above kMaxStorageNesting, or an integer literal outside -2^31..2^31-1 (naming its line and the
// number). Pure: no I/O, any bytes.
std::optional<std::string> storageTextProblem(std::string_view text);

}  // namespace irpos::common
