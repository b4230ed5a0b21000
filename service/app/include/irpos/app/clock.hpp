// The service's monotonic clock: capture stamps of live sources and every rate and age.
#pragma once

#include <chrono>
#include <cstdint>

namespace irpos::app {

// Steady clock now, nanoseconds since an arbitrary epoch (never jumps).
inline std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace irpos::app
