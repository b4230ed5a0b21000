// Progress lines on stderr for long offline runs (irpos-eval on scenarios and replays,
// irpos-calibrate on a folder): frames done, percent, frames per second and the time left.
// stdout stays untouched (JSON goes there).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace irpos::tools {

enum class ProgressMode {
  kAuto,    // on when stderr is a terminal
  kAlways,  // --progress: also into a file or pipe (one line per report)
  kNever,   // --quiet
};

// The mode from the usual flags: --quiet wins over --progress.
ProgressMode progressMode(bool progress_flag, bool quiet_flag);

class Progress {
 public:
  // `period`: at most one line per period (plus the final one).
  explicit Progress(ProgressMode mode, std::chrono::milliseconds period = std::chrono::seconds(1),
                    std::FILE* out = stderr);
  bool enabled() const { return enabled_; }
  // Reports `done` of `total` for `name`, if a period has passed (or done == total). A new name
  // restarts the rate and time-left estimate.
  void update(const std::string& name, std::size_t done, std::size_t total);

  // The line itself, for tests: "name: 120/3600 frames (3 %), 812 frames/s, 4 s left".
  static std::string format(const std::string& name, std::size_t done, std::size_t total,
                            double elapsed_s);

 private:
  bool enabled_;
  bool terminal_;  // overwrite the line in place ('\r') instead of one line per report
  std::chrono::milliseconds period_;
  std::FILE* out_;
  std::string name_;
  std::chrono::steady_clock::time_point start_{}, last_{};
};

}  // namespace irpos::tools
