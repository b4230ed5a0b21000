#include "irpos/common/backoff.hpp"

#include <gtest/gtest.h>

namespace irpos::common {
namespace {

using std::chrono::milliseconds;

TEST(Backoff, DoublesFromInitialUpToMax) {
  const Backoff b{milliseconds(100), milliseconds(1000)};
  EXPECT_EQ(b.delay(0), milliseconds(100));
  EXPECT_EQ(b.delay(1), milliseconds(100));
  EXPECT_EQ(b.delay(2), milliseconds(200));
  EXPECT_EQ(b.delay(4), milliseconds(800));
  EXPECT_EQ(b.delay(5), milliseconds(1000));
  EXPECT_EQ(b.delay(1'000'000), milliseconds(1000));  // no overflow, no long loop
}

// The defaults every reopen uses (the camera's ReconnectingSource): 100 ms doubling up to 5 s.
TEST(Backoff, DefaultsDoubleFrom100msTo5s) {
  const Backoff b;
  EXPECT_EQ(b.delay(1), milliseconds(100));
  EXPECT_EQ(b.delay(3), milliseconds(400));
  EXPECT_EQ(b.delay(6), milliseconds(3200));
  EXPECT_EQ(b.delay(7), milliseconds(5000));
}

}  // namespace
}  // namespace irpos::common
