#pragma once
// The path of the path-following task (the paper's section IV): a curved 2-D
// centreline and the allowed region around it, the tube of half-width
// width_m / 2 cut off by flat caps at both ends. A Path is immutable once
// built and shared by every rollout (const methods only, no caches, so any
// number of threads may use one Path).
//
// The centreline is a polyline: either the points as given, or a centripetal
// Catmull-Rom curve through control points sampled every resolution_m. All
// geometry (projection, region, boundaries) is that of the sampled polyline.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hrlq {

// A planar pose: position on the ground and heading.
struct Pose2 {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // m
  double yaw_rad = 0;                            // rad, counter-clockwise from +x
};

enum class CentrelineKind {
  kPolyline,    // the points are the centreline's vertices, joined by straight segments
  kCatmullRom,  // a smooth curve through the points (centripetal Catmull-Rom)
};

// What a path is built from, in code or from a path file (path_io.h). Values
// are checked by Path::TryCreate, which names the field at fault.
struct PathSpec {
  std::string name;         // for reports; may be empty
  std::string description;  // free text; may be empty
  // Full width of the allowed region, m (> 0). The region extends width_m / 2
  // to each side of the centreline.
  double width_m = 0.5;
  CentrelineKind kind = CentrelineKind::kCatmullRom;
  // Polyline vertices or control points (>= 2, no two equal), m.
  std::vector<Eigen::Vector2d> points;
  // Spacing of the samples of a Catmull-Rom curve, m, in [1e-4, width_m / 4].
  // Finer costs memory and projection time; coarser cuts corners. Unused for
  // a polyline.
  double resolution_m = 0.02;
  // Where the robot starts; must lie inside the region.
  Pose2 start;
  // The goal (the centreline's end point) counts as reached within this
  // distance, m. Unset: width_m / 2.
  std::optional<double> goal_radius_m;
  // Episode length, s (> 0).
  double time_limit_s = 20;
};

// What is wrong with a spec: the field (as in the path file: "width_m",
// "start", "goal_radius_m", "time_limit_s", "centreline.resolution_m",
// "centreline") and, for problems of the centreline, the index of the input
// point concerned.
struct PathSpecProblem {
  std::string field;
  int point = -1;  // index into PathSpec::points, -1 if none
  // Another point involved (e.g. the one repeated or approached), -1 if none.
  int other_point = -1;
  std::string message;  // the problem, one line, without the field
};

// The closest point of the centreline to a query point.
struct PathProjection {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // closest centreline point, m
  double s_m = 0;                                   // its arc length from the start, m, in [0, Length()]
  // Signed offset of the query from the centreline, m: + to the left of the
  // direction of travel. |lateral_m| == distance_m except beyond the end caps.
  double lateral_m = 0;
  double distance_m = 0;  // |query - point|, m
  // How far the query lies beyond the flat cap at the start or the end,
  // along the centreline's end tangent, m; 0 when it is not beyond either.
  double beyond_end_m = 0;
  int segment = 0;  // the closest segment: [sample(segment), sample(segment + 1)]
};

// A pose in the path's frame (PathFrameOf): the closest centreline point's
// arc length, the signed offset from it and the heading relative to the
// centreline's there. Invariant under any rigid motion of path and pose.
struct PathFramePose {
  double lateral_m = 0;          // PathProjection::lateral_m (+ left of the direction of travel)
  double s_m = 0;                // PathProjection::s_m
  double heading_error_rad = 0;  // yaw - HeadingAt(s_m), not wrapped (its cos and sin are what count)
};

struct CurvatureSummary {
  // Largest curvature of the sampled centreline, 1/m (circle through each
  // vertex and its two neighbours); 0 for a straight path.
  double max_curvature_per_m = 0;
  double min_radius_m = 0;                                  // 1 / max_curvature_per_m; +inf for a straight path
  Eigen::Vector2d min_radius_at = Eigen::Vector2d::Zero();  // where, m
  double left_turn_deg = 0;                                 // total counter-clockwise turning, deg (>= 0)
  double right_turn_deg = 0;                                // total clockwise turning, deg (>= 0)
};

class Path {
 public:
  // Builds the path, or returns nullptr and describes the first problem.
  // Problems: non-finite or out-of-range values, fewer than two points,
  // repeated points, a region that folds (radius of curvature below
  // width_m / 2) or overlaps itself (two parts of the centreline more than
  // pi * width_m / 4 apart along it but closer than width_m in the plane),
  // a start outside the region, a goal radius that contains the start.
  static std::shared_ptr<const Path> TryCreate(PathSpec spec, PathSpecProblem* problem);
  // As TryCreate, but throws InputError(source, 0, field, message).
  static std::shared_ptr<const Path> Create(PathSpec spec, const std::string& source = "path");

  const PathSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  double width_m() const { return spec_.width_m; }
  double half_width_m() const { return 0.5 * spec_.width_m; }
  const Pose2& start() const { return spec_.start; }
  double goal_radius_m() const { return goal_radius_m_; }
  double time_limit_s() const { return spec_.time_limit_s; }

  // The sampled centreline (>= 2 points, m) and the arc length at each, m.
  const std::vector<Eigen::Vector2d>& samples() const { return samples_; }
  const std::vector<double>& arc_length() const { return s_; }
  int num_segments() const { return static_cast<int>(samples_.size()) - 1; }
  double Length() const { return s_.back(); }
  const Eigen::Vector2d& goal() const { return samples_.back(); }
  // Index of the input point (PathSpec::points) nearest along the curve to
  // each sample; for a polyline, the sample's own index.
  const std::vector<int>& source_point() const { return source_point_; }

  // Boundaries of the region, from the start cap to the end cap, m, for
  // drawing. On the inner side of a bend the mitre point (exact); on the
  // outer side an arc in steps of 5 degrees, or for a bend of at most 5
  // degrees the mitre point, which lies less than 0.1% of the half-width
  // outside the region.
  const std::vector<Eigen::Vector2d>& left_boundary() const { return left_; }
  const std::vector<Eigen::Vector2d>& right_boundary() const { return right_; }
  // The region's outline as one closed polygon (counter-clockwise for a path
  // that does not wind around: left boundary reversed after the right one);
  // the first point is not repeated at the end.
  std::vector<Eigen::Vector2d> RegionOutline() const;

  // Closest point of the centreline. O(1) on average for queries near the
  // path (a uniform grid of segments); far queries fall back to brute force.
  // Ties go to the lower segment, so the result equals ProjectBruteForce.
  PathProjection Project(const Eigen::Vector2d& xy) const;
  // The same by checking every segment (reference for tests).
  PathProjection ProjectBruteForce(const Eigen::Vector2d& xy) const;
  // In the allowed region: within width_m / 2 of the centreline and not
  // beyond the flat caps at the start and the end. Boundary points are
  // inside; so are points up to kCapToleranceM beyond a cap, so that a point
  // built on the cap line (such as a start pose) is not decided by rounding.
  static constexpr double kCapToleranceM = 1e-9;
  bool Inside(const Eigen::Vector2d& xy) const { return Inside(Project(xy)); }
  bool Inside(const PathProjection& p) const {
    return p.distance_m <= half_width_m() && p.beyond_end_m <= kCapToleranceM;
  }

  // Centreline point and heading (rad) at arc length s_m, clamped to [0, Length()].
  Eigen::Vector2d PointAt(double s_m) const;
  double HeadingAt(double s_m) const;
  // The pose (xy, yaw) in the path's frame: one Project().
  PathFramePose PathFrameOf(const Eigen::Vector2d& xy, double yaw_rad) const;

  const CurvatureSummary& curvature() const { return curvature_; }
  // Signed curvature at each sample, 1/m (+ turning left); 0 at the ends.
  const std::vector<double>& sample_curvature() const { return kappa_; }

 private:
  Path() = default;
  int SegmentAt(double s_m) const;
  PathProjection Finish(const Eigen::Vector2d& xy, int segment) const;
  void BuildGrid();
  void BuildBoundaries();
  // TryCreate's stages, in order; each false (with *problem) refuses the spec.
  bool SampleCentreline(const PathSpec& spec, PathSpecProblem* problem);
  void MeasureArcLength();
  bool CheckLength(double w, PathSpecProblem* problem) const;
  bool MeasureCurvature(double r, PathSpecProblem* problem);
  bool CheckNoOverlap(PathSpecProblem* problem) const;
  bool CheckStartAndGoal(PathSpecProblem* problem);

  PathSpec spec_;
  double goal_radius_m_ = 0;
  std::vector<Eigen::Vector2d> samples_;
  std::vector<double> s_;
  std::vector<Eigen::Vector2d> tangent_;  // unit direction of each segment
  std::vector<int> source_point_;
  std::vector<double> kappa_;
  CurvatureSummary curvature_;
  std::vector<Eigen::Vector2d> left_, right_;

  // Uniform grid over the path's bounding box (grown by width_m on each
  // side): the segments whose bounding box touches each cell, in CSR form.
  Eigen::Vector2d grid_origin_ = Eigen::Vector2d::Zero();
  double grid_cell_m_ = 1;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<int> grid_offsets_;  // grid_nx_ * grid_ny_ + 1
  std::vector<int> grid_segments_;
};

// Samples a centripetal Catmull-Rom curve through `points` (>= 2, consecutive
// points distinct) at spacing at most `resolution_m`; the curve passes
// through every point. At each end the curve keeps bending as its first
// (last) three points do; three points on a line give a straight end.
// `source` (optional) receives, per sample, the nearest input point's index.
std::vector<Eigen::Vector2d> SampleCatmullRom(const std::vector<Eigen::Vector2d>& points, double resolution_m,
                                              std::vector<int>* source = nullptr);

}  // namespace hrlq
