// The two clocks of irpos, in nanoseconds: steady (capture stamps of live sources, rates, ages,
// the CAN bridge's timers; one CLOCK_MONOTONIC for every process on the machine) and system
// (header.stamp on the ROS clock).
#pragma once

#include <chrono>
#include <cstdint>

namespace irpos::common {

// Steady clock now, nanoseconds since an arbitrary epoch (never jumps).
inline std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// System clock now, nanoseconds since the Unix epoch (may jump when the time is set).
inline std::int64_t systemNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace irpos::common
