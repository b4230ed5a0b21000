// The reopen backoff of everything irpos reopens (a lost camera, the CAN socket): the first
// retry after `initial`, each further one after twice the previous delay, never more than `max`.
#pragma once

#include <chrono>
#include <cstdint>

namespace irpos::common {

struct Backoff {
  std::chrono::nanoseconds initial{std::chrono::milliseconds(100)};  // delay after 1 failure
  std::chrono::nanoseconds max{std::chrono::seconds(5)};             // delays never exceed this
  // Delay before the next attempt after `failures` consecutive failures (0 is taken as 1).
  std::chrono::nanoseconds delay(std::uint64_t failures) const;
};

}  // namespace irpos::common
