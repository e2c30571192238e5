#include "task/path.h"

#include <fmt/format.h>
#include <numbers>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/checks.h"
#include "core/error.h"
#include "core/limits.h"

namespace hrlq {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Input points closer than this count as repeated: a segment this short has
// no usable direction.
constexpr double kMinPointSpacingM = 1e-6;
// Beyond this many samples the path is certainly a mistake (and would take
// hundreds of megabytes).
constexpr size_t kMaxSamples = 1000000;
// Coordinates beyond this are a unit mistake, and squares of them would lose
// the precision the geometry needs.
constexpr double kMaxCoordinateM = 1e6;
// The overlap check probes every width / 20; a path longer than this many
// widths would take too long to check (and is surely a unit mistake).
constexpr double kMaxLengthInWidths = 1e5;
// Cap on grid cells; a huge sparse path gets coarser cells rather than a
// huge grid (still exact, only slower).
constexpr double kMaxGridCells = 1 << 20;
// Bends sharper than this get an arc on their outer boundary.
constexpr double kArcStepRad = 5.0 * std::numbers::pi / 180.0;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
Eigen::Vector2d LeftNormal(const Eigen::Vector2d& t) { return {-t.y(), t.x()}; }
bool Finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }
std::string Xy(const Eigen::Vector2d& p) { return fmt::format("({:.3f}, {:.3f})", p.x(), p.y()); }

bool Fail(PathSpecProblem* problem, std::string field, int point, int other, std::string message) {
  if (problem) *problem = PathSpecProblem{std::move(field), point, other, std::move(message)};
  return false;
}

// Squared distance from q to segment [a, b] and the clamped parameter of the
// closest point. One function for the grid search and the brute force, so that
// both compute bit-identical distances and agree on ties.
struct SegmentHit {
  double d2;
  double t;      // in [0, 1]
  double t_raw;  // unclamped
};
SegmentHit ClosestOnSegment(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t_raw = (q - a).dot(d) / d.squaredNorm();
  const double t = std::clamp(t_raw, 0.0, 1.0);
  // At t == 1 the vertex itself, so that the two segments sharing a vertex give
  // the same distance there and the tie goes to the lower one.
  const Eigen::Vector2d c = t >= 1 ? b : Eigen::Vector2d(a + t * d);
  return {(q - c).squaredNorm(), t, t_raw};
}

// Centripetal Catmull-Rom (alpha = 1/2) on one span P1 -> P2, by the
// Barry-Goldman pyramid; t in [t1, t2].
struct CatmullRomSpan {
  Eigen::Vector2d p0, p1, p2, p3;
  double t0 = 0, t1 = 0, t2 = 0, t3 = 0;
  CatmullRomSpan(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d)
      : p0(a), p1(b), p2(c), p3(d) {
    t1 = t0 + std::sqrt((p1 - p0).norm());
    t2 = t1 + std::sqrt((p2 - p1).norm());
    t3 = t2 + std::sqrt((p3 - p2).norm());
  }
  Eigen::Vector2d operator()(double t) const {
    const Eigen::Vector2d a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
    const Eigen::Vector2d a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
    const Eigen::Vector2d a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
    const Eigen::Vector2d b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
    const Eigen::Vector2d b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
    return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
  }
};

bool CheckScalars(const PathSpec& spec, PathSpecProblem* problem) {
  const double w = spec.width_m;
  if (!(std::isfinite(w) && w > 0 && w <= 1000))
    return Fail(problem, "width_m", -1, -1, fmt::format("must be in (0, 1000] m, got {}", w));
  if (spec.kind == CentrelineKind::kCatmullRom) {
    const double r = spec.resolution_m;
    if (!(std::isfinite(r) && r >= 1e-4 && r <= w / 4))
      return Fail(problem, "centreline.resolution_m", -1, -1,
                  fmt::format("must be in [0.0001, width_m / 4 = {}] m, got {}", w / 4, r));
  }
  if (!(FiniteInRange(spec.time_limit_s, 0, kMaxEpisodeS) && spec.time_limit_s > 0))
    return Fail(problem, "time_limit_s", -1, -1,
                fmt::format("must be in (0, {}] s, got {}", kMaxEpisodeS, CompactNumber(spec.time_limit_s)));
  if (spec.goal_radius_m && !(std::isfinite(*spec.goal_radius_m) && *spec.goal_radius_m > 0))
    return Fail(problem, "goal_radius_m", -1, -1,
                fmt::format("must be a finite number > 0, got {}", *spec.goal_radius_m));
  if (!Finite(spec.start.xy) || !std::isfinite(spec.start.yaw_rad))
    return Fail(problem, "start", -1, -1, "position and yaw must be finite");
  return true;
}

bool CheckPoints(const PathSpec& spec, PathSpecProblem* problem) {
  const auto& p = spec.points;
  if (p.size() < 2)
    return Fail(problem, "centreline", -1, -1, fmt::format("needs at least 2 points, got {}", p.size()));
  for (size_t i = 0; i < p.size(); ++i) {
    if (!Finite(p[i])) return Fail(problem, "centreline", static_cast<int>(i), -1, "coordinates must be finite");
    if (p[i].cwiseAbs().maxCoeff() > kMaxCoordinateM)
      return Fail(problem, "centreline", static_cast<int>(i), -1,
                  fmt::format("coordinates {} are beyond {:g} m", Xy(p[i]), kMaxCoordinateM));
  }
  // Any two equal points: sort the indices by coordinates and compare
  // neighbours; report the later point of the earliest repetition.
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (p[a].x() != p[b].x()) return p[a].x() < p[b].x();
    if (p[a].y() != p[b].y()) return p[a].y() < p[b].y();
    return a < b;
  });
  // Within a run of equal points the indices ascend: the run's first is the
  // original, its second the earliest repetition of it.
  int rep = -1, first = -1;
  size_t run = 0;
  for (size_t k = 1; k < order.size(); ++k) {
    if (p[order[k]] != p[order[run]]) {
      run = k;
    } else if (k == run + 1 && (rep < 0 || order[k] < rep)) {
      rep = order[k];
      first = order[run];
    }
  }
  if (rep >= 0)
    return Fail(problem, "centreline", rep, first, fmt::format("repeats point {} at {}", first, Xy(p[rep])));
  for (size_t i = 1; i < p.size(); ++i) {
    const double d = (p[i] - p[i - 1]).norm();
    if (d < kMinPointSpacingM)
      return Fail(problem, "centreline", static_cast<int>(i), static_cast<int>(i - 1),
                  fmt::format("is {:g} m from point {}: consecutive points must be at least "
                              "{:g} m apart",
                              d, i - 1, kMinPointSpacingM));
  }
  return true;
}

// The phantom point before pts[a] (beyond the end), where the next two
// points are pts[b] and pts[c]: pts[c] mirrored across the perpendicular
// bisector of pts[a] pts[b]. The end span is then symmetric, so the curve
// keeps bending at the ends as the first (last) three points bend (a circle's
// points give the circle) instead of straightening with an inflection, as the
// common phantom 2 pts[a] - pts[b] makes it. Three points on a line give a
// straight end. With only two points, the line through them.
Eigen::Vector2d Phantom(const std::vector<Eigen::Vector2d>& pts, size_t a, size_t b, size_t c) {
  if (pts.size() < 3) return 2 * pts[a] - pts[b];
  const Eigen::Vector2d u = (pts[b] - pts[a]).normalized();
  const Eigen::Vector2d mid = 0.5 * (pts[a] + pts[b]);
  return pts[c] - 2 * (pts[c] - mid).dot(u) * u;
}

}  // namespace

std::vector<Eigen::Vector2d> SampleCatmullRom(const std::vector<Eigen::Vector2d>& pts, double resolution_m,
                                              std::vector<int>* source) {
  HRLQ_CHECK(pts.size() >= 2, "Catmull-Rom needs at least 2 points");
  HRLQ_CHECK(resolution_m > 0, "resolution must be positive");
  const size_t m = pts.size();
  std::vector<Eigen::Vector2d> out{pts[0]};
  if (source) *source = {0};
  for (size_t k = 0; k + 1 < m; ++k) {
    const Eigen::Vector2d p0 = k > 0 ? pts[k - 1] : Phantom(pts, 0, 1, 2);
    const Eigen::Vector2d p3 = k + 2 < m ? pts[k + 2] : Phantom(pts, m - 1, m - 2, m - 3);
    const CatmullRomSpan span(p0, pts[k], pts[k + 1], p3);
    // A dense table of arc length against the parameter, inverted to place
    // the samples at equal arc-length steps.
    const double chord = (pts[k + 1] - pts[k]).norm();
    const int dense = std::max(64, static_cast<int>(std::ceil(16.0 * chord / resolution_m)));
    std::vector<double> tt(dense + 1), len(dense + 1, 0.0);
    Eigen::Vector2d prev = pts[k];
    for (int i = 0; i <= dense; ++i) {
      tt[i] = span.t1 + (span.t2 - span.t1) * i / dense;
      const Eigen::Vector2d q = i == dense ? pts[k + 1] : span(tt[i]);
      if (i > 0) len[i] = len[i - 1] + (q - prev).norm();
      prev = q;
    }
    const double total = len[dense];
    const int n = std::max(1, static_cast<int>(std::ceil(total / resolution_m)));
    int i = 0;
    for (int j = 1; j < n; ++j) {
      const double target = total * j / n;
      while (len[i + 1] < target) ++i;
      const double step = len[i + 1] - len[i];
      const double f = step > 0 ? (target - len[i]) / step : 0.0;
      out.push_back(span(tt[i] + f * (tt[i + 1] - tt[i])));
      if (source) source->push_back(static_cast<int>(2 * j < n ? k : k + 1));
    }
    out.push_back(pts[k + 1]);  // exactly through the control point
    if (source) source->push_back(static_cast<int>(k + 1));
  }
  return out;
}

std::shared_ptr<const Path> Path::Create(PathSpec spec, const std::string& source) {
  PathSpecProblem problem;
  auto path = TryCreate(std::move(spec), &problem);
  if (!path) {
    std::string field = problem.field;
    if (problem.point >= 0) field += fmt::format(".points[{}]", problem.point);
    throw InputError(source, 0, field, problem.message);
  }
  return path;
}

std::shared_ptr<const Path> Path::TryCreate(PathSpec spec, PathSpecProblem* problem) {
  if (!CheckScalars(spec, problem) || !CheckPoints(spec, problem)) return nullptr;
  std::shared_ptr<Path> path(new Path());
  if (!path->SampleCentreline(spec, problem)) return nullptr;
  path->MeasureArcLength();
  if (!path->CheckLength(spec.width_m, problem) || !path->MeasureCurvature(0.5 * spec.width_m, problem)) return nullptr;
  path->spec_ = std::move(spec);
  path->BuildGrid();
  if (!path->CheckNoOverlap(problem) || !path->CheckStartAndGoal(problem)) return nullptr;
  path->BuildBoundaries();
  return path;
}

// The centreline's samples: a polyline's points, or the Catmull-Rom curve
// through them at the spec's resolution (both bounded before allocating).
bool Path::SampleCentreline(const PathSpec& spec, PathSpecProblem* problem) {
  if (spec.kind == CentrelineKind::kPolyline) {
    if (spec.points.size() > kMaxSamples) {
      Fail(problem, "centreline", -1, -1, fmt::format("has {} points, more than {}", spec.points.size(), kMaxSamples));
      return false;
    }
    samples_ = spec.points;
    source_point_.resize(spec.points.size());
    std::iota(source_point_.begin(), source_point_.end(), 0);
  } else {
    // The curve is at least as long as its chords; refuse before allocating.
    double chords = 0;
    for (size_t i = 1; i < spec.points.size(); ++i) chords += (spec.points[i] - spec.points[i - 1]).norm();
    if (chords / spec.resolution_m > static_cast<double>(kMaxSamples)) {
      Fail(problem, "centreline.resolution_m", -1, -1,
           fmt::format("{} m gives more than {} samples over a centreline of {:.1f} m", spec.resolution_m, kMaxSamples,
                       chords));
      return false;
    }
    samples_ = SampleCatmullRom(spec.points, spec.resolution_m, &source_point_);
  }

  return true;
}

// Arc length at each sample and each segment's unit direction.
void Path::MeasureArcLength() {
  const auto& q = samples_;
  const int n = static_cast<int>(q.size()) - 1;  // segments
  s_.assign(q.size(), 0.0);
  tangent_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = q[i + 1] - q[i];
    const double len = d.norm();
    HRLQ_CHECK(len > 0, "zero-length centreline segment");
    s_[i + 1] = s_[i] + len;
    tangent_[i] = d / len;
  }
}

// The centreline at most kMaxLengthInWidths widths long.
bool Path::CheckLength(double w, PathSpecProblem* problem) const {
  if (s_.back() > kMaxLengthInWidths * w) {
    Fail(problem, "width_m", -1, -1,
         fmt::format("the centreline is {:.1f} m long, more than {:g} times the width {:g} m", s_.back(),
                     kMaxLengthInWidths, w));
    return false;
  }

  return true;
}

// Curvature at each vertex (the circle through it and its neighbours), the
// turns' totals, and the region not folding (radius at least half the width `r`).
bool Path::MeasureCurvature(double r, PathSpecProblem* problem) {
  const auto& q = samples_;
  const int n = num_segments();
  // Curvature: the circle through each vertex and its neighbours.
  kappa_.assign(q.size(), 0.0);
  CurvatureSummary& cs = curvature_;
  cs.min_radius_at = q[0];
  int sharpest = -1;
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector2d a = q[i] - q[i - 1], b = q[i + 1] - q[i], c = q[i + 1] - q[i - 1];
    const double cr = Cross(a, b);
    const double cn = c.norm();
    const double kappa = cn > 0 ? 2.0 * cr / (a.norm() * b.norm() * cn) : kInf;
    kappa_[i] = kappa;
    const double turn = std::atan2(cr, a.dot(b));
    (turn > 0 ? cs.left_turn_deg : cs.right_turn_deg) += std::abs(turn) * 180.0 / std::numbers::pi;
    if (std::abs(kappa) > cs.max_curvature_per_m) {
      cs.max_curvature_per_m = std::abs(kappa);
      cs.min_radius_at = q[i];
      sharpest = i;
    }
  }
  cs.min_radius_m = cs.max_curvature_per_m > 0 ? 1.0 / cs.max_curvature_per_m : kInf;
  if (sharpest >= 0 && cs.min_radius_m < r) {
    Fail(problem, "centreline", source_point_[sharpest], -1,
         fmt::format("the region folds: radius of curvature {:.3f} m at {} is below half the "
                     "width ({:g} m)",
                     cs.min_radius_m, Xy(q[sharpest]), r));
    return false;
  }

  return true;
}

bool Path::CheckNoOverlap(PathSpecProblem* problem) const {
  const double w = spec_.width_m, r = 0.5 * w;
  const auto& q = samples_;
  const int n = num_segments();
  // Overlap: a point of the centreline must not come within the width of a
  // part of the centreline more than pi * r further along it. (On a curve
  // whose radius of curvature is at least r, the chord between two points
  // less than pi * r apart along it is at least 2 r sin(arc / 2r), which
  // grows with the arc: Schur's comparison with the circle of radius r. So
  // nearby parts cannot fold onto each other once the curvature check has
  // passed, and only farther parts are compared.) The near point is probed
  // every w / 20 along each segment and compared with the exact far part of
  // every segment nearby, forwards only.
  const double far_m = std::numbers::pi * r;
  const double probe_m = w / 20.0;
  // The closest such approach is reported, not the first found, so that the
  // message shows how far the parts are from the width.
  struct Approach {
    double d = kInf;
    Eigen::Vector2d near, far;
    int near_sample = -1, far_sample = -1;
    double along_m = 0;
  } worst;
  for (int i = 0; i < n; ++i) {
    const double len = s_[i + 1] - s_[i];
    const int probes = std::max(1, static_cast<int>(std::ceil(len / probe_m)));
    for (int k = 0; k < probes; ++k) {
      const double f = static_cast<double>(k) / probes;
      const Eigen::Vector2d p = q[i] + f * (q[i + 1] - q[i]);
      const double sp = s_[i] + f * len;
      if (sp + far_m >= Length()) break;
      const auto cell = [&](double v, double o) { return static_cast<int>(std::floor((v - o) / grid_cell_m_)); };
      const int x0 = std::max(0, cell(p.x() - w, grid_origin_.x()));
      const int x1 = std::min(grid_nx_ - 1, cell(p.x() + w, grid_origin_.x()));
      const int y0 = std::max(0, cell(p.y() - w, grid_origin_.y()));
      const int y1 = std::min(grid_ny_ - 1, cell(p.y() + w, grid_origin_.y()));
      for (int cy = y0; cy <= y1; ++cy)
        for (int cx = x0; cx <= x1; ++cx) {
          const int c = cy * grid_nx_ + cx;
          for (int e = grid_offsets_[c]; e < grid_offsets_[c + 1]; ++e) {
            const int j = grid_segments_[e];
            const double lo = std::max(s_[j], sp + far_m);
            if (lo >= s_[j + 1]) continue;
            // The part of segment j at least far_m further along.
            const Eigen::Vector2d a = q[j] + (lo - s_[j]) * tangent_[j];
            const Eigen::Vector2d b = q[j + 1];
            const Eigen::Vector2d cpt =
                (b - a).squaredNorm() > 0 ? Eigen::Vector2d(a + ClosestOnSegment(p, a, b).t * (b - a)) : a;
            const double d = (p - cpt).norm();
            if (d < w && d < worst.d) {
              const double s_far = s_[j] + (cpt - q[j]).norm();
              worst.d = d;
              worst.near = p;
              worst.far = cpt;
              worst.near_sample = f < 0.5 ? i : i + 1;
              worst.far_sample = s_far - s_[j] <= s_[j + 1] - s_far ? j : j + 1;
              worst.along_m = s_far - sp;
            }
          }
        }
    }
  }
  if (worst.far_sample >= 0) {
    Fail(problem, "centreline", source_point_[worst.far_sample], source_point_[worst.near_sample],
         fmt::format("the region overlaps itself: the centreline at {} comes within {:.3f} m of "
                     "its part at {}, {:.2f} m before it along the path; parts more than {:.3f} m "
                     "apart along it must be at least the width ({:g} m) apart",
                     Xy(worst.far), worst.d, Xy(worst.near), worst.along_m, far_m, w));
    return false;
  }

  return true;
}

// The start inside the region and outside the goal disc; the goal radius.
bool Path::CheckStartAndGoal(PathSpecProblem* problem) {
  const double r = 0.5 * spec_.width_m;
  // The start.
  const PathProjection sp = Project(spec_.start.xy);
  if (!Inside(sp)) {
    std::string why =
        sp.beyond_end_m > 0
            ? fmt::format("lies {:.3f} m beyond the flat cap at the {} of the path", sp.beyond_end_m,
                          sp.s_m == 0 ? "start" : "end")
            : fmt::format("is {:.3f} m from the centreline, more than half the width ({:g} m)", sp.distance_m, r);
    Fail(problem, "start", -1, -1, fmt::format("{} is outside the path region: it {}", Xy(spec_.start.xy), why));
    return false;
  }
  goal_radius_m_ = spec_.goal_radius_m.value_or(r);
  const double start_to_goal = (spec_.start.xy - goal()).norm();
  if (!(start_to_goal > goal_radius_m_)) {
    Fail(problem, spec_.goal_radius_m ? "goal_radius_m" : "start", -1, -1,
         fmt::format("the start is {:.3f} m from the goal, within the goal radius {:g} m: the "
                     "episode would end at once",
                     start_to_goal, goal_radius_m_));
    return false;
  }
  return true;
}

void Path::BuildGrid() {
  const double w = spec_.width_m;
  Eigen::Vector2d lo = samples_[0], hi = samples_[0];
  for (const auto& p : samples_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= w;
  hi.array() += w;
  // Cells of a quarter of the width. Half, a quarter and an eighth cost the
  // same within timing noise on the shipped paths (0.2 to 0.3 us a query,
  // bench/bench_path.cc); a sixteenth was slower.
  double cell = 0.25 * w;
  const Eigen::Vector2d ext = hi - lo;
  const double cells = std::ceil(ext.x() / cell) * std::ceil(ext.y() / cell);
  if (cells > kMaxGridCells) cell *= std::sqrt(cells / kMaxGridCells);
  grid_origin_ = lo;
  grid_cell_m_ = cell;
  grid_nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / cell)));
  grid_ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / cell)));
  const int total = grid_nx_ * grid_ny_;
  const int n = num_segments();
  auto range = [&](int j, int* x0, int* x1, int* y0, int* y1) {
    const Eigen::Vector2d a = samples_[j].cwiseMin(samples_[j + 1]);
    const Eigen::Vector2d b = samples_[j].cwiseMax(samples_[j + 1]);
    auto cx = [&](double v) {
      return std::clamp(static_cast<int>(std::floor((v - grid_origin_.x()) / cell)), 0, grid_nx_ - 1);
    };
    auto cy = [&](double v) {
      return std::clamp(static_cast<int>(std::floor((v - grid_origin_.y()) / cell)), 0, grid_ny_ - 1);
    };
    *x0 = cx(a.x());
    *x1 = cx(b.x());
    *y0 = cy(a.y());
    *y1 = cy(b.y());
  };
  std::vector<int> count(total + 1, 0);
  for (int j = 0; j < n; ++j) {
    int x0, x1, y0, y1;
    range(j, &x0, &x1, &y0, &y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++count[y * grid_nx_ + x + 1];
  }
  std::partial_sum(count.begin(), count.end(), count.begin());
  grid_offsets_ = count;
  grid_segments_.assign(count.back(), 0);
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (int j = 0; j < n; ++j) {
    int x0, x1, y0, y1;
    range(j, &x0, &x1, &y0, &y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) grid_segments_[fill[y * grid_nx_ + x]++] = j;
  }
}

void Path::BuildBoundaries() {
  const double r = half_width_m();
  const int n = num_segments();
  for (int side = 0; side < 2; ++side) {
    const double sigma = side == 0 ? 1.0 : -1.0;  // left, right
    std::vector<Eigen::Vector2d>& out = side == 0 ? left_ : right_;
    out.clear();
    out.push_back(samples_[0] + sigma * r * LeftNormal(tangent_[0]));
    for (int i = 1; i < n; ++i) {
      const Eigen::Vector2d na = LeftNormal(tangent_[i - 1]), nb = LeftNormal(tangent_[i]);
      const double turn = std::atan2(Cross(tangent_[i - 1], tangent_[i]), tangent_[i - 1].dot(tangent_[i]));
      if (sigma * turn >= 0 || std::abs(turn) <= kArcStepRad) {
        // Inner side (or a gentle bend): the offset lines meet at the mitre point.
        out.push_back(samples_[i] + sigma * r * (na + nb) / (1.0 + na.dot(nb)));
      } else {
        // Outer side: the tube's boundary is an arc around the vertex.
        // (The margin keeps exact multiples of the step, like 90 degrees, at
        // their count despite rounding.)
        const int pieces = static_cast<int>(std::ceil(std::abs(turn) / kArcStepRad - 1e-9));
        const double a0 = std::atan2(sigma * na.y(), sigma * na.x());
        for (int k = 0; k <= pieces; ++k) {
          const double a = a0 + turn * k / pieces;
          out.push_back(samples_[i] + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
      }
    }
    out.push_back(samples_[n] + sigma * r * LeftNormal(tangent_[n - 1]));
  }
}

std::vector<Eigen::Vector2d> Path::RegionOutline() const {
  std::vector<Eigen::Vector2d> out(right_.begin(), right_.end());
  out.insert(out.end(), left_.rbegin(), left_.rend());
  return out;
}

PathProjection Path::Finish(const Eigen::Vector2d& xy, int j) const {
  const Eigen::Vector2d& a = samples_[j];
  const Eigen::Vector2d& b = samples_[j + 1];
  const SegmentHit h = ClosestOnSegment(xy, a, b);
  PathProjection p;
  p.segment = j;
  p.point = a + h.t * (b - a);
  p.s_m = s_[j] + h.t * (s_[j + 1] - s_[j]);
  p.distance_m = std::sqrt(h.d2);
  const Eigen::Vector2d v = xy - p.point;
  const int n = num_segments();
  if (j == 0 && h.t_raw < 0) {
    p.beyond_end_m = -v.dot(tangent_[0]);
    p.lateral_m = Cross(tangent_[0], v);
  } else if (j == n - 1 && h.t_raw > 1) {
    p.beyond_end_m = v.dot(tangent_[n - 1]);
    p.lateral_m = Cross(tangent_[n - 1], v);
  } else {
    // At an interior vertex the side is judged against the bisecting tangent.
    Eigen::Vector2d t = tangent_[j];
    if (h.t <= 0 && j > 0) t = tangent_[j - 1] + tangent_[j];
    if (h.t >= 1 && j + 1 < n) t = tangent_[j] + tangent_[j + 1];
    if (t.squaredNorm() < 1e-24) t = tangent_[j];
    p.lateral_m = Cross(t, v) >= 0 ? p.distance_m : -p.distance_m;
  }
  return p;
}

PathProjection Path::ProjectBruteForce(const Eigen::Vector2d& xy) const {
  double best = kInf;
  int best_j = 0;
  for (int j = 0; j < num_segments(); ++j) {
    const double d2 = ClosestOnSegment(xy, samples_[j], samples_[j + 1]).d2;
    if (d2 < best) {  // strict: ties keep the lower segment
      best = d2;
      best_j = j;
    }
  }
  return Finish(xy, best_j);
}

PathProjection Path::Project(const Eigen::Vector2d& xy) const {
  const double ux = (xy.x() - grid_origin_.x()) / grid_cell_m_;
  const double uy = (xy.y() - grid_origin_.y()) / grid_cell_m_;
  // Outside the grid (or NaN): far from the path, where speed does not matter.
  if (!(ux >= 0 && uy >= 0 && ux < grid_nx_ && uy < grid_ny_)) return ProjectBruteForce(xy);
  const int cx = static_cast<int>(ux), cy = static_cast<int>(uy);
  double best = kInf;
  int best_j = -1;
  auto visit = [&](int x, int y) {
    const int c = y * grid_nx_ + x;
    for (int e = grid_offsets_[c]; e < grid_offsets_[c + 1]; ++e) {
      const int j = grid_segments_[e];
      const double d2 = ClosestOnSegment(xy, samples_[j], samples_[j + 1]).d2;
      if (d2 < best || (d2 == best && j < best_j)) {
        best = d2;
        best_j = j;
      }
    }
  };
  const int max_ring = std::max(grid_nx_, grid_ny_);
  for (int k = 0; k <= max_ring; ++k) {
    const int y0 = cy - k, y1 = cy + k, x0 = cx - k, x1 = cx + k;
    for (int y = std::max(0, y0); y <= std::min(grid_ny_ - 1, y1); ++y) {
      if (y == y0 || y == y1) {
        for (int x = std::max(0, x0); x <= std::min(grid_nx_ - 1, x1); ++x) visit(x, y);
      } else {
        if (x0 >= 0) visit(x0, y);
        if (x1 < grid_nx_ && x1 != x0) visit(x1, y);
      }
    }
    // Every segment not yet seen lies outside the square of rings 0..k, at
    // least as far as the nearest side of that square that has grid cells
    // beyond it. Strictly closer (with a margin for rounding) means no unseen
    // segment can win or tie.
    if (best_j >= 0) {
      double bound = std::numeric_limits<double>::infinity();
      if (x0 > 0) bound = std::min(bound, ux - x0);
      if (x1 < grid_nx_ - 1) bound = std::min(bound, x1 + 1 - ux);
      if (y0 > 0) bound = std::min(bound, uy - y0);
      if (y1 < grid_ny_ - 1) bound = std::min(bound, y1 + 1 - uy);
      bound *= grid_cell_m_ * (1.0 - 1e-9);
      if (best < bound * bound) break;
    }
  }
  return Finish(xy, best_j);
}

int Path::SegmentAt(double s_m) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s_m);
  const int i = static_cast<int>(it - s_.begin()) - 1;
  return std::clamp(i, 0, num_segments() - 1);
}

Eigen::Vector2d Path::PointAt(double s_m) const {
  const double s = std::clamp(s_m, 0.0, Length());
  const int j = SegmentAt(s);
  if (s >= s_[j + 1]) return samples_[j + 1];
  return samples_[j] + (s - s_[j]) * tangent_[j];
}

double Path::HeadingAt(double s_m) const {
  const Eigen::Vector2d& t = tangent_[SegmentAt(std::clamp(s_m, 0.0, Length()))];
  return std::atan2(t.y(), t.x());
}

PathFramePose Path::PathFrameOf(const Eigen::Vector2d& xy, double yaw_rad) const {
  const PathProjection p = Project(xy);
  return {p.lateral_m, p.s_m, yaw_rad - HeadingAt(p.s_m)};
}

}  // namespace hrlq
