// Exit codes of every irpos binary (README "Exit codes"): scripts and systemd units tell a bad
// configuration from a run that failed.
#pragma once

namespace irpos::common {

inline constexpr int kExitOk = 0;
// The run failed: a timeout (irpos-dds-echo), an error while measuring (benchmarks).
inline constexpr int kExitFailure = 1;
// Bad command line or configuration: the message names the key, file or value.
inline constexpr int kExitBadConfig = 2;
// The host cannot do what is asked (irpos-can-bridge without AF_CAN; irpos-calibrate: views
// that do not determine the camera).
inline constexpr int kExitCannotRun = 3;

}  // namespace irpos::common
