#pragma once
// Colours for figures: a qualitative palette for series (methods, seeds) and
// a two-dimensional colour map for latent commands, so that the arrow field
// and the trajectories of one command share a colour.
#include <cstdint>
#include <string>

namespace hrlq::plot {

struct Color {
  uint8_t r = 0, g = 0, b = 0;
  double alpha = 1.0;  // opacity, [0, 1]

  Color WithAlpha(double a) const { return Color{r, g, b, a}; }
  bool operator==(const Color&) const = default;
};

inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kGrey{128, 128, 128};

// The i-th colour of a qualitative palette (Okabe-Ito, readable by the
// colour-blind); cycles after 8.
Color PaletteColor(int i);

// A colour for a point of the square [-1, 1]^2 (a 2-D latent command): hue
// from the angle around the origin, saturation from the distance to it, so
// that neighbouring commands get similar colours and the centre is grey.
Color LatentColor(double u, double v);

// Linear interpolation between two colours, t in [0, 1].
Color Mix(const Color& a, const Color& b, double t);

}  // namespace hrlq::plot
