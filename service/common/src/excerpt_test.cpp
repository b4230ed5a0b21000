#include "irpos/common/excerpt.hpp"

#include <gtest/gtest.h>

namespace irpos::common {
namespace {

TEST(Quoted, ShortValuesAsTheyAre) {
  EXPECT_EQ(quoteValue("vcan0"), "'vcan0'");
  EXPECT_EQ(quoteValue(""), "''");
}

TEST(Quoted, LongValuesCutWithTheirLength) {
  const std::string ten_mb(10 << 20, 'a');
  const std::string q = quoteValue(ten_mb);
  EXPECT_EQ(q, "'" + std::string(kExcerptChars, 'a') + "...' (10485760 bytes)");
  EXPECT_EQ(quoteValue("abcdef", 3), "'abc...' (6 bytes)");
}

TEST(Quoted, ControlCharactersKeepItOneLine) {
  EXPECT_EQ(quoteValue(std::string("a\0b\nc\x7f", 6)), "'a\\x00b\\x0Ac\\x7F'");
}

TEST(CapProblems, FirstTwentyAndACount) {
  std::vector<std::string> many;
  for (int i = 0; i < 100000; ++i) many.push_back("k" + std::to_string(i) + ": unknown key");
  const auto capped = capProblems(many);
  ASSERT_EQ(capped.size(), kMaxListedProblems + 1);
  EXPECT_EQ(capped.front(), "k0: unknown key");
  EXPECT_EQ(capped[kMaxListedProblems - 1], "k19: unknown key");
  EXPECT_EQ(capped.back(), "... and 99980 more problems");
  EXPECT_EQ(capProblems({"a", "b"}, 1).back(), "... and 1 more problem");
  EXPECT_EQ(capProblems({"a", "b"}, 2).size(), 2u);
}

}  // namespace
}  // namespace irpos::common
