#include "core/checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hrlq {
namespace {

TEST(Checks, FiniteInRangeRefusesNaNAndInfinities) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(FiniteInRange(0, 0, 1));
  EXPECT_TRUE(FiniteInRange(1, 0, 1));
  EXPECT_FALSE(FiniteInRange(std::nan(""), 0, 1));
  EXPECT_FALSE(FiniteInRange(std::nan(""), -inf, inf)) << "NaN is in no range";
  EXPECT_FALSE(FiniteInRange(inf, 0, inf)) << "infinity is never in range";
  EXPECT_FALSE(FiniteInRange(-1e-300, 0, 1));
}

TEST(Checks, CompactNumbers) {
  EXPECT_EQ(CompactNumber(std::numeric_limits<double>::max()), "1.79769e+308");
  EXPECT_EQ(CompactNumber(0.1), "0.1");
  EXPECT_EQ(CompactNumber(3600), "3600");
  EXPECT_EQ(CompactNumber(std::nan("")), "nan");
}

TEST(Checks, FolderNamesAreOnePathComponent) {
  for (const char* ok : {"run", "flat_path1", "N2_b1_lr0.02", "a-b.c"}) EXPECT_TRUE(IsFolderName(ok)) << ok;
  for (const char* bad : {"", ".", "..", "../x", "a/b", "/abs", "a b", "a\\b"}) {
    std::string why;
    EXPECT_FALSE(IsFolderName(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
  EXPECT_FALSE(IsFolderName(std::string(101, 'a')));
  std::string why;
  EXPECT_FALSE(IsFolderName(std::string("a\0b", 3), &why));
  EXPECT_EQ(why.find('\0'), std::string::npos) << "no control character in the message";
}

TEST(Checks, ControlCharacters) {
  EXPECT_EQ(FirstControlCharacter("plain text\twith tab\nand newline"), -1);
  EXPECT_EQ(FirstControlCharacter(std::string("ab\0c", 4)), 2);
  EXPECT_EQ(FirstControlCharacter("a\x1b[31m"), 1);
  EXPECT_EQ(FirstControlCharacter("del\x7f"), 3);
}

}  // namespace
}  // namespace hrlq
