// The DDS domain range, written once: 0..kMaxDdsDomainId. 232 is the highest domain whose
// well-known RTPS ports (7400 + 250 * domain + offsets) still fit in 16 bits, as ROS_DOMAIN_ID
// documents it.
#pragma once

#include <cstdint>

namespace irpos::common {

inline constexpr std::uint32_t kMaxDdsDomainId = 232;

}  // namespace irpos::common
