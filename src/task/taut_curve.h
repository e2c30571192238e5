#pragma once
// The tautest curve through a path's region: the shortest curve from the
// start position to the goal disc that stays inside the region, like a string
// pulled tight along the path. A bend of the centreline that the region's
// width lets a curve cut shows up as less turning in it, so its turning says
// how much of each turn a policy can skip: on a path whose centreline turns
// 50 degrees right, a tautest curve that turns 1 degree right means a policy
// that never turns right can still reach the goal (paths/README.md, "How much
// turning a path demands").
//
// Computed exactly for the region as the path builds it (the sampled
// centreline's tube): the shortest path from the start to the goal through
// a sequence of cross-sections of the region (portals), by the funnel
// algorithm. Portals: the normals of each segment every min(2 cm,
// width_m / 8), clear of the mitre zone at each vertex, and at each vertex a
// fan from the inner mitre point to the outer arc (5 degrees apart); then
// the path is cut where it enters the goal disc (the shortest path to a disc
// is the one to its centre, up to the disc). The turning counts from the
// start heading (a first leg pointing away from it is a turn as well). The
// outer arcs are taken as polygons through the portal ends, which only the
// string's corners (on the inner side) could touch. Deterministic; a few
// milliseconds for a shipped path.
#include <Eigen/Core>
#include <vector>

#include "task/path.h"

namespace hrlq {

struct TautCurve {
  // From the start position to a point on the goal disc, m.
  std::vector<Eigen::Vector2d> points;
  double length_m = 0;
  // Total counter-clockwise and clockwise turning from the start heading,
  // deg (>= 0), and the heading of the last leg, deg.
  double left_turn_deg = 0;
  double right_turn_deg = 0;
  double final_heading_deg = 0;
  int portals = 0;  // cross-sections used
};

TautCurve ComputeTautCurve(const Path& path);

}  // namespace hrlq
