#include "task/path_design.h"

#include <gtest/gtest.h>
#include <numbers>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "task/path_io.h"

namespace hrlq {
namespace {

CurvatureSegment Parse(const std::string& text) {
  CurvatureSegment s;
  std::string why;
  EXPECT_TRUE(ParseCurvatureSegment(text, &s, &why)) << text << ": " << why;
  return s;
}

TEST(PathDesign, ParsesTheThreeKinds) {
  const CurvatureSegment a = Parse("straight:0.3");
  EXPECT_FALSE(a.turn);
  EXPECT_DOUBLE_EQ(a.length_m, 0.3);
  const CurvatureSegment l = Parse("left:75:0.9:0.4");
  EXPECT_TRUE(l.turn);
  EXPECT_DOUBLE_EQ(l.angle_rad, 75 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(l.curvature_per_m, 0.9);
  EXPECT_DOUBLE_EQ(l.ramp_m, 0.4);
  const CurvatureSegment r = Parse("right:65:1.2:0");
  EXPECT_DOUBLE_EQ(r.angle_rad, -65 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(r.ramp_m, 0);
}

TEST(PathDesign, RefusesMalformedSegmentsNamingThem) {
  struct Case {
    const char* text;
    const char* expect;
  } cases[] = {
      {"bend:1", "the kind must be straight, left or right"},
      {"straight", "expected straight:LENGTH_M"},
      {"straight:1:2", "expected straight:LENGTH_M"},
      {"straight:0", "(0, 1000] m"},
      {"straight:-1", "(0, 1000] m"},
      {"straight:nan", "(0, 1000] m"},
      {"straight:1m", "(0, 1000] m"},
      {"left:90:1", "expected left:DEGREES:CURVATURE_PER_M:RAMP_M"},
      {"right:0:1:0.1", "(0, 360] degrees"},
      {"right:400:1:0.1", "(0, 360] degrees"},
      {"left:90:0:0.1", "(0, 1000] 1/m"},
      {"left:90:inf:0.1", "(0, 1000] 1/m"},
      {"left:90:1:-0.1", "[0, 1000] m"},
      // Ramps of 1 m at 1 /m turn 57.3 degrees, more than 45.
      {"left:45:1:1", "the two ramps alone turn 57.3 degrees, more than the turn's 45"},
  };
  for (const auto& c : cases) {
    CurvatureSegment s;
    std::string why;
    EXPECT_FALSE(ParseCurvatureSegment(c.text, &s, &why)) << c.text;
    EXPECT_NE(why.find(std::string("'") + c.text + "'"), std::string::npos) << why;
    EXPECT_NE(why.find(c.expect), std::string::npos) << c.text << ": " << why;
  }
}

TEST(PathDesign, AStraightIsEvenlySpacedAlongX) {
  const auto p = CurveFromSegments({Parse("straight:1")}, 0.2);
  ASSERT_EQ(p.size(), 6u);
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p[i].x(), 0.2 * static_cast<double>(i), 1e-12);
    EXPECT_EQ(p[i].y(), 0);
  }
  // A last spacing more than half uncovered adds the end point; less does not.
  EXPECT_EQ(CurveFromSegments({Parse("straight:1.15")}, 0.2).size(), 7u);
  EXPECT_NEAR(CurveFromSegments({Parse("straight:1.15")}, 0.2).back().x(), 1.15, 1e-9);
  EXPECT_EQ(CurveFromSegments({Parse("straight:1.05")}, 0.2).size(), 6u);
}

// The heading at the end of a dense curve (its last step).
double EndHeading(const std::vector<Eigen::Vector2d>& p) {
  const Eigen::Vector2d d = p.back() - p[p.size() - 2];
  return std::atan2(d.y(), d.x());
}

TEST(PathDesign, TurnsTurnByTheirAngleWithOrWithoutRamps) {
  // A quarter circle of radius 1 without ramps ends at (1, 1) heading +y.
  const auto q = CurveFromSegments({Parse("left:90:1:0")}, 0.001);
  EXPECT_NEAR(q.back().x(), 1, 2e-3);
  EXPECT_NEAR(q.back().y(), 1, 2e-3);
  EXPECT_NEAR(EndHeading(q), std::numbers::pi / 2, 2e-3);
  // Mirrored for a right turn.
  const auto m = CurveFromSegments({Parse("right:90:1:0")}, 0.001);
  EXPECT_NEAR(m.back().x(), q.back().x(), 1e-12);
  EXPECT_NEAR(m.back().y(), -q.back().y(), 1e-12);
  // With ramps the total turn is still the angle, over a longer arc.
  const auto r = CurveFromSegments({Parse("left:75:0.9:0.4"), Parse("straight:0.6"), Parse("right:65:1.2:0.4")}, 0.001);
  EXPECT_NEAR(EndHeading(r), 10 * std::numbers::pi / 180, 2e-3);
  const double hold1 = (75 * std::numbers::pi / 180 - 0.9 * 0.4) / 0.9,
               hold2 = (65 * std::numbers::pi / 180 - 1.2 * 0.4) / 1.2;
  const double arc = 0.8 + hold1 + 0.6 + 0.8 + hold2;
  EXPECT_NEAR(static_cast<double>(r.size() - 1) * 0.001, arc, 2e-3);
  EXPECT_NEAR(ProfileLength({Parse("left:75:0.9:0.4"), Parse("straight:0.6"), Parse("right:65:1.2:0.4")}), arc, 1e-12);
}

// The shipped candidate path 1 is what its comment says it is: its control
// points are the profile's, to the printed digit.
TEST(PathDesign, ThePath1L75FileFollowsItsProfile) {
  std::ifstream in(std::string(HRLQ_SOURCE_DIR) + "/paths/path1_l75.yaml");
  ASSERT_TRUE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> file_points;
  const std::regex point(R"(- \[(-?[0-9.]+, -?[0-9.]+)\])");
  const std::string s = text.str();
  for (auto it = std::sregex_iterator(s.begin(), s.end(), point); it != std::sregex_iterator(); ++it)
    file_points.push_back((*it)[1]);
  const auto p = CurveFromSegments({Parse("straight:0.3"), Parse("left:75:0.9:0.4"), Parse("straight:0.6"),
                                    Parse("right:65:1.2:0.4"), Parse("straight:1.2")},
                                   0.2);
  ASSERT_EQ(file_points.size(), p.size() + 2);  // and the two points behind the start
  EXPECT_EQ(file_points[0], "-0.300, 0.000");
  EXPECT_EQ(file_points[1], "-0.150, 0.000");
  for (size_t i = 0; i < p.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f, %.3f", p[i].x(), p[i].y());
    EXPECT_EQ(file_points[i + 2], buf) << i;
  }
  EXPECT_NO_THROW(ParsePathYaml(s, "paths/path1_l75.yaml"));
}

}  // namespace
}  // namespace hrlq
