#include "task/taut_curve.h"

#include <gtest/gtest.h>
#include <numbers>

#include <chrono>
#include <cmath>

#include "path_specs.h"
#include "task/path_io.h"

namespace hrlq {
namespace {

using testing::Polyline;

using testing::ShippedPath;

TEST(TautCurve, StraightPathIsTheStraightLineToTheGoalDisc) {
  auto path = Path::Create(Polyline({{0, 0}, {4, 0}}, 0.5));
  const TautCurve t = ComputeTautCurve(*path);
  EXPECT_NEAR(t.length_m, 4.0 - 0.25, 1e-9);  // the goal disc's radius is half the width
  EXPECT_NEAR(t.left_turn_deg, 0, 1e-6);
  EXPECT_NEAR(t.right_turn_deg, 0, 1e-6);
  EXPECT_EQ(t.points.front(), Eigen::Vector2d(0, 0));
}

// A right-angle corner: the string runs from the start to the region's inner
// corner (the mitre point (1.8, 0.2)), then straight to the goal disc.
TEST(TautCurve, CornerPullsTheStringToTheInnerMitrePoint) {
  PathSpec spec = Polyline({{0, 0}, {2, 0}, {2, 2}}, 0.4);
  spec.goal_radius_m = 0.2;
  auto path = Path::Create(spec);
  const TautCurve t = ComputeTautCurve(*path);
  const Eigen::Vector2d corner(1.8, 0.2);
  const double to_disc = (Eigen::Vector2d(2, 2) - corner).norm() - 0.2;
  const double exact = corner.norm() + to_disc;
  EXPECT_NEAR(t.length_m, exact, 1e-9);
  ASSERT_EQ(t.points.size(), 3u);
  EXPECT_NEAR((t.points[1] - corner).norm(), 0, 1e-12);
  const double exact_left = std::atan2(1.8, 0.2) * 180 / std::numbers::pi;
  EXPECT_NEAR(t.left_turn_deg, exact_left, 1e-9);
  EXPECT_NEAR(t.right_turn_deg, 0, 1e-9);
  EXPECT_NEAR(t.final_heading_deg, exact_left, 1e-9);
}

// A half circle of radius R (a Catmull-Rom curve through points on it): the
// string leaves the start on the tangent to the inner boundary (radius
// r = R - h), follows it, and leaves it on the tangent towards the goal:
// length 2 sqrt(R^2 - r^2) + r (pi - 2 acos(r / R)) - goal radius, turning
// left by pi - acos(r / R) in all.
TEST(TautCurve, HalfCircleFollowsTheInnerBoundary) {
  PathSpec spec;
  spec.kind = CentrelineKind::kCatmullRom;
  spec.width_m = 0.5;
  const double R = 1.5, r = R - 0.25;
  for (int i = 0; i <= 12; ++i) {
    const double a = std::numbers::pi * i / 12;
    spec.points.emplace_back(R * std::sin(a), R * (1 - std::cos(a)));
  }
  const TautCurve t = ComputeTautCurve(*Path::Create(spec));
  const double alpha = std::acos(r / R);
  const double exact = 2 * std::sqrt(R * R - r * r) + r * (std::numbers::pi - 2 * alpha) - 0.25;
  // The sampled centreline is a polygon inscribed in the circle (2 cm
  // chords), so its inner boundary lies a few hundredths of a millimetre
  // inside r.
  EXPECT_NEAR(t.length_m, exact, 1e-3);
  EXPECT_NEAR(t.left_turn_deg, (std::numbers::pi - alpha) * 180 / std::numbers::pi, 0.2);
  EXPECT_NEAR(t.right_turn_deg, 0, 1e-6);
  EXPECT_NEAR(t.final_heading_deg, (std::numbers::pi - alpha) * 180 / std::numbers::pi, 0.2);
}

// The start heading counts: a robot facing -y at the start of a path along +x
// must turn 90 degrees left before it can follow it.
TEST(TautCurve, TurningCountsFromTheStartHeading) {
  PathSpec spec = Polyline({{0, 0}, {4, 0}}, 0.5);
  spec.start.yaw_rad = -std::numbers::pi / 2;
  const TautCurve t = ComputeTautCurve(*Path::Create(spec));
  EXPECT_NEAR(t.left_turn_deg, 90, 1e-6);
  EXPECT_NEAR(t.right_turn_deg, 0, 1e-6);
}

// A wide region absorbs a bend that a narrow one does not: the same S-shaped
// centreline, 0.3 m and 1.2 m wide.
TEST(TautCurve, AWideRegionAbsorbsTheBendsOfItsCentreline) {
  const std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0}, {2, 0.5}, {3, 0.5}, {4, 0}, {5, 0}};
  const TautCurve narrow = ComputeTautCurve(*Path::Create(Polyline(pts, 0.3)));
  const TautCurve wide = ComputeTautCurve(*Path::Create(Polyline(pts, 1.2)));
  // 0.3 m wide, the string must climb to the raised middle and come back
  // down, turning both ways.
  EXPECT_GT(narrow.left_turn_deg, 5);
  EXPECT_GT(narrow.right_turn_deg, 15);
  // 1.2 m wide, the straight line from the start to the goal disc fits.
  EXPECT_NEAR(wide.left_turn_deg, 0, 1e-3);
  EXPECT_NEAR(wide.right_turn_deg, 0, 1e-3);
  EXPECT_NEAR(wide.length_m, 5.0 - 0.6, 1e-6);
  EXPECT_LT(wide.length_m, narrow.length_m);
}

// On every shipped path: the curve stays in the region (or the goal disc),
// ends on the goal disc, is no longer than the centreline ahead of the start
// and no shorter than the straight line to the disc, and turns no more than
// the centreline; path 1's right bend is absorbed, paths 2 and 3 need right
// turns (paths/README.md).
TEST(TautCurve, ShippedPaths) {
  for (const char* name :
       {"path1.yaml", "path2.yaml", "path3.yaml", "path1_lr.yaml", "bend_left.yaml", "s_right_left.yaml"}) {
    SCOPED_TRACE(name);
    auto path = ShippedPath(name);
    const auto t0 = std::chrono::steady_clock::now();
    const TautCurve t = ComputeTautCurve(*path);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    RecordProperty(std::string(name) + "_ms", std::to_string(ms));
    RecordProperty(std::string(name) + "_portals", std::to_string(t.portals));
    for (const auto& p : t.points) {
      const bool in_goal = (p - path->goal()).norm() <= path->goal_radius_m() + 1e-9;
      const auto proj = path->Project(p);
      EXPECT_TRUE(in_goal || proj.distance_m <= path->half_width_m() + 1e-9) << p.transpose();
    }
    EXPECT_NEAR((t.points.back() - path->goal()).norm(), path->goal_radius_m(), 1e-9);
    const double ahead = path->Length() - path->Project(path->start().xy).s_m;
    EXPECT_LT(t.length_m, ahead);
    EXPECT_GE(t.length_m, (path->goal() - path->start().xy).norm() - path->goal_radius_m() - 1e-9);
    EXPECT_LE(t.left_turn_deg, path->curvature().left_turn_deg + 1);
    EXPECT_LE(t.right_turn_deg, path->curvature().right_turn_deg + 1);
  }
  // The first path 1 could be done turning one way; path 1 cannot (the
  // paper's task "requires the robot to steer left and right").
  EXPECT_LT(ComputeTautCurve(*ShippedPath("path1_v1.yaml")).right_turn_deg, 5);
  EXPECT_GE(ComputeTautCurve(*ShippedPath("path1.yaml")).right_turn_deg, 20);
  EXPECT_GE(ComputeTautCurve(*ShippedPath("path1.yaml")).left_turn_deg, 20);
  EXPECT_GT(ComputeTautCurve(*ShippedPath("path1_lr.yaml")).right_turn_deg, 25);
  EXPECT_GT(ComputeTautCurve(*ShippedPath("path2.yaml")).right_turn_deg, 25);
  EXPECT_GT(ComputeTautCurve(*ShippedPath("path3.yaml")).right_turn_deg, 25);
}

TEST(TautCurve, Deterministic) {
  auto path = ShippedPath("path2.yaml");
  const TautCurve a = ComputeTautCurve(*path);
  const TautCurve b = ComputeTautCurve(*path);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
  EXPECT_EQ(a.length_m, b.length_m);
}

}  // namespace
}  // namespace hrlq
