#include "irpos/common/percentile.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace irpos::common {
namespace {

TEST(Percentile, InterpolatesBetweenClosestRanks) {
  const std::vector<double> v{4, 1, 3, 2};  // sorted 1 2 3 4, h = 3 p / 100
  EXPECT_DOUBLE_EQ(percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(percentile(v, 50), 2.5);  // the mean of the middle two
  EXPECT_DOUBLE_EQ(percentile(v, 90), 3.7);  // h = 2.7
  EXPECT_DOUBLE_EQ(percentile(v, 100), 4);
}

TEST(Percentile, MatchesNumpyDefaultOnOneToHundred) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(v, 99), 99.01);  // numpy.percentile(range(1, 101), 99)
  EXPECT_DOUBLE_EQ(percentile(v, 50), 50.5);
}

TEST(Percentile, EdgeCases) {
  EXPECT_EQ(percentile({}, 50), 0);
  EXPECT_EQ(percentile({7}, 99), 7);
  EXPECT_EQ(percentile({1, 2}, -5), 1);   // clamped to 0
  EXPECT_EQ(percentile({1, 2}, 250), 2);  // clamped to 100
  const std::vector<double> sorted{1, 2, 3};
  EXPECT_DOUBLE_EQ(percentileOfSorted(sorted, 25), 1.5);
}

}  // namespace
}  // namespace irpos::common
