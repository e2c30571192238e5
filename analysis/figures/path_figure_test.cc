#include "figures/path_figure.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <filesystem>

#include "testing/image_probe.h"

namespace hrlq::figures {
namespace {

namespace fs = std::filesystem;
using hrlq::testing::ImageProbe;
using hrlq::testing::Near;

// An L: 2 m along +x, then 1.5 m along +y; 0.4 m wide.
std::shared_ptr<const Path> LPath() {
  PathSpec s;
  s.name = "L";
  s.kind = CentrelineKind::kPolyline;
  s.width_m = 0.4;
  s.points = {{0, 0}, {2, 0}, {2, 1.5}};
  s.start.xy = {0.05, 0};
  return Path::Create(s);
}

fs::path Out(const std::string& name) {
  const fs::path d = hrlq::testing::TempDir() / "hrlq_path_figure_test";
  fs::create_directories(d);
  return d / name;
}

TEST(PathFigure, RegionTraceAndDecisionsWhereTheDataPutsThem) {
  const auto path = LPath();
  RolloutTrace t;
  t.label = "seed 1";
  for (int i = 0; i <= 100; ++i) t.xy.push_back({0.05 + 1.9 * i / 100.0, 0.1});
  t.decisions = {{1.0, 0.1}};
  PathPanelOptions o;
  plot::Figure f;
  f.width_px = 480, f.height_px = 320;
  f.panels = {PathPanel(*path, {t}, o)};
  const plot::PanelPlacement pl = plot::SaveFigure(f, Out("l.png"))[0];
  ImageProbe img(Out("l.png"));
  // Region (dark) inside the L away from the trace; the ground (white) outside it.
  EXPECT_TRUE(Near(img.At(pl.ColumnOf(2.1), pl.RowOf(0.8)), o.region, 12));
  EXPECT_TRUE(Near(img.At(pl.ColumnOf(1.0), pl.RowOf(1.0)), o.outside, 12));
  EXPECT_TRUE(Near(img.At(pl.ColumnOf(1.0), pl.RowOf(-0.35)), o.outside, 12));
  // The trace, in its colour, where its points are (away from the dot).
  auto near_point = [&](double x, double y, const plot::Color& c) {
    return img.Count(c, 40, pl.ColumnOf(x) - 2, pl.RowOf(y) - 2, pl.ColumnOf(x) + 3, pl.RowOf(y) + 3);
  };
  EXPECT_GT(near_point(0.5, 0.1, TraceColor(0)), 3);
  EXPECT_GT(near_point(1.6, 0.1, TraceColor(0)), 3);
  // Not on the other side of the centreline.
  EXPECT_TRUE(Near(img.At(pl.ColumnOf(0.5), pl.RowOf(-0.1)), o.region, 12));
  // The decision dot is bigger than the line: trace colour above and below it.
  const double r = pl.RowOf(0.1), c = pl.ColumnOf(1.0);
  // (glyphs sit about 1 px low of their point)
  EXPECT_TRUE(Near(img.At(c, r - 2), TraceColor(0), 60));
  EXPECT_TRUE(Near(img.At(c, r + 3), TraceColor(0), 60));
  EXPECT_FALSE(Near(img.At(pl.ColumnOf(0.5), r + 3), TraceColor(0), 60));
  // Its white rim sets it off from the line.
  EXPECT_GT(img.Count(plot::kWhite, 40, c - 8, r - 8, c + 8, r + 8), 6);
  // The start marker (green) at the start.
  EXPECT_TRUE(Near(img.At(pl.ColumnOf(0.05), pl.RowOf(0.0)), o.start, 60));
  // The legend goes to the empty corner (top left): its trace sample line,
  // where no trace is.
  const double mid_c = 0.5 * (pl.left_px + pl.right_px), mid_r = 0.5 * (pl.top_px + pl.bottom_px);
  EXPECT_GT(img.Count(TraceColor(0), 40, pl.left_px, pl.top_px, mid_c, mid_r), 10);
}

// The goal disc is drawn whole where it reaches past the region (a wide goal
// at the end of the L): the axes hold it, and its colour is at its far edge.
TEST(PathFigure, TheGoalDiscIsNotCutAtTheAxes) {
  PathSpec s;
  s.name = "L";
  s.kind = CentrelineKind::kPolyline;
  s.width_m = 0.4;
  s.points = {{0, 0}, {2, 0}, {2, 1.5}};
  s.start.xy = {0.05, 0};
  s.goal_radius_m = 0.5;
  const auto path = Path::Create(s);
  PathPanelOptions o;
  plot::Figure f;  // the default size of hrl figure path, one panel
  f.width_px = 560, f.height_px = 480;
  f.panels = {PathPanel(*path, {}, o)};
  const plot::PanelPlacement pl = plot::SaveFigure(f, Out("goal.png"))[0];
  const Eigen::Vector2d g = path->goal();
  EXPECT_LE(pl.y_range.min, g.y() - 0.5);
  EXPECT_GE(pl.y_range.max, g.y() + 0.5);
  EXPECT_GE(pl.x_range.max, g.x() + 0.5);
  ImageProbe img(Out("goal.png"));
  // The disc's outline (the goal's colour, opaque) at its top, right and
  // left edges, off the region: inside the axes, and drawn.
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(g.x(), g.y() + 0.5), Eigen::Vector2d(g.x() + 0.5, g.y()),
                                   Eigen::Vector2d(g.x() - 0.5, g.y())}) {
    EXPECT_GT(pl.RowOf(q.y()), pl.top_px + 1);
    EXPECT_LT(pl.ColumnOf(q.x()), pl.right_px - 1);
    EXPECT_GT(
        img.Count(o.goal, 50, pl.ColumnOf(q.x()) - 3, pl.RowOf(q.y()) - 3, pl.ColumnOf(q.x()) + 4, pl.RowOf(q.y()) + 4),
        2)
        << q.transpose();
  }
}

TEST(PathFigure, TwoPanelsShareNothingButTheirFigure) {
  const auto path = LPath();
  RolloutTrace a, b;
  for (int i = 0; i <= 50; ++i) a.xy.push_back({0.05 + 1.9 * i / 50.0, 0.0});
  for (int i = 0; i <= 50; ++i) b.xy.push_back({2.0, 1.4 * i / 50.0});
  plot::Figure f;
  f.width_px = 640, f.height_px = 300;
  f.cols = 2;
  PathPanelOptions o;
  o.legend = plot::LegendPosition::kNone;
  f.panels = {PathPanel(*path, {a}, o), PathPanel(*path, {b}, o)};
  const auto pl = plot::SaveFigure(f, Out("two.png"));
  ImageProbe img(Out("two.png"));
  EXPECT_GT(img.Count(TraceColor(0), 40, pl[0].ColumnOf(1.0) - 2, pl[0].RowOf(0.0) - 2, pl[0].ColumnOf(1.0) + 3,
                      pl[0].RowOf(0.0) + 3),
            3);
  // b is not there (off the dashed centreline, whose dashes fall where the
  // axis range puts them)
  EXPECT_TRUE(Near(img.At(pl[1].ColumnOf(1.0), pl[1].RowOf(0.1)), o.region, 40));
  EXPECT_GT(img.Count(TraceColor(0), 40, pl[1].ColumnOf(2.0) - 2, pl[1].RowOf(0.7) - 2, pl[1].ColumnOf(2.0) + 3,
                      pl[1].RowOf(0.7) + 3),
            3);
}

TEST(PathFigure, TraceFromSamplesTakesComAndDecisions) {
  std::vector<TrajectorySample> s(3);
  s[0].com = {1, 2};
  s[0].decided = true;
  s[1].com = {1.5, 2};
  s[2].com = {2, 2.5};
  s[2].decided = true;
  const RolloutTrace t = TraceFromSamples(s, "x");
  ASSERT_EQ(t.xy.size(), 3u);
  ASSERT_EQ(t.decisions.size(), 2u);
  EXPECT_EQ(t.decisions[1], Eigen::Vector2d(2, 2.5));
}

}  // namespace
}  // namespace hrlq::figures
