#include "figures/learning_curves.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "task/path.h"
#include "testing/image_probe.h"

namespace hrlq::figures {
namespace {

namespace fs = std::filesystem;
using hrlq::testing::ImageProbe;

fs::path Dir() {
  const fs::path d = hrlq::testing::TempDir() / "hrlq_learning_curves_test";
  fs::create_directories(d);
  return d;
}

fs::path Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p;
}

const char* kCurves =
    "method,stage,env_steps,mean_eval_return,se_eval_return,mean_eval_progress,n_seeds\n"
    "flat,flat_path1,0,0.0,0.1,0,5\n"
    "flat,flat_path1,500000,1.0,0.1,0.3,5\n"
    "flat,flat_path1,1000000,1.0,0.1,0.3,5\n"
    "latent,latent_path1,0,0.0,0.5,0,5\n"
    "latent,latent_path1,500000,3.0,0.5,0.9,5\n"
    "latent,latent_path1,1000000,3.0,0.5,1,4\n";

TEST(LearningCurves, ReadsStagesInOrder) {
  const auto s = ReadCurvesCsv(Write("c.csv", kCurves));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].method, "flat");
  EXPECT_EQ(s[1].stage, "latent_path1");
  EXPECT_EQ(s[1].env_steps.size(), 3u);
  EXPECT_EQ(s[1].mean_return_m[1], 3.0);
  EXPECT_EQ(s[1].n_seeds, 5);
}

TEST(LearningCurves, BadFilesAreNamed) {
  EXPECT_THROW(ReadCurvesCsv(Write("empty.csv", "method,stage,env_steps,mean_eval_return,se_eval_return,n_seeds\n")),
               InputError);
  try {
    ReadCurvesCsv(Write("nose.csv", "method,stage,env_steps,mean_eval_return,n_seeds\nflat,a,1,1,1\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "se_eval_return");
    EXPECT_NE(e.source().find("nose.csv"), std::string::npos);
  }
  EXPECT_THROW(ReadCurvesCsv(Write("back.csv",
                                   "method,stage,env_steps,mean_eval_return,se_eval_return,n_seeds\n"
                                   "flat,a,10,1,0,1\nflat,a,5,1,0,1\n")),
               InputError);
}

// A curve of one evaluation is drawn as a dot in its colour (a line through
// one point would draw nothing), and still has its legend entry.
TEST(LearningCurves, ACurveOfOnePointIsADot) {
  const std::vector<CurveSeries> series = ReadCurvesCsv(
      Write("one.csv", "method,stage,env_steps,mean_eval_return,se_eval_return,n_seeds\nflat,fl,100,1.5,0,1\n"));
  const plot::Panel p = LearningCurvePanel(series, CurvePanelOptions{});
  int dots = 0, labelled_lines = 0;
  for (const auto& e : p.elements) {
    if (const auto* m = std::get_if<plot::Markers>(&e)) {
      dots += m->x.size() == 1 && hrlq::testing::Near(m->color, MethodColor("flat"), 0);
    }
    if (const auto* l = std::get_if<plot::Line>(&e)) labelled_lines += !l->label.empty();
  }
  EXPECT_EQ(dots, 1);
  EXPECT_EQ(labelled_lines, 1);
}

// Two stages of one method on a panel: told apart by stage in the legend,
// colour and dash; a method with one stage keeps its colour. The legend names
// the stage (a transfer is not a run from scratch), and the method where the
// stage's name does not.
TEST(LearningCurves, StagesOfOneMethodAreToldApart) {
  const std::vector<CurveSeries> series =
      ReadCurvesCsv(Write("two.csv",
                          "method,stage,env_steps,mean_eval_return,se_eval_return,n_seeds\n"
                          "latent,lat_a,1,1,0,2\nlatent,latent_b,1,2,0,2\nflat,fl,1,3,0,1\n"));
  const plot::Panel p = LearningCurvePanel(series, CurvePanelOptions{});
  std::vector<plot::Line> lines;
  for (const auto& e : p.elements)
    if (const auto* l = std::get_if<plot::Line>(&e)) lines.push_back(*l);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].label, "lat_a (latent, 2 seeds)");
  EXPECT_EQ(lines[1].label, "latent_b (2 seeds)");
  EXPECT_EQ(lines[2].label, "fl (flat, 1 seed)");
  EXPECT_TRUE(hrlq::testing::Near(lines[0].color, MethodColor("latent"), 0));
  EXPECT_FALSE(hrlq::testing::Near(lines[1].color, lines[0].color, 40));
  EXPECT_TRUE(hrlq::testing::Near(lines[2].color, MethodColor("flat"), 0));
  EXPECT_EQ(lines[0].style, plot::LineStyle::kSolid);
  EXPECT_EQ(lines[1].style, plot::LineStyle::kDashed);
}

// n_held_at_goal: a diamond on the curve where a seed stops at the goal (the
// count goes up), one legend entry for all of them; files without the column
// draw none; a count above n_seeds is an error naming its line.
TEST(LearningCurves, SeedsStoppingAtTheGoalAreMarked) {
  const auto series = ReadCurvesCsv(Write("held.csv",
                                          "method,stage,env_steps,mean_eval_return,se_eval_return,n_seeds,"
                                          "n_held_at_goal\n"
                                          "flat,f,1,1,0,3,0\nflat,f,2,2,0,3,1\nflat,f,3,2.5,0,3,1\nflat,f,4,3,0,3,2\n"
                                          "latent,l,1,1,0,3,0\nlatent,l,2,1,0,3,0\n"));
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].held_at_goal, (std::vector<int>{0, 1, 1, 2}));
  const plot::Panel p = LearningCurvePanel(series, CurvePanelOptions{});
  std::vector<plot::Markers> marks;
  for (const auto& e : p.elements)
    if (const auto* m = std::get_if<plot::Markers>(&e)) marks.push_back(*m);
  ASSERT_EQ(marks.size(), 1u);  // latent: no seed stopped
  EXPECT_EQ(marks[0].x, (std::vector<double>{2e-6, 4e-6}));
  EXPECT_EQ(marks[0].y, (std::vector<double>{2, 3}));
  EXPECT_TRUE(hrlq::testing::Near(marks[0].color, plot::kBlack, 0));
  EXPECT_EQ(marks[0].label, "a seed stops at the goal (held after)");
  for (const auto& e : LearningCurvePanel(ReadCurvesCsv(Write("c.csv", kCurves)), CurvePanelOptions{}).elements)
    EXPECT_FALSE(std::holds_alternative<plot::Markers>(e));
  try {
    ReadCurvesCsv(Write("over.csv",
                        "method,stage,env_steps,mean_eval_return,se_eval_return,n_seeds,n_held_at_goal\n"
                        "flat,f,1,1,0,2,0\nflat,f,2,1,0,2,3\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "n_held_at_goal");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(LearningCurves, MeanLinesBandsGoalAndLegendDrawn) {
  CurvePanelOptions o;
  o.goal_return_m = 4.0;
  plot::Figure f;
  f.width_px = 400, f.height_px = 300;
  f.panels = {LearningCurvePanel(ReadCurvesCsv(Write("c.csv", kCurves)), o)};
  f.panels[0].legend = plot::LegendPosition::kBottomRight;
  const plot::PanelPlacement pl = plot::SaveFigure(f, Dir() / "curves.png")[0];
  ImageProbe img(Dir() / "curves.png");
  const plot::Color latent = MethodColor("latent"), flat = MethodColor("flat");
  auto count = [&](const plot::Color& c, double x, double y, int tol) {
    return img.Count(c, tol, pl.ColumnOf(x) - 2, pl.RowOf(y) - 2, pl.ColumnOf(x) + 3, pl.RowOf(y) + 3);
  };
  // The latent mean line at 3.0 and the flat one at 1.0, in their colours.
  EXPECT_GT(count(latent, 0.75, 3.0, 40), 3);
  EXPECT_GT(count(flat, 0.75, 1.0, 40), 3);
  // The band: a light tint of the latent colour at 3.3 (inside mean + se),
  // nothing of it at 3.7 (outside).
  const plot::Color in_band = img.At(pl.ColumnOf(0.75), pl.RowOf(3.3));
  const plot::Color out_band = img.At(pl.ColumnOf(0.75), pl.RowOf(3.7));
  EXPECT_GT(in_band.b, in_band.r + 30);  // bluish
  EXPECT_GT(in_band.r, 100);             // but light: translucent
  EXPECT_TRUE(hrlq::testing::Near(out_band, plot::kWhite, 40));
  // The goal line (dark, dashed) somewhere along y = 4.
  EXPECT_GT(img.Count(plot::kBlack, 80, pl.left_px + 5, pl.RowOf(4.0) - 1, pl.right_px - 5, pl.RowOf(4.0) + 2), 20);
  // The legend, bottom right: both methods' colours there.
  const double mid_c = 0.5 * (pl.left_px + pl.right_px), mid_r = 0.5 * (pl.top_px + pl.bottom_px);
  EXPECT_GT(img.Count(latent, 40, mid_c, mid_r, pl.right_px, pl.bottom_px), 5);
  EXPECT_GT(img.Count(flat, 40, mid_c, mid_r + 0.1 * (pl.bottom_px - mid_r), pl.right_px, pl.bottom_px), 5);
}

TEST(LearningCurves, GoalReturnIsTheStraightDistanceLessTheRadius) {
  PathSpec s;
  s.kind = CentrelineKind::kPolyline;
  s.points = {{0, 0}, {3, 0}, {3, 4}};
  s.width_m = 0.5;
  s.goal_radius_m = 0.25;
  const auto p = Path::Create(s);
  EXPECT_DOUBLE_EQ(GoalReturnM(*p), 5.0 - 0.25);
}

}  // namespace
}  // namespace hrlq::figures
