#include "task/turn_demand.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/error.h"

namespace hrlq {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct State {
  double x, y, heading;
};

// The region on a raster over its bounding box, and the search over it.
class Search {
 public:
  Search(const Path& path, const TurnDemandOptions& o) : path_(path), o_(o) {
    HRLQ_CHECK(o.cell_m > 0 && o.step_m > std::sqrt(2.0) * o.cell_m && o.raster_m > 0 && o.heading_cells >= 8 &&
                   o.levels_per_side >= 1 && o.tolerance_per_m > 0 && o.max_curvature_per_m > 0 &&
                   o.check_spacing_m > 0,
               "TurnDemandOptions out of range");
    Eigen::Vector2d lo = path.start().xy, hi = lo;
    for (const auto& p : path.RegionOutline()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double margin = 2 * std::max(o.raster_m, o.cell_m);
    origin_ = lo - Eigen::Vector2d::Constant(margin);
    const Eigen::Vector2d size = hi - lo + Eigen::Vector2d::Constant(2 * margin);
    rx_ = static_cast<int>(std::ceil(size.x() / o.raster_m));
    ry_ = static_cast<int>(std::ceil(size.y() / o.raster_m));
    inside_.resize(static_cast<size_t>(rx_) * ry_);
    for (int j = 0; j < ry_; ++j)
      for (int i = 0; i < rx_; ++i) {
        const Eigen::Vector2d c = origin_ + Eigen::Vector2d((i + 0.5) * o.raster_m, (j + 0.5) * o.raster_m);
        inside_[static_cast<size_t>(j) * rx_ + i] = path.Inside(c) ? 1 : 0;
      }
    cx_ = static_cast<int>(std::ceil(size.x() / o.cell_m));
    cy_ = static_cast<int>(std::ceil(size.y() / o.cell_m));
  }

  bool Inside(double x, double y) const {
    const int i = static_cast<int>(std::floor((x - origin_.x()) / o_.raster_m));
    const int j = static_cast<int>(std::floor((y - origin_.y()) / o_.raster_m));
    if (i < 0 || j < 0 || i >= rx_ || j >= ry_) return false;
    return inside_[static_cast<size_t>(j) * rx_ + i] != 0;
  }

  bool AtGoal(double x, double y) const {
    return (Eigen::Vector2d(x, y) - path_.goal()).norm() <= path_.goal_radius_m();
  }

  // Heading within 90 degrees of the centreline's direction at the state's
  // projection: the curve goes along the path, not round in loops.
  bool Forward(const State& s) const {
    const double rel = s.heading - path_.HeadingAt(path_.Project(Eigen::Vector2d(s.x, s.y)).s_m);
    return std::cos(rel) >= 0;
  }

  int64_t Cell(const State& s) const {
    const int i = static_cast<int>(std::floor((s.x - origin_.x()) / o_.cell_m));
    const int j = static_cast<int>(std::floor((s.y - origin_.y()) / o_.cell_m));
    double h = std::fmod(s.heading, 2 * kPi);
    if (h < 0) h += 2 * kPi;
    const int k = std::min(o_.heading_cells - 1, static_cast<int>(h / (2 * kPi) * o_.heading_cells));
    if (i < 0 || j < 0 || i >= cx_ || j >= cy_) return -1;
    return (static_cast<int64_t>(k) * cy_ + j) * cx_ + i;
  }

  bool Reachable(double left_per_m, double right_per_m) { return ReachableBand(-right_per_m, left_per_m); }

  // Signed curvatures in [lo, hi] (+ left).
  bool ReachableBand(double lo, double hi) {
    // The arcs: with 0 in the band, 0 and levels_per_side evenly up to each
    // end; else 2 levels_per_side + 1 evenly from lo to hi. Each as points
    // every check_spacing_m or less in the frame of its start (x along the
    // heading), the last one its end.
    std::vector<double> kappas;
    if (lo <= 0 && hi >= 0) {
      kappas.push_back(0.0);
      for (int l = 1; l <= o_.levels_per_side; ++l) {
        const double f = static_cast<double>(l) / o_.levels_per_side;
        if (hi > 0) kappas.push_back(f * hi);
        if (lo < 0) kappas.push_back(f * lo);
      }
    } else {
      const int n = 2 * o_.levels_per_side;
      for (int l = 0; l <= n; ++l) kappas.push_back(lo + (hi - lo) * l / n);
    }
    const int n = std::max(2, static_cast<int>(std::ceil(o_.step_m / o_.check_spacing_m)));
    std::vector<std::vector<Eigen::Vector2d>> arcs;
    for (const double k : kappas) {
      std::vector<Eigen::Vector2d> pts;
      for (int i = 1; i <= n; ++i) {
        const double t = o_.step_m * i / n;
        pts.push_back(k == 0 ? Eigen::Vector2d(t, 0) : Eigen::Vector2d(std::sin(k * t) / k, (1 - std::cos(k * t)) / k));
      }
      arcs.push_back(std::move(pts));
    }
    visited_.assign(static_cast<size_t>(cx_) * cy_ * o_.heading_cells, 0);
    std::vector<State> queue;
    const State start{path_.start().xy.x(), path_.start().xy.y(), path_.start().yaw_rad};
    if (AtGoal(start.x, start.y)) return true;
    const int64_t c0 = Cell(start);
    if (c0 < 0) return false;
    visited_[static_cast<size_t>(c0)] = 1;
    queue.push_back(start);
    for (size_t next = 0; next < queue.size(); ++next) {
      const State s = queue[next];
      const double c = std::cos(s.heading), sn = std::sin(s.heading);
      for (size_t a = 0; a < arcs.size(); ++a) {
        bool inside = true, goal = false;
        double x = 0, y = 0;
        for (const auto& p : arcs[a]) {
          x = s.x + c * p.x() - sn * p.y();
          y = s.y + sn * p.x() + c * p.y();
          if (!Inside(x, y)) {
            inside = false;
            break;
          }
          if (AtGoal(x, y)) {
            goal = true;
            break;
          }
        }
        if (goal) return true;
        if (!inside) continue;
        const State e{x, y, s.heading + kappas[a] * o_.step_m};
        if (!Forward(e)) continue;
        const int64_t cell = Cell(e);
        if (cell < 0 || visited_[static_cast<size_t>(cell)]) continue;
        visited_[static_cast<size_t>(cell)] = 1;
        queue.push_back(e);
      }
    }
    return false;
  }

 private:
  const Path& path_;
  TurnDemandOptions o_;
  Eigen::Vector2d origin_;
  int rx_ = 0, ry_ = 0, cx_ = 0, cy_ = 0;
  std::vector<uint8_t> inside_;
  std::vector<uint8_t> visited_;
};

// The least b in [0, max] with reachable(b), to the tolerance (the upper end
// of the last bracket, so a bound that reaches the goal); +inf if max does not.
template <typename F>
double LeastBound(double max, double tolerance, F reachable) {
  if (!reachable(max)) return TurnDemand::kUnreachable;
  if (reachable(0.0)) return 0.0;
  double lo = 0, hi = max;
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (reachable(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

bool GoalReachableWithCurvature(const Path& path, double left_per_m, double right_per_m,
                                const TurnDemandOptions& options) {
  HRLQ_CHECK(left_per_m >= 0 && right_per_m >= 0, "curvature bounds must be >= 0");
  Search search(path, options);
  return search.Reachable(left_per_m, right_per_m);
}

bool GoalReachableWithCurvatureBand(const Path& path, double min_per_m, double max_per_m,
                                    const TurnDemandOptions& options) {
  HRLQ_CHECK(std::isfinite(min_per_m) && std::isfinite(max_per_m) && min_per_m <= max_per_m,
             "curvature band must be finite and ordered");
  Search search(path, options);
  return search.ReachableBand(min_per_m, max_per_m);
}

TurnDemand ComputeTurnDemand(const Path& path, const TurnDemandOptions& options) {
  Search search(path, options);
  TurnDemand d;
  const double max = options.max_curvature_per_m, tol = options.tolerance_per_m;
  d.max_curvature_per_m = max;
  d.curvature_per_m = LeastBound(max, tol, [&](double k) { return search.Reachable(k, k); });
  d.right_curvature_per_m = LeastBound(max, tol, [&](double k) { return search.Reachable(max, k); });
  d.left_curvature_per_m = LeastBound(max, tol, [&](double k) { return search.Reachable(k, max); });
  return d;
}

}  // namespace hrlq
