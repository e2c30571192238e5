#pragma once
// Centrelines from a curvature profile: how the shipped paths are designed
// (their comments give the profile; `hrl path generate` writes the file).
// A profile is a sequence of segments along the arc length s:
//
//   straight L         curvature 0 for L m
//   turn a, k, r       a signed angle a (+ left), reached with a half-cosine
//                      ramp of curvature from 0 up to k (1/m) over r m, a hold
//                      at k, and the mirror ramp back to 0 over r m; the ramps
//                      turn k r / 2 each, so the hold lasts (|a| - k r) / k m
//
// The curve starts at the origin heading along +x and is integrated at a
// fine step (heading first, then position, as the shipped files were made);
// control points are taken every spacing_m of arc, plus the end point when
// the last spacing would leave more than half of one uncovered. The path
// file then joins them by a Catmull-Rom curve (task/path.h), which passes
// through every control point.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace hrlq {

struct CurvatureSegment {
  bool turn = false;
  double length_m = 0;         // straight: its length, m (> 0)
  double angle_rad = 0;        // turn: signed angle, rad (+ left), 0 < |a| <= 2 pi
  double curvature_per_m = 0;  // turn: curvature held, 1/m (> 0)
  double ramp_m = 0;           // turn: length of each ramp, m (>= 0)
};

// "straight:L", "left:DEG:K:R" or "right:DEG:K:R" (degrees, 1/m, m). Returns
// false and the problem (one line, naming the value) for anything else: an
// unknown kind, a missing or extra value, a number that does not parse or is
// out of range (L and K in (0, 1000], DEG in (0, 360], R in [0, 1000]), and a
// turn whose ramps alone turn more than DEG (k r > DEG in radians).
bool ParseCurvatureSegment(const std::string& text, CurvatureSegment* out, std::string* error);

// Arc length of the profile, m: straights plus each turn's two ramps and
// its hold.
double ProfileLength(const std::vector<CurvatureSegment>& segments);

// The curve of the profile, integrated every step_m, as points every
// spacing_m (see the top). The first point is the origin. Needs at least one
// segment, spacing_m > 0 and 0 < step_m <= spacing_m.
std::vector<Eigen::Vector2d> CurveFromSegments(const std::vector<CurvatureSegment>& segments, double spacing_m,
                                               double step_m = 0.001);

}  // namespace hrlq
