#include "task/turn_demand.h"

#include <gtest/gtest.h>
#include <numbers>

#include <cmath>
#include <string>

#include "path_specs.h"
#include "task/path_io.h"
#include "task/taut_curve.h"

namespace hrlq {
namespace {

using testing::Polyline;

using testing::ShippedPath;

// Coarser than the default, so that the shipped paths take a second.
TurnDemandOptions Coarse() {
  TurnDemandOptions o;
  o.cell_m = 0.05;
  o.heading_cells = 180;
  o.tolerance_per_m = 0.02;
  return o;
}

TEST(TurnDemand, StraightPathNeedsNoTurn) {
  auto path = Path::Create(Polyline({{0, 0}, {4, 0}}, 0.55));
  const TurnDemand d = ComputeTurnDemand(*path);
  EXPECT_EQ(d.curvature_per_m, 0);
  EXPECT_EQ(d.left_curvature_per_m, 0);
  EXPECT_EQ(d.right_curvature_per_m, 0);
  EXPECT_TRUE(GoalReachableWithCurvature(*path, 0, 0));
}

// Starting on the centreline of a straight region of half-width w, heading
// a to the left of it: turning right at curvature k, the robot drifts
// (1 - cos a) / k to the left before it heads along the region again, so
// the least bound is (1 - cos a) / w, and no left turn is needed.
TEST(TurnDemand, SlantedStartMatchesTheCircleThatGrazesTheBoundary) {
  PathSpec spec = Polyline({{0, 0}, {5, 0}}, 0.55);
  const double a = 30 * std::numbers::pi / 180;
  spec.start.yaw_rad = a;
  auto path = Path::Create(spec);
  const double exact = (1 - std::cos(a)) / 0.275;  // 0.487 1/m
  const TurnDemand d = ComputeTurnDemand(*path);
  // An upper bound up to the raster (1 cm cells tested at their centres
  // widen the region by at most 0.7 cm) and the tolerance.
  const double raster_low = (1 - std::cos(a)) / (0.275 + 0.0071);
  EXPECT_GE(d.curvature_per_m, raster_low - 0.01);
  EXPECT_LE(d.curvature_per_m, exact + 0.03);
  EXPECT_GE(d.right_curvature_per_m, raster_low - 0.01);
  EXPECT_LE(d.right_curvature_per_m, exact + 0.03);
  EXPECT_EQ(d.left_curvature_per_m, 0);
  EXPECT_TRUE(GoalReachableWithCurvature(*path, 0, exact + 0.03));
  EXPECT_FALSE(GoalReachableWithCurvature(*path, 4, 0.8 * exact));
}

TEST(TurnDemand, UnreachableWithinTheBoundIsInfinite) {
  // Heading straight at the boundary (90 degrees): at most 2 1/m the robot
  // drifts 0.5 m sideways, more than the 0.275 m it has.
  PathSpec spec = Polyline({{0, 0}, {5, 0}}, 0.55);
  spec.start.yaw_rad = std::numbers::pi / 2;
  auto path = Path::Create(spec);
  TurnDemandOptions o;
  o.max_curvature_per_m = 2;
  const TurnDemand d = ComputeTurnDemand(*path, o);
  EXPECT_TRUE(std::isinf(d.curvature_per_m));
  EXPECT_TRUE(std::isinf(d.right_curvature_per_m));
  EXPECT_TRUE(std::isinf(d.left_curvature_per_m));
  o.max_curvature_per_m = 4;  // drifts 0.25 m: reachable
  EXPECT_TRUE(std::isfinite(ComputeTurnDemand(*path, o).curvature_per_m));
}

TEST(TurnDemand, MirroredPathSwapsLeftAndRight) {
  PathSpec spec = ShippedPath("path2.yaml")->spec();
  PathSpec mirror = spec;
  for (auto& p : mirror.points) p.y() = -p.y();
  mirror.start.xy.y() = -mirror.start.xy.y();
  mirror.start.yaw_rad = -mirror.start.yaw_rad;
  const TurnDemand d = ComputeTurnDemand(*Path::Create(spec), Coarse());
  const TurnDemand m = ComputeTurnDemand(*Path::Create(mirror), Coarse());
  EXPECT_GT(d.right_curvature_per_m, 0.1);
  EXPECT_NEAR(m.left_curvature_per_m, d.right_curvature_per_m, 0.03);
  EXPECT_NEAR(m.right_curvature_per_m, d.left_curvature_per_m, 0.03);
  EXPECT_NEAR(m.curvature_per_m, d.curvature_per_m, 0.03);
}

// The shipped probe path1_mirror.yaml is the first path 1 (path1_v1.yaml)
// mirrored (y -> -y), so that a run on it measures the robot's left-right
// symmetry and nothing else.
TEST(TurnDemand, ShippedPath1MirrorIsPath1Mirrored) {
  const PathSpec a = ShippedPath("path1_v1.yaml")->spec();
  const PathSpec b = ShippedPath("path1_mirror.yaml")->spec();
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(b.points[i].x(), a.points[i].x()) << i;
    EXPECT_EQ(b.points[i].y(), -a.points[i].y()) << i;
  }
  EXPECT_EQ(b.start.xy.y(), -a.start.xy.y());
  EXPECT_EQ(b.start.yaw_rad, -a.start.yaw_rad);
  EXPECT_EQ(b.width_m, a.width_m);
  EXPECT_EQ(b.time_limit_s, a.time_limit_s);
  EXPECT_EQ(b.goal_radius_m, a.goal_radius_m);
}

// On every shipped path: a side needs no turn exactly when the tautest
// curve does not turn that way; bounding both sides by one number needs at
// least what either side needs alone; the number found reaches the goal.
TEST(TurnDemand, ShippedPathsAgreeWithTheTautestCurve) {
  for (const char* name : {"path1.yaml", "path1_lr.yaml", "path2.yaml", "path3.yaml", "bend_left.yaml"}) {
    SCOPED_TRACE(name);
    auto path = ShippedPath(name);
    const TautCurve taut = ComputeTautCurve(*path);
    const TurnDemand d = ComputeTurnDemand(*path, Coarse());
    ASSERT_TRUE(std::isfinite(d.curvature_per_m));
    EXPECT_EQ(d.right_curvature_per_m == 0, taut.right_turn_deg < 1) << taut.right_turn_deg;
    EXPECT_EQ(d.left_curvature_per_m == 0, taut.left_turn_deg < 1) << taut.left_turn_deg;
    EXPECT_GE(d.curvature_per_m, std::max(d.left_curvature_per_m, d.right_curvature_per_m) - 0.02);
    EXPECT_TRUE(GoalReachableWithCurvature(*path, d.curvature_per_m, d.curvature_per_m, Coarse()));
    // Under a radius of 1 m on each shipped path (the gaits measured turn
    // at up to 0.6-0.8 1/m), and a bend needs some turning.
    EXPECT_GT(d.curvature_per_m, 0.1);
    EXPECT_LT(d.curvature_per_m, 1.0);
  }
}

// Steady commands as primitives: straight on a straight path takes the
// distance to the goal disc over the fastest straight command's speed; a
// left-only repertoire cannot stay in the region; left and right zig-zags,
// slower than straight.
TEST(TurnDemand, FastestRouteOverSteadyCommands) {
  auto path = Path::Create(Polyline({{0, 0}, {4, 0}}, 0.55));
  const double straight = FastestRoute(*path, {{0, 0.25}, {0, 0.5}, {0.005, 0.1}});
  // 3.725 m at 0.5 m/s; the goal is seen at points 2.5 cm apart.
  EXPECT_NEAR(straight, 3.725 / 0.5, 0.03 / 0.5 + 1e-9);
  EXPECT_TRUE(std::isinf(FastestRoute(*path, {{0.3, 0.5}, {0.6, 0.5}})));
  const double zigzag = FastestRoute(*path, {{0.3, 0.5}, {-0.3, 0.5}});
  EXPECT_TRUE(std::isfinite(zigzag));
  EXPECT_GE(zigzag, straight);
  EXPECT_TRUE(std::isinf(FastestRoute(*path, {})));
  // A start 30 degrees off: a fast straight command alone leaves the region;
  // with a slow right turn it arrives, later than going straight would.
  PathSpec spec = Polyline({{0, 0}, {5, 0}}, 0.55);
  spec.start.yaw_rad = 30 * std::numbers::pi / 180;
  auto slanted = Path::Create(spec);
  EXPECT_TRUE(std::isinf(FastestRoute(*slanted, {{0, 1.0}})));
  const double t = FastestRoute(*slanted, {{0, 1.0}, {-1.0, 0.1}});
  EXPECT_TRUE(std::isfinite(t));
  EXPECT_GT(t, 4.725 / 1.0 + 1.0);  // at least 0.1 m of the slow turn (0.52 rad at 1 1/m: 0.52 m)
}

TEST(TurnDemand, Deterministic) {
  auto path = ShippedPath("path1_lr.yaml");
  const TurnDemand a = ComputeTurnDemand(*path, Coarse()), b = ComputeTurnDemand(*path, Coarse());
  EXPECT_EQ(a.curvature_per_m, b.curvature_per_m);
  EXPECT_EQ(a.left_curvature_per_m, b.left_curvature_per_m);
  EXPECT_EQ(a.right_curvature_per_m, b.right_curvature_per_m);
}

}  // namespace
}  // namespace hrlq
