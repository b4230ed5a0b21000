#include "irpos/common/backoff.hpp"

#include <algorithm>

namespace irpos::common {

std::chrono::nanoseconds Backoff::delay(std::uint64_t failures) const {
  auto d = initial;
  for (std::uint64_t i = 1; i < failures && d < max; ++i) d *= 2;
  return std::min(d, max);
}

}  // namespace irpos::common
