// irpos-eval's hand-over figures (HandoverTally): a change of LED set between valid fixes is a
// hand-over, the frames between are its gap, a step beyond the true motion its jump; a restart
// (a new flight) is no hand-over. Synthetic fixes, so the expected figures are known.
#include "handover.hpp"

#include <gtest/gtest.h>

namespace irpos::eval {
namespace {

// A camera at x = i cm; its fix from `set` (valid unless set is kNoLedSet), off by `error_m` in y.
vision::Fix fixAt(std::size_t i, int set, double error_m = 0) {
  vision::Fix f;
  f.status = set == vision::kNoLedSet ? vision::FixStatus::Ambiguous : vision::FixStatus::Ok;
  f.led_set = static_cast<std::uint8_t>(set);
  f.position_m = {0.01 * static_cast<double>(i), error_m, 1};
  return f;
}

vision::Pose truthAt(std::size_t i) {
  return vision::Pose{Eigen::Quaterniond::Identity(), {0.01 * static_cast<double>(i), 0, 1}};
}

TEST(HandoverTally, CountsGapsAndJumpsBetweenSets) {
  HandoverTally t;
  std::size_t i = 0;
  for (; i < 10; ++i) EXPECT_FALSE(t.add(i, fixAt(i, 1), truthAt(i), true, false));
  EXPECT_TRUE(t.add(i, fixAt(i, 2), truthAt(i), true, false)) << "no gap, no jump";
  ++i;
  EXPECT_EQ(t.figures().handovers, 1u);
  EXPECT_EQ(t.figures().max_gap_frames, 0u);
  EXPECT_NEAR(t.figures().max_jump_m, 0, 1e-12);
  // Three frames without a fix where one was possible (one of them "set unknown"), two where
  // none was (no set in view: not the hand-over's loss), then set 1 again 2 cm off.
  for (int k = 0; k < 3; ++k, ++i) {
    EXPECT_FALSE(t.add(i, fixAt(i, vision::kNoLedSet), truthAt(i), true, false));
  }
  for (int k = 0; k < 2; ++k, ++i) {
    EXPECT_FALSE(t.add(i, fixAt(i, vision::kNoLedSet), truthAt(i), false, false));
  }
  EXPECT_TRUE(t.add(i, fixAt(i, 1, 0.02), truthAt(i), true, false));
  EXPECT_EQ(t.figures().handovers, 2u);
  EXPECT_EQ(t.figures().max_gap_frames, 3u);
  EXPECT_NEAR(t.figures().max_jump_m, 0.02, 1e-12);
  EXPECT_FALSE(t.figures().resets.has_value());
  t.bodyRestartedAtHandover();
  EXPECT_EQ(t.figures().resets, 1u);
}

TEST(HandoverTally, ANewFlightIsNoHandover) {
  HandoverTally t;
  t.add(0, fixAt(0, 1), truthAt(0), true, false);
  EXPECT_FALSE(t.add(1, fixAt(1, 2, 5.0), truthAt(1), true, true));
  EXPECT_FALSE(t.add(2, fixAt(2, 2), truthAt(2), true, false));
  EXPECT_EQ(t.figures().handovers, 0u);
  EXPECT_EQ(t.figures().max_jump_m, 0);
}

}  // namespace
}  // namespace irpos::eval
