#include "progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace irpos::tools {
namespace {

TEST(Progress, LineHasCountPercentRateAndTimeLeft) {
  EXPECT_EQ(Progress::format("figure_eight", 900, 3600, 1.0),
            "figure_eight: 900/3600 frames (25 %), 900 frames/s, 3 s left");
  EXPECT_EQ(Progress::format("d", 10, 10, 2.0), "d: 10/10 frames (100 %), 5 frames/s");
  EXPECT_EQ(Progress::format("d", 0, 10, 0.0), "d: 0/10 frames (0 %)");
}

TEST(Progress, ModesAndOutputIntoAFile) {
  EXPECT_EQ(progressMode(true, true), ProgressMode::kNever);  // --quiet wins
  EXPECT_EQ(progressMode(true, false), ProgressMode::kAlways);
  EXPECT_EQ(progressMode(false, false), ProgressMode::kAuto);
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress off(ProgressMode::kAuto, std::chrono::milliseconds(0), f);  // a file: no terminal
    EXPECT_FALSE(off.enabled());
    off.update("x", 5, 10);
    Progress on(ProgressMode::kAlways, std::chrono::milliseconds(0), f);
    on.update("x", 5, 10);
    on.update("x", 10, 10);
    Progress never(ProgressMode::kNever, std::chrono::milliseconds(0), f);
    never.update("x", 10, 10);
  }
  std::rewind(f);
  char buf[512] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string text(buf, n);
  EXPECT_NE(text.find("x: 5/10 frames (50 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("x: 10/10 frames (100 %)"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;  // one line per report, no overwriting
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
}

}  // namespace
}  // namespace irpos::tools
