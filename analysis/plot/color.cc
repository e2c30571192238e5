#include "plot/color.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace hrlq::plot {

Color PaletteColor(int i) {
  static constexpr std::array<Color, 8> kOkabeIto = {Color{0, 114, 178},   Color{213, 94, 0},  Color{0, 158, 115},
                                                     Color{204, 121, 167}, Color{230, 159, 0}, Color{86, 180, 233},
                                                     Color{0, 0, 0},       Color{240, 228, 66}};
  const int n = static_cast<int>(kOkabeIto.size());
  return kOkabeIto[((i % n) + n) % n];
}

namespace {
// HSV (h in [0, 1), s, v in [0, 1]) to 8-bit RGB.
Color Hsv(double h, double s, double v) {
  h = h - std::floor(h);
  const double c = v * s;
  const double hp = h * 6.0;
  const double x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = v - c;
  auto to8 = [](double f) { return static_cast<uint8_t>(std::clamp(std::lround(f * 255.0), 0L, 255L)); };
  return Color{to8(r + m), to8(g + m), to8(b + m)};
}
}  // namespace

Color LatentColor(double u, double v) {
  const double radius = std::min(1.0, std::hypot(u, v) / std::numbers::sqrt2 * 1.25);
  const double hue = std::atan2(v, u) / (2 * std::numbers::pi) + 0.5;
  // Value below 1 keeps yellows readable on white.
  return Hsv(hue, 0.15 + 0.85 * radius, 0.85);
}

Color Mix(const Color& a, const Color& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  auto m = [t](uint8_t x, uint8_t y) { return static_cast<uint8_t>(std::lround(x + (y - x) * t)); };
  return Color{m(a.r, b.r), m(a.g, b.g), m(a.b, b.b), a.alpha + (b.alpha - a.alpha) * t};
}

}  // namespace hrlq::plot
