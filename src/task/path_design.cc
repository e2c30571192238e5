#include "task/path_design.h"

#include <fmt/format.h>
#include <numbers>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/checks.h"
#include "core/error.h"

namespace hrlq {
namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t at = 0;
  for (;;) {
    const size_t next = s.find(sep, at);
    parts.push_back(s.substr(at, next == std::string::npos ? std::string::npos : next - at));
    if (next == std::string::npos) return parts;
    at = next + 1;
  }
}

bool Number(const std::string& s, double* x) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(b, e, *x);
  return b != e && ec == std::errc() && ptr == e && std::isfinite(*x);
}
}  // namespace

bool ParseCurvatureSegment(const std::string& text, CurvatureSegment* out, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = fmt::format("'{}': {}", text, why);
    return false;
  };
  const std::vector<std::string> p = Split(text, ':');
  CurvatureSegment s;
  if (p[0] == "straight") {
    if (p.size() != 2) return fail("expected straight:LENGTH_M");
    if (!Number(p[1], &s.length_m) || !(s.length_m > 0 && s.length_m <= 1000))
      return fail("the length must be a number in (0, 1000] m");
  } else if (p[0] == "left" || p[0] == "right") {
    if (p.size() != 4) return fail(fmt::format("expected {}:DEGREES:CURVATURE_PER_M:RAMP_M", p[0]));
    double deg = 0;
    s.turn = true;
    if (!Number(p[1], &deg) || !(deg > 0 && deg <= 360)) return fail("the angle must be a number in (0, 360] degrees");
    if (!Number(p[2], &s.curvature_per_m) || !(s.curvature_per_m > 0 && s.curvature_per_m <= 1000))
      return fail("the curvature must be a number in (0, 1000] 1/m");
    if (!Number(p[3], &s.ramp_m) || !FiniteInRange(s.ramp_m, 0, 1000))
      return fail("the ramp must be a number in [0, 1000] m");
    s.angle_rad = (p[0] == "left" ? 1 : -1) * deg * std::numbers::pi / 180;
    if (s.curvature_per_m * s.ramp_m > std::abs(s.angle_rad))
      return fail(fmt::format("the two ramps alone turn {:.1f} degrees, more than the turn's {:g}",
                              s.curvature_per_m * s.ramp_m * 180 / std::numbers::pi, deg));
  } else {
    return fail("the kind must be straight, left or right");
  }
  *out = s;
  return true;
}

double ProfileLength(const std::vector<CurvatureSegment>& segments) {
  double length = 0;
  for (const CurvatureSegment& s : segments)
    length += s.turn ? s.ramp_m + std::abs(s.angle_rad) / s.curvature_per_m : s.length_m;
  return length;
}

std::vector<Eigen::Vector2d> CurveFromSegments(const std::vector<CurvatureSegment>& segments, double spacing_m,
                                               double step_m) {
  HRLQ_CHECK(!segments.empty() && spacing_m > 0 && step_m > 0 && step_m <= spacing_m,
             "CurveFromSegments: needs segments, spacing_m > 0 and 0 < step_m <= spacing_m");
  // The curvature of every integration step, in order.
  std::vector<double> k;
  for (const CurvatureSegment& s : segments) {
    if (!s.turn) {
      k.insert(k.end(), static_cast<size_t>(std::lround(s.length_m / step_m)), 0.0);
      continue;
    }
    const double sign = s.angle_rad > 0 ? 1 : -1;
    const double hold = (std::abs(s.angle_rad) - s.curvature_per_m * s.ramp_m) / s.curvature_per_m;
    const long n = std::lround(s.ramp_m / step_m);
    for (long i = 0; i < n; ++i)
      k.push_back(sign * s.curvature_per_m * 0.5 *
                  (1 - std::cos(std::numbers::pi * (static_cast<double>(i) + 0.5) / n)));
    k.insert(k.end(), static_cast<size_t>(std::lround(hold / step_m)), sign * s.curvature_per_m);
    for (long i = 0; i < n; ++i)
      k.push_back(sign * s.curvature_per_m * 0.5 *
                  (1 + std::cos(std::numbers::pi * (static_cast<double>(i) + 0.5) / n)));
  }
  std::vector<Eigen::Vector2d> curve{Eigen::Vector2d::Zero()};
  curve.reserve(k.size() + 1);
  double x = 0, y = 0, heading = 0;
  for (double ki : k) {
    heading += ki * step_m;
    x += std::cos(heading) * step_m;
    y += std::sin(heading) * step_m;
    curve.emplace_back(x, y);
  }
  const long every = std::max(1L, std::lround(spacing_m / step_m));
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < curve.size(); i += static_cast<size_t>(every)) points.push_back(curve[i]);
  if (static_cast<long>((curve.size() - 1) % static_cast<size_t>(every)) > every / 2) points.push_back(curve.back());
  return points;
}

}  // namespace hrlq
