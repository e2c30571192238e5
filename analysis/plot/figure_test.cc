#include "plot/figure.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "testing/image_probe.h"

namespace hrlq::plot {
namespace {

namespace fs = std::filesystem;
using hrlq::testing::ImageProbe;

fs::path TempDir(const std::string& name) {
  const fs::path d = hrlq::testing::TempDir() / ("hrlq_plot_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

constexpr Color kDark{40, 40, 40};
constexpr Color kRed{220, 20, 20};
constexpr Color kBlue{20, 20, 220};

Panel SquarePanel() {
  Panel p;
  p.x_range = AxisRange{0, 10};
  p.y_range = AxisRange{0, 10};
  p.Add(Polygon{.x = {1, 4, 4, 1}, .y = {1, 1, 4, 4}, .fill = kDark});
  p.Add(Line{.x = {6, 9}, .y = {8, 8}, .color = kRed, .width = 6});
  return p;
}

TEST(Figure, DrawsWhereTheDataSays) {
  const fs::path dir = TempDir("where");
  Figure f;
  f.width_px = 300, f.height_px = 240;
  f.panels.push_back(SquarePanel());
  const auto placement = SaveFigure(f, dir / "f.png");
  ASSERT_EQ(placement.size(), 1u);
  const PanelPlacement& pl = placement[0];
  ImageProbe img(dir / "f.png");
  EXPECT_EQ(img.width(), 300);
  EXPECT_EQ(img.height(), 240);
  // Inside the square: dark; outside it: white background; on the line: red.
  EXPECT_TRUE(hrlq::testing::Near(img.At(pl.ColumnOf(2.5), pl.RowOf(2.5)), kDark, 10));
  EXPECT_TRUE(hrlq::testing::Near(img.At(pl.ColumnOf(2.5), pl.RowOf(6.5)), kWhite, 10));
  EXPECT_TRUE(hrlq::testing::Near(img.At(pl.ColumnOf(7.5), pl.RowOf(8)), kRed, 40));
  EXPECT_TRUE(hrlq::testing::Near(img.At(pl.ColumnOf(7.5), pl.RowOf(7)), kWhite, 10));
  // The axes box is black somewhere along the left edge.
  EXPECT_GT(img.Count(kBlack, 60, pl.left_px - 2, pl.top_px, pl.left_px + 2, pl.bottom_px), 20);
}

TEST(Figure, EqualAspectMakesSquaresSquare) {
  const fs::path dir = TempDir("aspect");
  Figure f;
  f.width_px = 400, f.height_px = 200;
  Panel p = SquarePanel();
  p.equal_aspect = true;
  f.panels.push_back(p);
  const PanelPlacement pl = SaveFigure(f, dir / "f.png")[0];
  const double w = pl.right_px - pl.left_px, h = pl.bottom_px - pl.top_px;
  EXPECT_NEAR(w / h, 1.0, 0.02);
}

TEST(Figure, LegendAppearsOnlyWithLabels) {
  const fs::path dir = TempDir("legend");
  Figure f;
  f.width_px = 320, f.height_px = 240;
  Panel p;
  p.x_range = AxisRange{0, 1};
  p.y_range = AxisRange{0, 1};
  p.legend = LegendPosition::kTopRight;
  p.Add(Line{.x = {0, 1}, .y = {0.1, 0.1}, .color = kBlue, .width = 3});
  f.panels = {p};
  const PanelPlacement pl = SaveFigure(f, dir / "none.png")[0];
  std::get<Line>(f.panels[0].elements[0]).label = "method A";
  SaveFigure(f, dir / "labelled.png");
  ImageProbe none(dir / "none.png"), with(dir / "labelled.png");
  // The top-right quarter of the axes: empty without a legend; with one, its
  // box, its text (dark) and its blue sample line.
  const double c0 = 0.5 * (pl.left_px + pl.right_px), r1 = 0.5 * (pl.top_px + pl.bottom_px);
  EXPECT_EQ(none.Count(kBlue, 60, c0, pl.top_px + 3, pl.right_px - 3, r1), 0);
  EXPECT_GT(with.Count(kBlue, 60, c0, pl.top_px + 3, pl.right_px - 3, r1), 10);
  EXPECT_GT(with.Count(kBlack, 90, c0, pl.top_px + 3, pl.right_px - 3, r1), 20);
  EXPECT_LT(none.Count(kBlack, 90, c0, pl.top_px + 3, pl.right_px - 3, r1), 5);
}

TEST(Figure, LegendBelowLeavesTheAxesToTheData) {
  const fs::path dir = TempDir("legend_below");
  Figure f;
  f.width_px = 420, f.height_px = 360;
  Panel p;
  p.x_range = AxisRange{0, 1};
  p.y_range = AxisRange{0, 1};
  p.x_label = "x (m)";
  p.legend = LegendPosition::kBelow;
  // The whole axes dark: no corner is empty, so an inside legend must cover data.
  p.Add(Polygon{.x = {0, 1, 1, 0}, .y = {0, 0, 1, 1}, .fill = kDark, .label = "region"});
  for (int i = 0; i < 5; ++i)
    p.Add(Line{.x = {0, 1},
               .y = {0.1 + 0.2 * i, 0.1 + 0.2 * i},
               .color = i == 2 ? kBlue : kRed,
               .width = 3,
               .label = "trace " + std::to_string(i)});
  f.panels = {p};
  const PanelPlacement pl = SaveFigure(f, dir / "below.png")[0];
  f.panels[0].legend = LegendPosition::kNone;
  const PanelPlacement bare = SaveFigure(f, dir / "none.png")[0];
  ImageProbe with(dir / "below.png"), none(dir / "none.png");
  // The axes moved up to make room, and the room holds the legend: its box
  // (dark text and border) and the blue sample line of "trace 2".
  EXPECT_LT(pl.bottom_px, bare.bottom_px - 30);
  const double below_label = pl.bottom_px + 30;  // under the tick and axis labels
  EXPECT_GT(with.Count(kBlue, 60, 0, below_label, f.width_px - 1, f.height_px - 1), 10);
  EXPECT_EQ(none.Count(kBlue, 60, 0, bare.bottom_px + 30, f.width_px - 1, f.height_px - 1), 0);
  // Inside the axes only the data: no white legend box anywhere in it.
  EXPECT_EQ(with.Count(kWhite, 30, pl.left_px + 3, pl.top_px + 3, pl.right_px - 3, pl.bottom_px - 3), 0);
  // The x label is not covered: dark pixels between the axis and the legend.
  EXPECT_GT(with.Count(kBlack, 90, pl.left_px, pl.bottom_px + 18, pl.right_px, pl.bottom_px + 30), 5);
}

// A wide equal-aspect panel (a path seen from above) leaves rows free above
// and below its axes: a legend below goes there, and the axes keep the size
// they have without it (they do not shrink to make room they already have).
TEST(Figure, LegendBelowAWideEqualAspectPanelKeepsItsSize) {
  const fs::path dir = TempDir("legend_below_wide");
  Figure f;
  f.width_px = 560, f.height_px = 480;  // hrl figure path's default for one panel
  Panel p;
  p.x_range = AxisRange{0, 4};
  p.y_range = AxisRange{0, 1.5};
  p.x_label = "x (m)";
  p.equal_aspect = true;
  p.legend = LegendPosition::kBelow;
  p.Add(Polygon{.x = {0, 4, 4, 0}, .y = {0, 0, 1.5, 1.5}, .fill = kDark, .label = "region"});
  for (int i = 0; i < 4; ++i)
    p.Add(Line{
        .x = {0, 4}, .y = {0.3 * i, 0.3 * i}, .color = i == 2 ? kBlue : kRed, .label = "seed" + std::to_string(i)});
  f.panels = {p};
  const PanelPlacement pl = SaveFigure(f, dir / "below.png")[0];
  f.panels[0].legend = LegendPosition::kNone;
  const PanelPlacement bare = SaveFigure(f, dir / "none.png")[0];
  EXPECT_NEAR(pl.right_px - pl.left_px, bare.right_px - bare.left_px, 1.0);
  EXPECT_NEAR(pl.bottom_px - pl.top_px, bare.bottom_px - bare.top_px, 1.0);
  // The legend is drawn under the axes, inside the image.
  ImageProbe with(dir / "below.png");
  EXPECT_GT(with.Count(kBlue, 60, 0, pl.bottom_px + 30, f.width_px - 1, f.height_px - 1), 10);
}

// A title longer than the figure is wide wraps instead of running off the
// page: at the default sizes of the figure commands, no text pixel in the
// image's outer columns, and every word drawn (the title band holds dark
// pixels on several lines). Panel titles alike, within their axes.
TEST(Figure, LongTitlesWrapInsteadOfBeingClipped) {
  const std::string title =
      "Learning curves of my first study on the right-then-left path, flat from scratch against a latent "
      "high level over a committed low level (mean over seeds)";
  for (const auto& [w, h] : {std::pair{520, 420}, std::pair{560, 480}, std::pair{1040, 420}}) {
    Figure f;
    f.width_px = w, f.height_px = h;
    f.cols = w > 600 ? 2 : 1;
    f.title = title;
    for (int c = 0; c < f.cols; ++c) {
      Panel p = SquarePanel();
      p.title = "a panel title that is itself longer than its axes are wide, as a path's description";
      f.panels.push_back(p);
    }
    const fs::path out = TempDir("title") / "title.png";
    const std::vector<PanelPlacement> placed = SaveFigure(f, out);
    ImageProbe img(out);
    const Color ink{0, 0, 0};
    // Nothing at the page's left and right edges (3 px).
    EXPECT_EQ(img.Count(ink, 100, 0, 0, 3, placed[0].top_px), 0) << w;
    EXPECT_EQ(img.Count(ink, 100, w - 3, 0, w, placed[0].top_px), 0) << w;
    // The title's lines: text in several bands of rows above the axes.
    int bands = 0;
    bool in_text = false;
    for (int row = 0; row < static_cast<int>(placed[0].top_px) - 2; ++row) {
      const bool text = img.Count(ink, 100, 0, row, w, row + 1) > 0;
      bands += text && !in_text;
      in_text = text;
    }
    EXPECT_GE(bands, 3) << w;  // the figure title on 2 lines or more, and the panel title
    // Panel titles stay over their own axes, not into the next panel.
    if (f.cols == 2) {
      const double gap0 = placed[0].right_px + 2, gap1 = placed[1].left_px - 30;
      EXPECT_EQ(img.Count(ink, 100, gap0, placed[0].top_px - 40, gap1, placed[0].top_px - 8), 0);
    }
  }
}

TEST(Figure, BandsAreTranslucentAndMarkersDrawn) {
  const fs::path dir = TempDir("band");
  Figure f;
  f.width_px = 300, f.height_px = 240;
  Panel p;
  p.x_range = AxisRange{0, 10};
  p.y_range = AxisRange{0, 10};
  p.Add(Polygon{.x = {0, 10, 10, 0}, .y = {0, 0, 5, 5}, .fill = kRed});
  p.Add(Band{.x = {0, 10}, .lower = {3, 3}, .upper = {7, 7}, .color = kBlue.WithAlpha(0.5)});
  p.Add(Markers{.x = {8}, .y = {9}, .color = kRed, .size = 2.0});
  f.panels = {p};
  const PanelPlacement pl = SaveFigure(f, dir / "f.png")[0];
  ImageProbe img(dir / "f.png");
  const Color over_red = img.At(pl.ColumnOf(5), pl.RowOf(4));    // band over red
  const Color over_white = img.At(pl.ColumnOf(5), pl.RowOf(6));  // band over white
  EXPECT_GT(over_red.r, 80);                                     // red shows through
  EXPECT_GT(over_red.b, 80);
  EXPECT_GT(over_white.b, 180);
  EXPECT_GT(over_white.r, 80);  // white shows through
  EXPECT_TRUE(hrlq::testing::Near(img.At(pl.ColumnOf(8), pl.RowOf(9)), kRed, 50));
}

TEST(Figure, SeveralPanelsAndVectorFormats) {
  const fs::path dir = TempDir("formats");
  Figure f;
  f.width_px = 400, f.height_px = 200;
  f.cols = 2;
  f.title = "two panels # with a hash";
  f.panels = {SquarePanel(), SquarePanel()};
  f.panels[1].x_label = "x (m)";
  const auto files = SaveFigureAs(f, dir / "f", {".png", ".pdf", ".svg"});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(ReadFileOrThrow(dir / "f.pdf").substr(0, 4), "%PDF");
  EXPECT_NE(ReadFileOrThrow(dir / "f.svg").find("<svg"), std::string::npos);
  const auto pl = SaveFigure(f, dir / "f.png");
  ASSERT_EQ(pl.size(), 2u);
  EXPECT_LT(pl[0].right_px, pl[1].left_px);  // side by side
  ImageProbe img(dir / "f.png");
  EXPECT_TRUE(hrlq::testing::Near(img.At(pl[1].ColumnOf(2.5), pl[1].RowOf(2.5)), kDark, 10));
  // No temporary left behind.
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().starts_with(".") ? 1 : 0;
  EXPECT_EQ(n, 0);
}

TEST(Figure, BadOutputIsAnInputErrorAndKeepsTheOldFile) {
  const fs::path dir = TempDir("bad");
  Figure f;
  f.panels = {SquarePanel()};
  EXPECT_THROW(SaveFigure(f, dir / "f.bmp"), InputError);
  std::ofstream(dir / "blocker") << "a file";
  EXPECT_THROW(SaveFigure(f, dir / "blocker" / "f.png"), InputError);
  EXPECT_EQ(ReadFileOrThrow(dir / "blocker"), "a file");
}

TEST(Figure, ProblemsAreNamed) {
  Figure f;
  EXPECT_EQ(FigureProblem(f), "no panels");
  f.panels = {SquarePanel()};
  EXPECT_EQ(FigureProblem(f), "");
  f.panels[0].Add(Line{.x = {1, 2}, .y = {1}});
  EXPECT_NE(FigureProblem(f).find("differ in size"), std::string::npos);
}

TEST(Figure, ResolvedRangesPadTheData) {
  Panel p;
  p.Add(Line{.x = {0, 10}, .y = {5, 5}});
  const AxisRange x = ResolvedXRange(p), y = ResolvedYRange(p);
  EXPECT_DOUBLE_EQ(x.min, -0.5);
  EXPECT_DOUBLE_EQ(x.max, 10.5);
  EXPECT_DOUBLE_EQ(y.min, 4.5);  // a flat axis gets a unit range
  EXPECT_DOUBLE_EQ(y.max, 5.5);
}

}  // namespace
}  // namespace hrlq::plot
