// irpos-eval's hand-over figures (issue #16): where a valid fix comes from another LED set than
// the valid fix before it, how many frames lay between them without a valid fix and how far the
// published position stepped beyond the camera's true motion (a jump).
#pragma once

#include <cstddef>
#include <optional>

#include "irpos/vision/fix.hpp"
#include "irpos/vision/geometry.hpp"

namespace irpos::eval {

struct HandoverFigures {
  std::size_t handovers = 0;  // valid fixes whose set differs from the previous valid fix's
  // Most frames between such a pair where a fix was possible (FrameSample::fix_expected) and none
  // was valid: the frames the hand-over lost (frames with no set in view do not count).
  std::size_t max_gap_frames = 0;
  // Largest |(p1 - p0) - (t1 - t0)| over the pairs, p the fixes' and t the true positions
  // (metres): how far the published position jumped beyond the camera's motion.
  double max_jump_m = 0;
  // Hand-over frames where the vehicle body's filter restarted (reset_counter stepped), with
  // irpos-eval --body; unset without it.
  std::optional<std::size_t> resets;
};

class HandoverTally {
 public:
  // Frame `index`, in order; `truth` the true camera pose if known; `fix_expected`: a fix was
  // possible on it; `restart`: the frame does not continue the previous one (a new flight: no
  // hand-over across it). Returns whether the frame is a hand-over.
  bool add(std::size_t index, const vision::Fix& fix, const std::optional<vision::Pose>& truth,
           bool fix_expected, bool restart);
  // A body filter restart on the last frame that add() called a hand-over.
  void bodyRestartedAtHandover();
  const HandoverFigures& figures() const { return figures_; }

 private:
  struct Last {
    std::size_t index = 0;                   // frame of the last valid fix
    int led_set = 0;                         // its set
    Eigen::Vector3d position_m;              // its position, world frame
    std::optional<Eigen::Vector3d> truth_m;  // the true camera position then
  };
  std::optional<Last> last_;
  std::size_t missed_ = 0;  // frames since the last valid fix where one was possible
  HandoverFigures figures_;
};

}  // namespace irpos::eval
