#include "plot/color.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace hrlq::plot {
namespace {

int Distance(const Color& a, const Color& b) { return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b); }

TEST(Color, PaletteCyclesAndDiffers) {
  EXPECT_EQ(PaletteColor(0), PaletteColor(8));
  EXPECT_EQ(PaletteColor(-1), PaletteColor(7));
  for (int i = 0; i < 8; ++i)
    for (int j = i + 1; j < 8; ++j) EXPECT_GT(Distance(PaletteColor(i), PaletteColor(j)), 60) << i << " " << j;
}

TEST(Color, LatentColourSeparatesDirectionsAndGreysTheCentre) {
  const Color left = LatentColor(-1, 0), right = LatentColor(1, 0), up = LatentColor(0, 1), down = LatentColor(0, -1);
  EXPECT_GT(Distance(left, right), 150);
  EXPECT_GT(Distance(up, down), 150);
  const Color centre = LatentColor(0, 0);
  EXPECT_LT(std::abs(centre.r - centre.g) + std::abs(centre.g - centre.b), 60);
  // Neighbours are close.
  EXPECT_LT(Distance(LatentColor(1, 0.1), LatentColor(1, 0.15)), 40);
}

TEST(Color, MixEnds) {
  EXPECT_EQ(Mix(kBlack, kWhite, 0), kBlack);
  EXPECT_EQ(Mix(kBlack, kWhite, 1), kWhite);
  EXPECT_EQ(Mix(kBlack, kWhite, 0.5).r, 128);
}

}  // namespace
}  // namespace hrlq::plot
