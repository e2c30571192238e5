#include "task/turn_demand.h"

#include <fmt/format.h>
#include <numbers>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <vector>

#include "core/csv.h"
#include "core/error.h"

namespace hrlq {
namespace {

// Bounds of the search's grids (see Search).
constexpr double kMaxRasterCells = 2e6;
constexpr double kMaxSearchStates = 8e6;

struct State {
  double x, y, heading;
};

// The region on a raster over its bounding box, and the search over it.
class Search {
 public:
  Search(const Path& path, const TurnDemandOptions& o) : path_(path), o_(o) {
    HRLQ_CHECK(o.cell_m > 0 && o.step_m > std::sqrt(2.0) * o.cell_m && o.raster_m > 0 && o.heading_cells >= 8 &&
                   o.levels_per_side >= 1 && o.tolerance_per_m > 0 && o.max_curvature_per_m > 0 &&
                   o.check_spacing_m > 0 && o.curvature_bin_per_m > 0,
               "TurnDemandOptions out of range");
    Eigen::Vector2d lo = path.start().xy, hi = lo;
    for (const auto& p : path.RegionOutline()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // The search scales with the path: over a region whose raster or state
    // grid would pass kMaxRasterCells or kMaxSearchStates, every length of
    // the search (raster, cell, step, check spacing) grows by one factor,
    // so memory and time stay bounded (about 100 MB and 20 s) and the
    // result is coarser in proportion. Every shipped path is far below the
    // bounds (at most 0.15 M raster cells and 3.5 M states): factor 1.
    {
      const Eigen::Vector2d ext = hi - lo;
      const double m0 = 2 * std::max(o.raster_m, o.cell_m);
      const double area = (ext.x() + 2 * m0) * (ext.y() + 2 * m0);
      const double f = std::max({1.0, std::sqrt(area / (o.raster_m * o.raster_m) / kMaxRasterCells),
                                 std::sqrt(area / (o.cell_m * o.cell_m) * o.heading_cells / kMaxSearchStates)});
      if (f > 1) o_.raster_m *= f, o_.cell_m *= f, o_.step_m *= f, o_.check_spacing_m *= f;
    }
    // The unscaled margin: a scaled one could reach past the path's own grid,
    // where each Path::Inside is a search over every segment.
    const double margin = 2 * std::max(o.raster_m, o.cell_m);
    origin_ = lo - Eigen::Vector2d::Constant(margin);
    const Eigen::Vector2d size = hi - lo + Eigen::Vector2d::Constant(2 * margin);
    rx_ = static_cast<int>(std::ceil(size.x() / o_.raster_m));
    ry_ = static_cast<int>(std::ceil(size.y() / o_.raster_m));
    inside_.resize(static_cast<size_t>(rx_) * ry_);
    for (int j = 0; j < ry_; ++j)
      for (int i = 0; i < rx_; ++i) {
        const Eigen::Vector2d c = origin_ + Eigen::Vector2d((i + 0.5) * o_.raster_m, (j + 0.5) * o_.raster_m);
        inside_[static_cast<size_t>(j) * rx_ + i] = path.Inside(c) ? 1 : 0;
      }
    cx_ = static_cast<int>(std::ceil(size.x() / o_.cell_m));
    cy_ = static_cast<int>(std::ceil(size.y() / o_.cell_m));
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
    double h = std::fmod(s.heading, 2 * std::numbers::pi);
    if (h < 0) h += 2 * std::numbers::pi;
    const int k = std::min(o_.heading_cells - 1, static_cast<int>(h / (2 * std::numbers::pi) * o_.heading_cells));
    if (i < 0 || j < 0 || i >= cx_ || j >= cy_) return -1;
    return (static_cast<int64_t>(k) * cy_ + j) * cx_ + i;
  }

  // Each arc as points every check_spacing_m or less in the frame of its
  // start (x along the heading), the last one its end.
  std::vector<std::vector<Eigen::Vector2d>> Arcs(const std::vector<double>& kappas) const {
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
    return arcs;
  }

  enum class Walk { kLeft, kGoal, kEnd };
  // Walks one arc from s: out of the region (or turned back), into the goal
  // disc (*walked: the arc length to there), or to its end (*end).
  Walk WalkArc(const State& s, const std::vector<Eigen::Vector2d>& arc, double kappa, State* end,
               double* walked = nullptr) const {
    const double c = std::cos(s.heading), sn = std::sin(s.heading);
    double x = 0, y = 0;
    for (size_t i = 0; i < arc.size(); ++i) {
      x = s.x + c * arc[i].x() - sn * arc[i].y();
      y = s.y + sn * arc[i].x() + c * arc[i].y();
      if (!Inside(x, y)) return Walk::kLeft;
      if (AtGoal(x, y)) {
        if (walked) *walked = o_.step_m * static_cast<double>(i + 1) / static_cast<double>(arc.size());
        return Walk::kGoal;
      }
    }
    *end = {x, y, s.heading + kappa * o_.step_m};
    return Forward(*end) ? Walk::kEnd : Walk::kLeft;
  }

  bool Reachable(double left_per_m, double right_per_m) {
    // The arcs: 0, and levels_per_side curvatures evenly up to each bound.
    std::vector<double> kappas = {0.0};
    for (int l = 1; l <= o_.levels_per_side; ++l) {
      const double f = static_cast<double>(l) / o_.levels_per_side;
      if (left_per_m > 0) kappas.push_back(f * left_per_m);
      if (right_per_m > 0) kappas.push_back(-f * right_per_m);
    }
    const auto arcs = Arcs(kappas);
    // Breadth first: every arc is one step, so the first curve into a cell
    // is as short as any.
    visited_.assign(static_cast<size_t>(cx_) * cy_ * o_.heading_cells, 0);
    std::vector<State> queue;
    const State start{path_.start().xy.x(), path_.start().xy.y(), path_.start().yaw_rad};
    if (AtGoal(start.x, start.y)) return true;
    const int64_t c0 = Cell(start);
    if (c0 < 0) return false;
    visited_[static_cast<size_t>(c0)] = 1;
    queue.push_back(start);
    for (size_t next = 0; next < queue.size(); ++next) {
      for (size_t a = 0; a < arcs.size(); ++a) {
        State e;
        const Walk w = WalkArc(queue[next], arcs[a], kappas[a], &e);
        if (w == Walk::kGoal) return true;
        if (w == Walk::kLeft) continue;
        const int64_t cell = Cell(e);
        if (cell < 0 || visited_[static_cast<size_t>(cell)]) continue;
        visited_[static_cast<size_t>(cell)] = 1;
        queue.push_back(e);
      }
    }
    return false;
  }

  // Earliest arrival at the goal over arcs of the given curvatures, each
  // walked at its speed (Dijkstra on time; a cell keeps its earliest state).
  double FastestRoute(const std::vector<SteadyCommand>& commands) {
    std::vector<double> kappas;
    for (const auto& c : commands) kappas.push_back(c.curvature_per_m);
    const auto arcs = Arcs(kappas);
    best_.assign(static_cast<size_t>(cx_) * cy_ * o_.heading_cells, std::numeric_limits<double>::infinity());
    struct Item {
      double t;
      int64_t order;  // ties: first pushed first, so the search is deterministic
      State s;
      bool operator>(const Item& o) const { return t != o.t ? t > o.t : order > o.order; }
    };
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    const State start{path_.start().xy.x(), path_.start().xy.y(), path_.start().yaw_rad};
    if (AtGoal(start.x, start.y)) return 0;
    const int64_t c0 = Cell(start);
    if (c0 < 0) return TurnDemand::kUnreachable;
    int64_t order = 0;
    best_[static_cast<size_t>(c0)] = 0;
    queue.push({0, order++, start});
    double arrival = std::numeric_limits<double>::infinity();
    while (!queue.empty()) {
      const Item it = queue.top();
      queue.pop();
      if (it.t >= arrival) break;                                   // nothing left can arrive sooner
      if (it.t > best_[static_cast<size_t>(Cell(it.s))]) continue;  // superseded
      for (size_t a = 0; a < arcs.size(); ++a) {
        State e;
        double walked = 0;
        const Walk w = WalkArc(it.s, arcs[a], kappas[a], &e, &walked);
        if (w == Walk::kGoal) {
          arrival = std::min(arrival, it.t + walked / commands[a].speed_mps);
          continue;
        }
        if (w == Walk::kLeft) continue;
        const double t = it.t + o_.step_m / commands[a].speed_mps;
        const int64_t cell = Cell(e);
        if (cell < 0 || t >= best_[static_cast<size_t>(cell)]) continue;
        best_[static_cast<size_t>(cell)] = t;
        queue.push({t, order++, e});
      }
    }
    return arrival;
  }

 private:
  const Path& path_;
  TurnDemandOptions o_;
  Eigen::Vector2d origin_;
  int rx_ = 0, ry_ = 0, cx_ = 0, cy_ = 0;
  std::vector<uint8_t> inside_;
  std::vector<uint8_t> visited_;
  std::vector<double> best_;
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

double FastestRoute(const Path& path, const std::vector<SteadyCommand>& commands, const TurnDemandOptions& options) {
  for (const auto& c : commands)
    HRLQ_CHECK(std::isfinite(c.curvature_per_m) && std::isfinite(c.speed_mps) && c.speed_mps > 0,
               "a steady command needs a finite curvature and a speed > 0");
  // Per bin of curvature, only the fastest command (the same turn, slower,
  // never arrives sooner); bins in order of curvature.
  std::map<int64_t, SteadyCommand> fastest;
  for (const auto& c : commands) {
    const auto bin = static_cast<int64_t>(std::floor(c.curvature_per_m / options.curvature_bin_per_m));
    auto [it, added] = fastest.emplace(bin, c);
    if (!added && c.speed_mps > it->second.speed_mps) it->second = c;
  }
  std::vector<SteadyCommand> kept;
  for (const auto& [bin, c] : fastest) kept.push_back(c);
  if (kept.empty()) return TurnDemand::kUnreachable;
  Search search(path, options);
  return search.FastestRoute(kept);
}

SweepCommands ReadSweepCommands(const std::string& file) {
  CsvSchema schema;
  schema.required = {"heading_change_rad", "path_length_m", "mean_speed_mps", "fell_fraction"};
  schema.text = {"set"};
  schema.wanted = [](const std::string&) { return false; };  // only the required ones
  const CsvTable t = ReadNumericCsv(file, schema);
  if (t.rows.empty()) throw InputError(file, 0, "", "no commands (no rows)");
  const size_t h = t.Column("heading_change_rad"), l = t.Column("path_length_m"), v = t.Column("mean_speed_mps"),
               f = t.Column("fell_fraction");
  SweepCommands out;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    for (const size_t c : {l, v})
      if (row[c] < 0) throw InputError(file, t.line_of_row[r], t.header[c], fmt::format("{} is negative", row[c]));
    if (row[f] < 0 || row[f] > 1)
      throw InputError(file, t.line_of_row[r], "fell_fraction", fmt::format("{} is not in [0, 1]", row[f]));
    if (row[f] >= 0.5 || row[l] == 0 || row[v] == 0) {
      ++out.fallen;
      continue;
    }
    const double k = row[h] / row[l];
    out.min_per_m = out.steady.empty() ? k : std::min(out.min_per_m, k);
    out.max_per_m = out.steady.empty() ? k : std::max(out.max_per_m, k);
    out.steady.push_back({k, row[v]});
  }
  return out;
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
