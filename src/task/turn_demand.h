#pragma once
// How sharply a path forces a robot to turn: the least curvature bound under
// which some curve from the start pose (position and heading) reaches the
// goal disc without leaving the region. A robot whose gait turns at rate w
// while walking at speed v follows curvature w / v. If no command of a low
// level turns right more tightly than a path's right demand, no high level
// over it that holds its commands steady can reach that path's goal (paths/README.md, "How tightly a path
// makes the robot turn"). The tautest curve (taut_curve.h) says how much
// turning a path forces; this says how tight the turns must be.
//
// Three numbers, each the least bound that still reaches the goal:
//   curvature_per_m         |curvature| <= k both ways;
//   right_curvature_per_m   right curvature <= k, left up to max_curvature_per_m
//                           (how tight a right turn cannot be avoided);
//   left_curvature_per_m    the same for left turns.
//
// Method: reachability of the region by curves of bounded curvature
// (Dubins-like), by a breadth-first search over states (x, y, heading). A
// state moves by arcs of step_m with curvatures -kr, -3kr/4, ..., 0, ...,
// kl (levels_per_side per side), computed exactly from its continuous
// state; an arc must stay inside (its points every check_spacing_m, on a
// raster of the region whose raster_m cells are tested at their centres with
// Path::Inside) and end heading within 90 degrees of the centreline's
// direction (no loops). A state is dropped when its cell (cell_m x cell_m x
// 360 / heading_cells degrees) was reached before, so the search
// under-approximates the reachable set and each number is an upper bound,
// exact as the cells shrink. Bisection on the bound to tolerance_per_m; a
// number is 0 when no turn that way is needed and +inf when the goal is
// unreachable even at max_curvature_per_m. Deterministic; 1-5 s per
// shipped path. It scales with the path: over a region that would need more
// than 2 M raster cells or 8 M states, raster_m, cell_m, step_m and
// check_spacing_m grow by one factor (memory and time stay bounded, the
// answer is coarser in proportion); no shipped path comes near.
#include <limits>
#include <string>
#include <vector>

#include "task/path.h"

namespace hrlq {

struct TurnDemandOptions {
  // Arc length of a step. A state that turns by less than a heading cell per
  // step can be dropped for one that went straight, so the smallest bound
  // resolved is about (2 pi / heading_cells) / step_m (0.07 1/m here): steps
  // like a command held for a second, not infinitesimal ones.
  double step_m = 0.25;
  double cell_m = 0.04;
  int heading_cells = 360;
  int levels_per_side = 4;
  double raster_m = 0.01;
  double check_spacing_m = 0.025;  // points of an arc tested, at most this apart
  // FastestRoute: of commands whose curvatures fall in one bin of this
  // width, only the fastest is kept.
  double curvature_bin_per_m = 0.02;
  double tolerance_per_m = 0.01;
  // The bound taken as "unbounded", 1/m (a radius of 0.25 m), tighter than
  // any shipped region forces and than any gait measured turns (<= 0.8).
  double max_curvature_per_m = 4;
};

struct TurnDemand {
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();
  double curvature_per_m = kUnreachable;
  double right_curvature_per_m = kUnreachable;
  double left_curvature_per_m = kUnreachable;
  double max_curvature_per_m = 0;  // the bound used as unbounded
};

// Whether some curve of left curvature <= left_per_m and right curvature <=
// right_per_m (both >= 0) reaches the goal disc from the start pose inside
// the region (the search above, once).
bool GoalReachableWithCurvature(const Path& path, double left_per_m, double right_per_m,
                                const TurnDemandOptions& options = {});

// A low level's command held steady: the curvature it walks (+ left) and
// its speed (as a latent sweep measures them).
struct SteadyCommand {
  double curvature_per_m = 0;
  double speed_mps = 0;  // > 0
};

// The earliest time, s, at which a sequence of these commands, each held
// for step_m of walking at its speed, reaches the goal disc from the start
// pose without leaving the region or turning back; +inf if no sequence
// does. Transients (acceleration, the change from one command to the next)
// are not modelled: it says what steady commands can do, not what a high
// level will find. Compare with the path's time limit.
double FastestRoute(const Path& path, const std::vector<SteadyCommand>& commands,
                    const TurnDemandOptions& options = {});

// A latent sweep's commands (hrl latent sweep's sweep.csv, or an expert's
// steering sweep): those that walk (fell_fraction < 0.5, as the sweep's
// summary counts them, and a path length and speed > 0) as steady commands,
// in file order, with the range of their curvatures. Throws InputError
// naming the file, line and column for a missing column, a negative length
// or speed, a fell_fraction outside [0, 1], or no rows.
struct SweepCommands {
  std::vector<SteadyCommand> steady;
  double min_per_m = 0, max_per_m = 0;  // of steady's curvatures (0 if none)
  int fallen = 0;                       // commands left out
};
SweepCommands ReadSweepCommands(const std::string& file);

TurnDemand ComputeTurnDemand(const Path& path, const TurnDemandOptions& options = {});

}  // namespace hrlq
