#include "replay/replay_figures.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <filesystem>

#include "figures/path_figure.h"
#include "testing/image_probe.h"

namespace hrlq::replay {
namespace {

namespace fs = std::filesystem;
using hrlq::testing::ImageProbe;

std::shared_ptr<const Path> Straight() {
  PathSpec s;
  s.name = "straight";
  s.kind = CentrelineKind::kPolyline;
  s.width_m = 0.6;
  s.points = {{0, 0}, {3, 0}};
  s.start.xy = {0.05, 0};
  return Path::Create(s);
}

fs::path Out(const std::string& name) {
  const fs::path d = hrlq::testing::TempDir() / "hrlq_replay_figures_test";
  fs::create_directories(d);
  return d / name;
}

// A segment: the real run along y = +0.15, the simulated one along y = -0.15.
SegmentResult Segment() {
  SegmentResult s;
  s.name = "a";
  RealRun r;
  r.name = "r";
  for (int i = 0; i <= 100; ++i) {
    r.track.t_s.push_back(0.03 * i);
    Pose3 p;
    p.position = {0.1 + 0.025 * i, 0.15, 0.2};
    r.track.poses.push_back(p);
    logs::RobotLogStep st;
    st.t_s = 0.03 * i;
    st.angle = Vec8::Constant(1.0);
    r.robot.steps.push_back(st);
  }
  HighLevelRecord d;
  d.t_s = 0;
  d.x_m = 0.1;
  d.y_m = 0.15;
  d.command = Eigen::Vector2d(0.5, -0.5);
  r.decisions.push_back(d);
  d.t_s = 1.5;
  d.x_m = 1.35;
  d.command = Eigen::Vector2d(-0.8, 0.2);
  r.decisions.push_back(d);
  s.real.push_back(r);
  RolloutResult sim;
  for (int i = 0; i <= 100; ++i) {
    TrajectorySample t;
    t.t_s = 0.03 * i;
    t.base = {0.1 + 0.025 * i, -0.15, 0.2};
    t.motor_angle = Vec8::Constant(2.0);
    sim.trajectory.push_back(t);
  }
  s.sims.push_back(sim);
  return s;
}

TEST(ReplayFigures, RealAndSimulatedRunsWhereTheDataPutsThem) {
  const auto path = Straight();
  plot::Figure f = HardwareFigure({Segment()}, *path, 480, 300);
  // Where the traces are drawn, not where the legend goes: the emptiest
  // corner (kBest) moves with the axis ranges (the path panel holds its goal
  // disc whole), and may sit over a stretch of trace.
  f.panels[0].legend = plot::LegendPosition::kNone;
  const auto pl = plot::SaveFigure(f, Out("hw.png"))[0];
  ImageProbe img(Out("hw.png"));
  auto count = [&](double x, double y, const plot::Color& c) {
    return img.Count(c, 40, pl.ColumnOf(x) - 2, pl.RowOf(y) - 2, pl.ColumnOf(x) + 3, pl.RowOf(y) + 3);
  };
  const plot::Color real = figures::TraceColor(0);
  EXPECT_GT(count(2.0, 0.15, real), 2);
  EXPECT_EQ(count(2.0, -0.15, real), 0);
  // The simulated line is 1 px wide and antialiased: where the pixel grid
  // splits it over two rows, its colour is half mixed with the dark region
  // under it, so it is looked for as its hue (blue over red, on the grey
  // region) along 0.4 m of it, only at its own y.
  auto bluish = [&](double y) {
    int n = 0;
    for (int col = static_cast<int>(pl.ColumnOf(1.8)); col < static_cast<int>(pl.ColumnOf(2.2)); ++col)
      for (int row = static_cast<int>(pl.RowOf(y)) - 2; row <= static_cast<int>(pl.RowOf(y)) + 2; ++row) {
        const plot::Color c = img.At(col, row);
        n += c.b > c.r + 25 && c.b > 90;
      }
    return n;
  };
  EXPECT_GT(bluish(-0.15), 10);
  EXPECT_EQ(bluish(0.15), 0);
  EXPECT_EQ(bluish(0.0), 0);  // the centreline is grey
}

TEST(ReplayFigures, TimelineHoldsEachCommandUntilTheNextDecision) {
  const plot::Figure f = TimelineFigure({Segment()}, 2, 480, 240);
  const auto pl = plot::SaveFigure(f, Out("tl.png"))[0];
  ImageProbe img(Out("tl.png"));
  auto count = [&](double x, double y, const plot::Color& c) {
    return img.Count(c, 40, pl.ColumnOf(x) - 2, pl.RowOf(y) - 2, pl.ColumnOf(x) + 3, pl.RowOf(y) + 3);
  };
  const plot::Color c0 = plot::PaletteColor(0), c1 = plot::PaletteColor(1);
  EXPECT_GT(count(0.75, 0.5, c0), 2);  // l_0 = 0.5 until 1.5 s
  EXPECT_GT(count(2.2, -0.8, c0), 2);  // then -0.8
  EXPECT_EQ(count(2.2, 0.5, c0), 0);
  EXPECT_GT(count(0.75, -0.5, c1), 2);  // l_1 = -0.5
}

// The first simulated run's own decisions get a panel under the real ones.
TEST(ReplayFigures, TimelineShowsTheFirstSimulatedRunsDecisions) {
  SegmentResult s = Segment();
  ASSERT_FALSE(s.sims.empty());
  HighLevelRecord d;
  d.t_s = 0;
  d.command = Eigen::Vector2d(0.9, 0.0);
  s.sims[0].decisions = {d};
  s.sims[0].duration_s = 3;
  const plot::Figure f = TimelineFigure({s}, 2, 480, 480);
  ASSERT_EQ(f.panels.size(), 2u);
  const auto pls = plot::SaveFigure(f, Out("tl_sim.png"));
  ImageProbe img(Out("tl_sim.png"));
  const auto& pl = pls[1];
  auto count = [&](double x, double y, const plot::Color& c) {
    return img.Count(c, 40, pl.ColumnOf(x) - 2, pl.RowOf(y) - 2, pl.ColumnOf(x) + 3, pl.RowOf(y) + 3);
  };
  EXPECT_GT(count(2.0, 0.9, plot::PaletteColor(0)), 2);   // held to the run's end
  EXPECT_EQ(count(2.0, -0.8, plot::PaletteColor(0)), 0);  // the real run's second command is not here
}

TEST(ReplayFigures, MotorPanelsShowRealAndSimulatedAngles) {
  const plot::Figure f = MotorFigure(Segment(), 800, 400);
  const auto pls = plot::SaveFigure(f, Out("m.png"));
  ASSERT_EQ(pls.size(), 8u);
  ImageProbe img(Out("m.png"));
  const auto& pl = pls[5];
  auto count = [&](double x, double y, const plot::Color& c) {
    return img.Count(c, 40, pl.ColumnOf(x) - 2, pl.RowOf(y) - 2, pl.ColumnOf(x) + 3, pl.RowOf(y) + 3);
  };
  EXPECT_GT(count(1.5, 1.0, figures::TraceColor(0)), 1);
  EXPECT_GT(count(1.5, 2.0, plot::Color{120, 150, 200}), 1);
  EXPECT_EQ(count(1.5, 1.5, figures::TraceColor(0)), 0);
}

}  // namespace
}  // namespace hrlq::replay
