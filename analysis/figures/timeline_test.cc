#include "figures/timeline.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "testing/image_probe.h"

namespace hrlq::figures {
namespace {

namespace fs = std::filesystem;

// 2 m straight, a quarter circle of radius 1 m to the left, 2 m straight.
std::shared_ptr<const Path> BendPath() {
  PathSpec s;
  s.name = "bend";
  s.kind = CentrelineKind::kPolyline;
  s.width_m = 0.5;
  s.points.push_back({0, 0});
  for (int a = 0; a <= 90; a += 5) {
    const double r = a * std::numbers::pi / 180;
    s.points.push_back({2 + std::sin(r), 1 - std::cos(r)});
  }
  s.points.push_back({3, 3});
  s.start.xy = {0.01, 0};
  return Path::Create(s);
}

// The robot walks the centreline at 1.8 mm per step; the high level picks
// `durations` in order.
TrajectoryCsv Walk(const Path& path, const std::vector<int>& durations) {
  TrajectoryCsv t;
  t.source = "walk.csv";
  t.command_dim = 2;
  int64_t step = 0;
  for (size_t d = 0; d < durations.size(); ++d)
    for (int i = 0; i < durations[d]; ++i, ++step) {
      TrajectorySample s;
      s.step = step;
      s.t_s = 0.006 * step;
      s.com = path.PointAt(0.0018 * step);
      s.decided = i == 0;
      s.duration_steps = i == 0 ? durations[d] : 0;
      s.command = Eigen::Vector2d(d % 2 ? 0.5 : -0.5, 0.25);
      t.samples.push_back(s);
    }
  return t;
}

const std::vector<int> kDurations = {600, 500, 100, 100, 100, 100, 100, 100, 100, 100, 600, 500};

TEST(Timeline, SpansCoverTheStepsAndSeeTheBend) {
  const auto path = BendPath();
  const auto spans = DecisionSpans(Walk(*path, kDurations), *path);
  ASSERT_EQ(spans.size(), kDurations.size());
  EXPECT_EQ(spans[1].step, 600);
  EXPECT_NEAR(spans[1].end_t_s - spans[1].t_s, 0.006 * 500, 1e-9);
  EXPECT_LT(spans[0].mean_abs_curvature_per_m, 0.05);        // straight
  EXPECT_NEAR(spans[5].mean_abs_curvature_per_m, 1.0, 0.1);  // inside the bend: 1 / radius
  EXPECT_NEAR(spans[1].s_start_m, 1.08, 0.01);
}

TEST(Timeline, LongerDurationsOnStraightsGiveANegativeRho) {
  const auto path = BendPath();
  EXPECT_LT(DurationCurvatureRho(DecisionSpans(Walk(*path, kDurations), *path)), -0.7);
}

TEST(Timeline, SpearmanRanks) {
  EXPECT_DOUBLE_EQ(SpearmanRho({1, 2, 3, 4}, {10, 20, 30, 400}), 1.0);
  EXPECT_DOUBLE_EQ(SpearmanRho({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_TRUE(std::isnan(SpearmanRho({1, 2}, {2, 1})));
  EXPECT_TRUE(std::isnan(SpearmanRho({1, 1, 1}, {1, 2, 3})));
  // Ties get average ranks: x = (1, 2, 2, 3) ranks (1, 2.5, 2.5, 4).
  EXPECT_NEAR(SpearmanRho({1, 2, 2, 3}, {1, 2, 3, 4}), 0.9486832980505138, 1e-12);
}

TEST(Timeline, NoDecisionsIsAnInputError) {
  const auto path = BendPath();
  TrajectoryCsv t = Walk(*path, {100});
  t.samples[0].decided = false;
  try {
    DecisionSpans(t, *path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "walk.csv");
  }
}

TEST(Timeline, FigureDrawsDurationsWhereTheyAre) {
  const auto path = BendPath();
  plot::Figure f = TimelineFigure(Walk(*path, kDurations), *path, "walk");
  f.width_px = 500, f.height_px = 480;
  const fs::path out = hrlq::testing::TempDir() / "hrlq_timeline_test.png";
  const auto pl = plot::SaveFigure(f, out);
  ASSERT_EQ(pl.size(), 3u);
  hrlq::testing::ImageProbe img(out);
  const plot::Color c = plot::PaletteColor(0);
  auto count = [&](const plot::PanelPlacement& p, double x, double y) {
    return img.Count(c, 40, p.ColumnOf(x) - 2, p.RowOf(y) - 2, p.ColumnOf(x) + 3, p.RowOf(y) + 3);
  };
  // The first bar at 600 steps over [0, 3.6] s; nothing at 100 there.
  EXPECT_GT(count(pl[0], 1.8, 600), 3);
  EXPECT_EQ(count(pl[0], 1.8, 100), 0);
  // Bend decisions at 100 steps around t = 8 s.
  EXPECT_GT(count(pl[0], 0.006 * 1100 + 0.3, 100), 3);
  // The curvature line (black) at about 1 / m in the bend, near 0 on the straight.
  EXPECT_GT(img.Count(plot::kBlack, 60, pl[2].ColumnOf(9.0) - 2, pl[2].RowOf(1.0) - 3, pl[2].ColumnOf(9.0) + 3,
                      pl[2].RowOf(1.0) + 4),
            2);
}

}  // namespace
}  // namespace hrlq::figures
