#pragma once
// Reading a rendered image back in tests: pixels at data points, counts of
// pixels near a colour in a region. Figures are checked by what must be
// where, never by a hash.
#include <filesystem>
#include <vector>

#include "plot/color.h"

namespace hrlq::testing {

class ImageProbe {
 public:
  explicit ImageProbe(const std::filesystem::path& png);  // aborts the test if unreadable
  int width() const { return width_; }
  int height() const { return height_; }
  // RGB at a pixel (clamped to the image).
  plot::Color At(double col, double row) const;
  // Pixels within `tolerance` (max channel difference) of `c` in the box
  // [col0, col1) x [row0, row1) (clamped).
  int Count(const plot::Color& c, int tolerance, double col0, double row0, double col1, double row1) const;
  int CountAll(const plot::Color& c, int tolerance) const { return Count(c, tolerance, 0, 0, width_, height_); }
  // Number of distinct hue sectors (of `sectors`) among saturated pixels.
  int HueSectors(int sectors, double col0, double row0, double col1, double row1) const;

 private:
  int width_ = 0, height_ = 0;
  std::vector<unsigned char> rgb_;  // row-major, 3 bytes per pixel
};

bool Near(const plot::Color& a, const plot::Color& b, int tolerance);

}  // namespace hrlq::testing
