#include "task/path_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"

namespace hrlq {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// A valid file, line by line, that the cases below break one way each.
//  1 name
//  2 width_m
//  3 centreline:
//  4   control_points:
//  5     - [0, 0]
//  6     - [1, 0]
//  7     - [2, 0.2]
//  8     - [3, 0.6]
//  9   resolution_m
// 10 start
// 11 goal_radius_m
// 12 time_limit_s
std::string Valid() {
  return "name: test path\n"
         "width_m: 0.5\n"
         "centreline:\n"
         "  control_points:\n"
         "    - [0, 0]\n"
         "    - [1, 0]\n"
         "    - [2, 0.2]\n"
         "    - [3, 0.6]\n"
         "  resolution_m: 0.02\n"
         "start: {x: 0, y: 0, yaw_deg: 0}\n"
         "goal_radius_m: 0.3\n"
         "time_limit_s: 15\n";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Parses `text` as "bad.yaml" and returns the error; fails the test if none.
InputError ErrorOf(const std::string& text) {
  try {
    ParsePathYaml(text, "bad.yaml");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line: " << e.what();
    EXPECT_EQ(e.source(), "bad.yaml");
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, "", "");
}

// The error names the file, the line, the field, and says what is wrong.
void ExpectError(const std::string& text, int line, const std::string& field, const std::string& problem) {
  const InputError e = ErrorOf(text);
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.field(), field) << e.what();
  EXPECT_THAT(e.problem(), HasSubstr(problem)) << e.what();
  const std::string prefix = "bad.yaml" + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                             (field.empty() ? std::string() : field + ": ");
  EXPECT_THAT(std::string(e.what()), StartsWith(prefix));
}

TEST(PathIo, ReadsAValidFile) {
  auto p = ParsePathYaml(Valid(), "dir/ok.yaml");
  EXPECT_EQ(p->name(), "test path");
  EXPECT_EQ(p->width_m(), 0.5);
  EXPECT_EQ(p->spec().kind, CentrelineKind::kCatmullRom);
  EXPECT_EQ(p->spec().points.size(), 4u);
  EXPECT_EQ(p->goal_radius_m(), 0.3);
  EXPECT_EQ(p->time_limit_s(), 15);
  EXPECT_EQ(p->goal(), Eigen::Vector2d(3, 0.6));
}

TEST(PathIo, DefaultsAndUnits) {
  auto p = ParsePathYaml(
      "width_m: 0.6\n"
      "centreline: {points: [[0, 0], [2, 0], [3, 1]]}\n"
      "start: {x: 0.1, y: -0.05, yaw_deg: 90}\n",
      "dir/my_path.yaml");
  EXPECT_EQ(p->name(), "my_path");  // the file's stem
  EXPECT_EQ(p->spec().kind, CentrelineKind::kPolyline);
  EXPECT_EQ(p->samples().size(), 3u);  // a polyline is used as given
  EXPECT_EQ(p->goal_radius_m(), 0.3);  // half the width
  EXPECT_EQ(p->time_limit_s(), 20);
  EXPECT_EQ(p->spec().resolution_m, 0.02);
  EXPECT_NEAR(p->start().yaw_rad, M_PI / 2, 1e-15);  // degrees in the file, radians in the API
  EXPECT_EQ(p->start().xy, Eigen::Vector2d(0.1, -0.05));
}

TEST(PathIo, LoadsTheShippedPaths) {
  // Paths 1-3 (the paper: the task "requires the
  // robot to steer left and right at different angles"); bend_left and
  // s_right_left are the first design, kept for the results trained on them.
  for (const char* name : {"path1", "path1_v1", "path2", "path3", "bend_left", "s_right_left"}) {
    auto p = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/" + name + ".yaml");
    EXPECT_EQ(p->name(), name);
    EXPECT_GE(p->Length(), 3.0);
    EXPECT_LE(p->Length(), 5.6);
    // The region begins behind the start, so that settling cannot end an episode.
    EXPECT_GE(p->Project(p->start().xy).s_m, 0.2);
    EXPECT_GE(p->width_m(), 0.5);
    EXPECT_LE(p->width_m(), 0.6);
    EXPECT_GE(p->curvature().min_radius_m, 0.65);  // a Minitaur turns slowly
    EXPECT_EQ(p->start().xy, Eigen::Vector2d(0, 0));
    EXPECT_EQ(p->start().yaw_rad, 0.0);
    EXPECT_NEAR(p->HeadingAt(0), 0.0, 1e-12);  // the path leaves the start heading +x
  }
  auto load = [](const char* name) { return LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/" + name + ".yaml"); };
  auto p1 = load("path1"), p2 = load("path2"), p3 = load("path3");
  // Each at least 4 m of centreline ahead of the start, with a left and a
  // right turn of 45 degrees or more.
  for (const auto& p : {p1, p2, p3}) {
    EXPECT_GE(p->Length() - p->Project(p->start().xy).s_m, 4.0) << p->name();
    EXPECT_GE(p->curvature().left_turn_deg, 45) << p->name();
    EXPECT_GE(p->curvature().right_turn_deg, 45) << p->name();
  }
  // Path 1 mostly left and turning left first; path 2 right first (so not a
  // piece of path 1) with other angles than path 1's mirror (78 right, 68 left).
  EXPECT_GT(p1->curvature().left_turn_deg, p1->curvature().right_turn_deg + 5);
  auto first_turn_sign = [](const Path& p) {
    for (double k : p.sample_curvature())
      if (std::abs(k) > 0.3) return k > 0 ? 1 : -1;
    return 0;
  };
  EXPECT_EQ(first_turn_sign(*p1), 1);
  EXPECT_EQ(first_turn_sign(*p2), -1);
  // Path 2 is not path 1 mirrored: its two turns differ from path 1's
  // mirrored ones by more than 20 degrees together.
  EXPECT_GT(std::abs(p2->curvature().right_turn_deg - p1->curvature().left_turn_deg) +
                std::abs(p2->curvature().left_turn_deg - p1->curvature().right_turn_deg),
            20);
  EXPECT_EQ(first_turn_sign(*p3), 1);
  EXPECT_GT(p3->curvature().right_turn_deg, p3->curvature().left_turn_deg + 30);
}

TEST(PathIo, UnknownFields) {
  ExpectError(Replace(Valid(), "centreline:", "centerline:"), 3, "centerline",
              "unknown field (did you mean 'centreline'?)");
  ExpectError(Replace(Valid(), "yaw_deg: 0", "yaw_deg: 0, z: 1"), 10, "start.z", "unknown field");
  ExpectError(Replace(Valid(), "  resolution_m", "  smoothing: 1\n  resolution_m"), 9, "centreline.smoothing",
              "unknown field");
  ExpectError(Valid() + "width_m: 0.6\n", 13, "width_m", "repeated field (first on line 2)");
}

TEST(PathIo, MissingFields) {
  ExpectError(Replace(Valid(), "width_m: 0.5\n", ""), 1, "width_m", "missing required field");
  ExpectError(Replace(Valid(), "start: {x: 0, y: 0, yaw_deg: 0}\n", ""), 1, "start", "missing required field");
  ExpectError(Replace(Valid(), ", yaw_deg: 0", ""), 10, "start.yaw_deg", "missing required field");
  ExpectError("width_m: 0.5\ncentreline: {resolution_m: 0.02}\nstart: {x: 0, y: 0, yaw_deg: 0}\n", 2, "centreline",
              "points (a polyline) or control_points");
  ExpectError("width_m: 0.5\ncentreline:\nstart: {x: 0, y: 0, yaw_deg: 0}\n", 2, "centreline",
              "expected a mapping of fields, got no value");
  ExpectError(
      "width_m: 0.5\ncentreline: {points: [[0, 0], [1, 0]], control_points: [[0, 0], [1, 0]]}\n"
      "start: {x: 0, y: 0, yaw_deg: 0}\n",
      2, "centreline", "not both");
}

TEST(PathIo, WrongTypes) {
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: \"0.5\""), 2, "width_m",
              "expected a number, got the string \"0.5\"");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: !!str 0.5"), 2, "width_m",
              "expected a number, got the string \"0.5\"");
  EXPECT_EQ(ParsePathYaml(Replace(Valid(), "width_m: 0.5", "width_m: !!float 0.5"), "ok.yaml")->width_m(), 0.5);
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: [0.5]"), 2, "width_m", "expected a number, got a list");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: wide"), 2, "width_m", "expected a number, got 'wide'");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: true"), 2, "width_m", "expected a number, got 'true'");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m:"), 2, "width_m", "expected a number, got no value");
  ExpectError(Replace(Valid(), "- [2, 0.2]", "- 2"), 7, "centreline.control_points[2]", "expected a point [x, y]");
  ExpectError(Replace(Valid(), "- [2, 0.2]", "- [2, 0.2, 0]"), 7, "centreline.control_points[2]", "of 3 items");
  ExpectError(Replace(Valid(), "- [2, 0.2]", "- [2, a]"), 7, "centreline.control_points[2][1]", "expected a number");
  ExpectError(Replace(Valid(), "name: test path", "name: [a, b]"), 1, "name", "expected text");
  ExpectError(Replace(Valid(), "start: {x: 0, y: 0, yaw_deg: 0}", "start: [0, 0, 0]"), 10, "start",
              "expected a mapping of fields, got a list");
  ExpectError(Replace(Valid(), "  control_points:\n", "  control_points: 3\n"), 4, "centreline.control_points",
              "expected a list of [x, y] points");
}

TEST(PathIo, NonFiniteNumbers) {
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: .nan"), 2, "width_m", "must be a finite number, got '.nan'");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: .inf"), 2, "width_m", "must be a finite number");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: -.Inf"), 2, "width_m", "must be a finite number");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: nan"), 2, "width_m", "must be a finite number");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: infinity"), 2, "width_m", "must be a finite number");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: 1e999"), 2, "width_m", "out of the range");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: \"inf\""), 2, "width_m", "expected a number, got the string");
  ExpectError(Replace(Valid(), "- [2, 0.2]", "- [.nan, 0.2]"), 7, "centreline.control_points[2][0]",
              "must be a finite number");
  ExpectError(Replace(Valid(), "x: 0, y: 0", "x: 0, y: -.inf"), 10, "start.y", "must be a finite number");
  ExpectError(Replace(Valid(), "time_limit_s: 15", "time_limit_s: .NaN"), 12, "time_limit_s",
              "must be a finite number");
}

TEST(PathIo, ValueRanges) {
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: 0"), 2, "width_m", "must be in (0, 1000] m");
  ExpectError(Replace(Valid(), "width_m: 0.5", "width_m: -0.5"), 2, "width_m", "must be in (0, 1000] m");
  ExpectError(Replace(Valid(), "resolution_m: 0.02", "resolution_m: 0.2"), 9, "centreline.resolution_m",
              "must be in [0.0001, width_m / 4");
  ExpectError(Replace(Valid(), "time_limit_s: 15", "time_limit_s: 0"), 12, "time_limit_s",
              "must be in (0, 3600] s, got 0");
  ExpectError(Replace(Valid(), "time_limit_s: 15", "time_limit_s: 1e300"), 12, "time_limit_s",
              "must be in (0, 3600] s, got 1e+300");
  ExpectError(Replace(Valid(), "goal_radius_m: 0.3", "goal_radius_m: -1"), 11, "goal_radius_m",
              "must be a finite number > 0");
  ExpectError(Replace(Valid(), "goal_radius_m: 0.3", "goal_radius_m: 5"), 11, "goal_radius_m",
              "within the goal radius");
  ExpectError(Replace(Valid(), "yaw_deg: 0", "yaw_deg: 400"), 10, "start.yaw_deg", "must be in [-360, 360] degrees");
  ExpectError(
      "width_m: 0.5\ncentreline: {points: [[0, 0], [1, 0]], resolution_m: 0.01}\n"
      "start: {x: 0, y: 0, yaw_deg: 0}\n",
      2, "centreline.resolution_m", "applies only to control_points");
}

TEST(PathIo, TooFewPoints) {
  ExpectError(Replace(Valid(), "    - [1, 0]\n    - [2, 0.2]\n    - [3, 0.6]\n", ""), 4, "centreline.control_points",
              "needs at least 2 points, got 1");
  ExpectError("width_m: 0.5\ncentreline: {points: []}\nstart: {x: 0, y: 0, yaw_deg: 0}\n", 2, "centreline.points",
              "needs at least 2 points, got 0");
}

TEST(PathIo, RepeatedPoints) {
  // Consecutive.
  ExpectError(Replace(Valid(), "    - [2, 0.2]\n", "    - [1, 0]\n    - [2, 0.2]\n"), 7, "centreline.control_points[2]",
              "repeats point 1 at (1.000, 0.000) (point 1 is on line 6)");
  // Any two: the curve returns to an earlier point.
  ExpectError(Replace(Valid(), "    - [3, 0.6]\n", "    - [3, 0.6]\n    - [1, 0]\n"), 9, "centreline.control_points[4]",
              "repeats point 1");
  // Practically equal.
  ExpectError(Replace(Valid(), "    - [2, 0.2]\n", "    - [1.0000001, 0]\n    - [2, 0.2]\n"), 7,
              "centreline.control_points[2]", "consecutive points must be at least 1e-06 m apart");
}

TEST(PathIo, RegionThatOverlapsOrFolds) {
  // The centreline comes back within 0.4 m of its start (width 0.5 m).
  ExpectError(
      "width_m: 0.5\n"
      "centreline:\n"
      "  points:\n"
      "    - [0, 0]\n"
      "    - [3, 0]\n"
      "    - [3, 2]\n"
      "    - [1, 2]\n"
      "    - [1, 0.4]\n"
      "start: {x: 0, y: 0, yaw_deg: 0}\n",
      8, "centreline.points[4]",
      "the region overlaps itself: the centreline at (1.000, 0.400) comes within 0.400 m of "
      "its part at (1.000, 0.000), 7.60 m before it along the path");
  // A sharp kink of a smooth curve: radius far below half the width.
  ExpectError(Replace(Valid(), "- [2, 0.2]", "- [1.1, 0.3]"), 6, "centreline.control_points[1]",
              "the region folds: radius of curvature");
}

TEST(PathIo, StartOutsideTheRegion) {
  ExpectError(Replace(Valid(), "x: 0, y: 0", "x: 0.5, y: 0.3"), 10, "start", "is outside the path region: it is 0.3");
  ExpectError(Replace(Valid(), "x: 0, y: 0", "x: 0.5, y: 0.3"), 10, "start",
              "m from the centreline, more than half the width (0.25 m)");
  ExpectError(Replace(Valid(), "x: 0, y: 0", "x: -0.1, y: 0"), 10, "start", "beyond the flat cap at the start");
}

TEST(PathIo, SyntaxAndFileErrors) {
  ExpectError(Replace(Valid(), "    - [2, 0.2]", "    - [2, 0.2"), 8, "", "YAML syntax error");
  ExpectError("width_m: 0.5\n  bad indent: 1\n", 2, "", "YAML syntax error");
  ExpectError("", 0, "", "empty file");
  ExpectError("# only a comment\n", 0, "", "empty file");
  ExpectError("- 1\n- 2\n", 1, "", "expected a mapping of fields, got a list");
  ExpectError(Valid() + "---\n" + Valid(), 14, "", "expected one YAML document");
  try {
    LoadPathFile("/nonexistent/dir/missing.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), StartsWith("/nonexistent/dir/missing.yaml: cannot open"));
  }
}

}  // namespace
}  // namespace hrlq
