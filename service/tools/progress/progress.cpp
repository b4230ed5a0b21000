#include "progress.hpp"

#include <unistd.h>

#include <cmath>

namespace irpos::tools {

ProgressMode progressMode(bool progress_flag, bool quiet_flag) {
  if (quiet_flag) return ProgressMode::kNever;
  return progress_flag ? ProgressMode::kAlways : ProgressMode::kAuto;
}

Progress::Progress(ProgressMode mode, std::chrono::milliseconds period, std::FILE* out)
    : terminal_(::isatty(::fileno(out)) == 1), period_(period), out_(out) {
  enabled_ = mode == ProgressMode::kAlways || (mode == ProgressMode::kAuto && terminal_);
}

std::string Progress::format(const std::string& name, std::size_t done, std::size_t total,
                             double elapsed_s) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0;
  std::string s = name + ": " + std::to_string(done) + "/" + std::to_string(total) + " frames";
  if (total > 0) {
    s += " (" + std::to_string(done * 100 / total) + " %)";
  }
  if (rate > 0) {
    s += ", " + std::to_string(static_cast<long long>(std::lround(rate))) + " frames/s";
    if (done < total) {
      const double left_s = static_cast<double>(total - done) / rate;
      s += ", " + std::to_string(static_cast<long long>(std::ceil(left_s))) + " s left";
    }
  }
  return s;
}

void Progress::update(const std::string& name, std::size_t done, std::size_t total) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (name != name_) {
    name_ = name;
    start_ = now;
    last_ = now;
  }
  if (done < total && now - last_ < period_) return;
  last_ = now;
  const std::string line =
      format(name, done, total, std::chrono::duration<double>(now - start_).count());
  // On a terminal the line is rewritten in place; elsewhere one line per report.
  const bool last = done >= total;
  std::fprintf(out_, terminal_ ? "\r%s\033[K%s" : "%s%s", line.c_str(),
               terminal_ && !last ? "" : "\n");
  std::fflush(out_);
}

}  // namespace irpos::tools
