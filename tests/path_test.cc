#include "task/path.h"

#include <gtest/gtest.h>
#include <numbers>

#include <cmath>
#include <limits>
#include <thread>

#include "core/error.h"
#include "core/random.h"
#include "path_specs.h"
#include "task/path_io.h"

namespace hrlq {
namespace {

using testing::Polyline;

// Control points on a circle of radius r from angle 0 to `arc_rad`, the
// centre at (0, r): starts at the origin heading +x, turning left.
PathSpec Arc(double radius_m, double arc_rad, int points, double width_m = 0.5) {
  PathSpec s;
  s.kind = CentrelineKind::kCatmullRom;
  s.width_m = width_m;
  for (int i = 0; i < points; ++i) {
    const double a = arc_rad * i / (points - 1);
    s.points.emplace_back(radius_m * std::sin(a), radius_m * (1 - std::cos(a)));
  }
  return s;
}

using testing::ShippedPath;

// Independent of Path's code: distance from q to the polyline and the cap tests.
double DistanceToPolyline(const std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& q) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const Eigen::Vector2d d = p[i + 1] - p[i];
    double t = (q - p[i]).dot(d) / d.squaredNorm();
    t = std::max(0.0, std::min(1.0, t));
    best = std::min(best, (q - (p[i] + t * d)).norm());
  }
  return best;
}

TEST(Path, StraightPolylineGeometry) {
  auto path = Path::Create(Polyline({{0, 0}, {2, 0}, {4, 0}}, 0.6));
  EXPECT_DOUBLE_EQ(path->Length(), 4.0);
  EXPECT_EQ(path->num_segments(), 2);
  EXPECT_EQ(path->goal(), Eigen::Vector2d(4, 0));
  EXPECT_DOUBLE_EQ(path->goal_radius_m(), 0.3);  // default: half the width
  EXPECT_TRUE(std::isinf(path->curvature().min_radius_m));
  EXPECT_EQ(path->curvature().left_turn_deg, 0.0);

  const PathProjection p = path->Project({3, 0.2});
  EXPECT_EQ(p.segment, 1);
  EXPECT_DOUBLE_EQ(p.s_m, 3.0);
  EXPECT_DOUBLE_EQ(p.lateral_m, 0.2);  // left of travel is positive
  EXPECT_DOUBLE_EQ(p.distance_m, 0.2);
  EXPECT_EQ(p.beyond_end_m, 0.0);
  EXPECT_DOUBLE_EQ(path->Project({1, -0.25}).lateral_m, -0.25);

  EXPECT_TRUE(path->Inside({1, 0.3}));  // on the boundary
  EXPECT_FALSE(path->Inside({1, 0.3001}));
  EXPECT_TRUE(path->Inside({0, 0.29}));       // on the start cap
  EXPECT_FALSE(path->Inside({-0.001, 0}));    // beyond the start cap
  EXPECT_TRUE(path->Inside({-0.5e-9, 0.1}));  // on the cap line, give or take rounding
  EXPECT_FALSE(path->Inside({-2e-9, 0.1}));
  EXPECT_FALSE(path->Inside({4.001, 0.1}));  // beyond the end cap
  const PathProjection behind = path->Project({-0.1, 0.05});
  EXPECT_NEAR(behind.beyond_end_m, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(behind.lateral_m, 0.05);
  EXPECT_EQ(behind.s_m, 0.0);
  const PathProjection past = path->Project({4.2, -0.1});
  EXPECT_NEAR(past.beyond_end_m, 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(past.lateral_m, -0.1);
  EXPECT_EQ(past.s_m, 4.0);

  EXPECT_EQ(path->PointAt(2.5), Eigen::Vector2d(2.5, 0));
  EXPECT_EQ(path->PointAt(-1), Eigen::Vector2d(0, 0));
  EXPECT_EQ(path->PointAt(9), Eigen::Vector2d(4, 0));
  EXPECT_EQ(path->HeadingAt(1), 0.0);
}

TEST(Path, CornerTurningAndLateralSign) {
  // A right-angle left turn: 90 degrees of left turning, lateral sign on
  // both legs, the outer corner wedge on the right.
  auto path = Path::Create(Polyline({{0, 0}, {2, 0}, {2, 2}}, 0.5));
  EXPECT_NEAR(path->curvature().left_turn_deg, 90.0, 1e-12);
  EXPECT_EQ(path->curvature().right_turn_deg, 0.0);
  // Circle through (0,0), (2,0), (2,2): radius sqrt(2).
  EXPECT_NEAR(path->curvature().min_radius_m, std::sqrt(2.0), 1e-12);
  EXPECT_GT(path->sample_curvature()[1], 0);
  EXPECT_NEAR(path->HeadingAt(3), std::numbers::pi / 2, 1e-15);
  EXPECT_GT(path->Project({1.9, 0.05}).lateral_m, 0);  // inside the bend: left
  EXPECT_GT(path->Project({1.95, 1}).lateral_m, 0);
  const PathProjection outer = path->Project({2.1, -0.1});  // the corner wedge
  EXPECT_NEAR(outer.distance_m, std::sqrt(0.02), 1e-15);
  EXPECT_LT(outer.lateral_m, 0);
  EXPECT_DOUBLE_EQ(outer.s_m, 2.0);
}

TEST(Path, ProjectionMatchesBruteForceOnRandomPoints) {
  Rng rng(DeriveSeed(7, {1}));
  std::vector<std::shared_ptr<const Path>> paths = {
      ShippedPath("path1.yaml"), ShippedPath("path2.yaml"), ShippedPath("path3.yaml"), ShippedPath("bend_left.yaml"),
      Path::Create(Polyline({{0, 0}, {1, 0}, {1.5, 0.8}, {3, 1}, {3.2, -1}, {4, -1}}, 0.3))};
  for (const auto& path : paths) {
    Eigen::Vector2d lo = path->samples()[0], hi = lo;
    for (const auto& p : path->samples()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (int i = 0; i < 4000; ++i) {
      Eigen::Vector2d q;
      if (i % 4 == 0) {
        // Anywhere near the bounding box, some points beyond the grid.
        q = {rng.Uniform(lo.x() - 2, hi.x() + 2), rng.Uniform(lo.y() - 2, hi.y() + 2)};
      } else {
        // Mostly where the robot is: within a width of the centreline.
        const double s = rng.Uniform(-0.2, path->Length() + 0.2);
        const double a = rng.Uniform(0, 2 * std::numbers::pi);
        q = path->PointAt(s) + rng.Uniform(0, path->width_m()) * Eigen::Vector2d(std::cos(a), std::sin(a));
      }
      const PathProjection fast = path->Project(q);
      const PathProjection slow = path->ProjectBruteForce(q);
      ASSERT_EQ(fast.segment, slow.segment) << path->name() << " at " << q.transpose();
      EXPECT_EQ(fast.distance_m, slow.distance_m);
      EXPECT_EQ(fast.s_m, slow.s_m);
      EXPECT_EQ(fast.lateral_m, slow.lateral_m);
      EXPECT_EQ(fast.beyond_end_m, slow.beyond_end_m);
      // And against a distance computed here, independently.
      EXPECT_NEAR(fast.distance_m, DistanceToPolyline(path->samples(), q), 1e-12);
      EXPECT_NEAR((fast.point - q).norm(), fast.distance_m, 1e-12);
      EXPECT_NEAR((path->PointAt(fast.s_m) - fast.point).norm(), 0.0, 1e-12);
    }
  }
}

TEST(Path, InsideMatchesTheRegionDefinition) {
  auto path = ShippedPath("path2.yaml");
  const auto& c = path->samples();
  const Eigen::Vector2d t0 = (c[1] - c[0]).normalized();
  const Eigen::Vector2d t1 = (c[c.size() - 1] - c[c.size() - 2]).normalized();
  Rng rng(DeriveSeed(7, {2}));
  int inside = 0, outside = 0;
  for (int i = 0; i < 3000; ++i) {
    const double s = rng.Uniform(-0.4, path->Length() + 0.4);
    const Eigen::Vector2d q = path->PointAt(s) + Eigen::Vector2d(rng.Uniform(-0.4, 0.4), rng.Uniform(-0.4, 0.4));
    const double d = DistanceToPolyline(c, q);
    if (std::abs(d - path->half_width_m()) < 1e-9) continue;
    // Beyond a cap: in the half-disc behind the start or past the end (the
    // other parts of this path are far from its ends).
    const bool beyond = ((q - c.front()).dot(t0) < 0 && (q - c.front()).norm() <= path->half_width_m()) ||
                        ((q - c.back()).dot(t1) > 0 && (q - c.back()).norm() <= path->half_width_m());
    const bool expected = d <= path->half_width_m() && !beyond;
    EXPECT_EQ(path->Inside(q), expected) << q.transpose();
    (expected ? inside : outside)++;
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 300);
}

TEST(Path, CatmullRomPassesThroughControlPointsAtTheResolution) {
  PathSpec spec = Arc(2.0, std::numbers::pi / 2, 7);
  spec.resolution_m = 0.05;
  std::vector<int> source;
  const auto s = SampleCatmullRom(spec.points, spec.resolution_m, &source);
  ASSERT_EQ(s.size(), source.size());
  EXPECT_EQ(s.front(), spec.points.front());
  EXPECT_EQ(s.back(), spec.points.back());
  for (const auto& p : spec.points) {
    double best = 1e9;
    for (const auto& q : s) best = std::min(best, (p - q).norm());
    EXPECT_EQ(best, 0.0);  // every control point is a sample, exactly
  }
  double max_step = 0, min_step = 1e9;
  for (size_t i = 1; i < s.size(); ++i) {
    max_step = std::max(max_step, (s[i] - s[i - 1]).norm());
    min_step = std::min(min_step, (s[i] - s[i - 1]).norm());
    EXPECT_LE(source[i - 1], source[i]);
  }
  EXPECT_LE(max_step, 0.05);
  EXPECT_GT(min_step, 0.04);  // close to uniform in arc length
  // Through points 15 degrees apart on a circle, uniform Catmull-Rom stays
  // within 2.2e-4 m of the circle of radius 2 m (computed independently in
  // the interior spans; the end spans are mirror images of them).
  double worst = 0;
  for (const auto& q : s) worst = std::max(worst, std::abs((q - Eigen::Vector2d(0, 2)).norm() - 2.0));
  EXPECT_LT(worst, 2.3e-4);
  auto path = Path::Create(spec);
  EXPECT_NEAR(path->Length(), std::numbers::pi, 1e-3);
  // The ends keep bending like the circle: a quarter turn, all to the left,
  // leaving the start along the circle's tangent.
  const double turned = std::atan2(s.back().y() - s[s.size() - 2].y(), s.back().x() - s[s.size() - 2].x()) -
                        std::atan2(s[1].y() - s[0].y(), s[1].x() - s[0].x());
  EXPECT_NEAR(path->curvature().left_turn_deg, turned * 180 / std::numbers::pi, 1e-9);
  EXPECT_EQ(path->curvature().right_turn_deg, 0.0);
  EXPECT_NEAR(path->HeadingAt(0), 0.5 * 0.05 / 2.0, 2e-3);  // half the first sample's arc
  for (size_t i = 1; i + 1 < s.size(); ++i) EXPECT_NEAR(path->sample_curvature()[i], 0.5, 0.05) << i;
  EXPECT_NEAR(path->curvature().min_radius_m, 2.0, 0.2);
}

TEST(Path, BoundariesLieAtHalfTheWidth) {
  std::vector<std::shared_ptr<const Path>> paths = {
      ShippedPath("path1.yaml"), ShippedPath("path2.yaml"), ShippedPath("path3.yaml"), ShippedPath("bend_left.yaml"),
      Path::Create(Polyline({{0, 0}, {1, 0}, {1.5, 0.8}, {3, 1}, {3.2, -1}, {4, -1}}, 0.3))};
  for (const auto& path : paths) {
    const double r = path->half_width_m();
    for (const auto* side : {&path->left_boundary(), &path->right_boundary()}) {
      const bool left = side == &path->left_boundary();
      ASSERT_GE(side->size(), path->samples().size());
      for (const auto& b : *side) {
        const PathProjection p = path->ProjectBruteForce(b);
        // Exact, or a mitre point on the outer side of a bend of at most 5
        // degrees: outside by up to r (1 / cos(2.5 deg) - 1).
        EXPECT_GE(p.distance_m, r - 1e-9) << path->name() << " " << b.transpose();
        EXPECT_LE(p.distance_m, r / std::cos(2.5 * std::numbers::pi / 180) + 1e-12)
            << path->name() << " " << b.transpose();
        EXPECT_NEAR(p.beyond_end_m, 0.0, 1e-12);
        EXPECT_EQ(p.lateral_m > 0, left);
        const Eigen::Vector2d just_inside = b + (path->Project(b).point - b) * 2e-3;
        EXPECT_TRUE(path->Inside(just_inside)) << path->name() << " " << just_inside.transpose();
      }
    }
    EXPECT_EQ(path->RegionOutline().size(), path->left_boundary().size() + path->right_boundary().size());
  }
  // A sharp polyline corner gets an arc on its outer side, none on the inner.
  auto corner = Path::Create(Polyline({{0, 0}, {2, 0}, {2, 2}}, 0.5));
  EXPECT_EQ(corner->left_boundary().size(), 3u);
  EXPECT_EQ(corner->right_boundary().size(), 2u + 19u);  // 90 degrees in 5-degree steps
  EXPECT_NEAR((corner->left_boundary()[1] - Eigen::Vector2d(1.75, 0.25)).norm(), 0.0, 1e-15);
}

TEST(Path, ConcurrentProjectionGivesTheSameResults) {
  auto path = ShippedPath("path1.yaml");
  std::vector<Eigen::Vector2d> q;
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) q.emplace_back(rng.Uniform(-0.5, 3), rng.Uniform(-0.5, 3));
  std::vector<std::vector<double>> out(4, std::vector<double>(q.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (size_t i = 0; i < q.size(); ++i) out[t][i] = path->Project(q[i]).s_m;
    });
  for (auto& th : threads) th.join();
  for (int t = 1; t < 4; ++t) EXPECT_EQ(out[t], out[0]);
}

TEST(Path, TryCreateNamesTheProblem) {
  PathSpecProblem problem;
  PathSpec spec = Polyline({{0, 0}, {1, 0}});
  spec.width_m = -1;
  EXPECT_EQ(Path::TryCreate(spec, &problem), nullptr);
  EXPECT_EQ(problem.field, "width_m");
  spec = Polyline({{0, 0}, {1, 0}, {2, 0}, {1, 0}});
  EXPECT_EQ(Path::TryCreate(spec, &problem), nullptr);
  EXPECT_EQ(problem.field, "centreline");
  EXPECT_EQ(problem.point, 3);
  EXPECT_EQ(problem.other_point, 1);
  try {
    Path::Create(spec, "my path");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("my path: centreline.points[3]: repeats point 1", 0), 0u) << e.what();
  }
}

TEST(Path, RegionChecksAcceptTightButValidCurvesAndRejectFolds) {
  // A U-turn: a leg, a semicircle of radius 0.3 m (points every 10 degrees,
  // so the circle through any three is exactly it), a leg back 0.6 m away.
  std::vector<Eigen::Vector2d> pts = {{-1, 0}};
  for (int deg = -90; deg <= 90; deg += 10)
    pts.emplace_back(0.3 * std::cos(deg * std::numbers::pi / 180), 0.3 + 0.3 * std::sin(deg * std::numbers::pi / 180));
  pts.emplace_back(-1, 0.6);
  PathSpecProblem problem;
  // Width 0.58 m: tight but valid (radius above 0.29 m, legs 0.6 m apart).
  auto u = Path::TryCreate(Polyline(pts, 0.58), &problem);
  ASSERT_NE(u, nullptr) << problem.message;
  EXPECT_NEAR(u->curvature().min_radius_m, 0.3, 1e-9);
  EXPECT_NEAR(u->curvature().left_turn_deg, 180, 1e-9);
  // Width 0.62 m folds: the radius is below 0.31 m.
  EXPECT_EQ(Path::TryCreate(Polyline(pts, 0.62), &problem), nullptr);
  EXPECT_NE(problem.message.find("the region folds: radius of curvature 0.300 m"), std::string::npos)
      << problem.message;
  // Legs converging to 0.5 m apart overlap with a width of 0.58 m.
  pts.back() = {-1, 0.5};
  EXPECT_EQ(Path::TryCreate(Polyline(pts, 0.58), &problem), nullptr);
  EXPECT_NE(problem.message.find("overlaps itself"), std::string::npos) << problem.message;
  EXPECT_EQ(problem.point, static_cast<int>(pts.size()) - 1);
  EXPECT_EQ(problem.other_point, 0);
  // A spiral-like return: legs 0.45 m apart with a width of 0.5 m overlap.
  PathSpec back = Polyline({{0, 0}, {3, 0}, {3, 1.5}, {0.5, 1.5}, {0.5, 0.45}}, 0.5);
  EXPECT_EQ(Path::TryCreate(back, &problem), nullptr);
  EXPECT_NE(problem.message.find("overlaps itself"), std::string::npos) << problem.message;
  EXPECT_EQ(problem.point, 4);
  EXPECT_EQ(problem.other_point, 0);
  back.points.back() = {0.5, 0.55};  // 0.55 m apart: fine
  EXPECT_NE(Path::TryCreate(back, &problem), nullptr) << problem.message;
  // Two segments crossing with no vertex near the crossing.
  PathSpec cross = Polyline({{0, 0}, {4, 4}, {4, 0}, {0, 4}}, 0.3);
  EXPECT_EQ(Path::TryCreate(cross, &problem), nullptr);
  EXPECT_NE(problem.message.find("overlaps itself"), std::string::npos) << problem.message;
}

}  // namespace
}  // namespace hrlq
