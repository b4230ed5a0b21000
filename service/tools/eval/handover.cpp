#include "handover.hpp"

#include <algorithm>

namespace irpos::eval {

bool HandoverTally::add(std::size_t index, const vision::Fix& fix,
                        const std::optional<vision::Pose>& truth, bool fix_expected, bool restart) {
  if (restart) last_.reset();
  if (!fix.valid() || fix.led_set == vision::kNoLedSet) {
    missed_ += fix_expected ? 1 : 0;
    return false;
  }
  std::optional<Eigen::Vector3d> truth_m;
  if (truth) truth_m = truth->translation;
  const bool handover = last_ && last_->led_set != fix.led_set;
  if (handover) {
    ++figures_.handovers;
    figures_.max_gap_frames = std::max(figures_.max_gap_frames, missed_);
    if (truth_m && last_->truth_m) {
      const Eigen::Vector3d step = fix.position_m - last_->position_m;
      const Eigen::Vector3d moved = *truth_m - *last_->truth_m;
      figures_.max_jump_m = std::max(figures_.max_jump_m, (step - moved).norm());
    }
  }
  last_ = Last{index, fix.led_set, fix.position_m, truth_m};
  missed_ = 0;
  return handover;
}

void HandoverTally::bodyRestartedAtHandover() {
  figures_.resets = figures_.resets.value_or(0) + 1;
}

}  // namespace irpos::eval
