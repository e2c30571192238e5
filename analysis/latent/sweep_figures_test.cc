#include "latent/sweep_figures.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <cmath>
#include <filesystem>

#include "testing/image_probe.h"

namespace hrlq::latent {
namespace {

namespace fs = std::filesystem;
using hrlq::testing::ImageProbe;

// A 3 x 3 square where each command walks away from the centre of the
// latent square: forward = v, left = -u (page direction (u, v)).
SweepResult Synthetic() {
  SweepResult r;
  r.latent_dim = 2;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      SweepPoint p;
      p.u = i - 1.0, p.v = j - 1.0;
      p.latent = Eigen::Vector2d(p.u, p.v);
      p.forward_m = p.v, p.left_m = -p.u;
      if (i == 1 && j == 1) p.fell_fraction = 1.0;  // the centre falls
      p.tracks = {{Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5 * p.forward_m, 0.5 * p.left_m),
                   Eigen::Vector2d(p.forward_m, p.left_m)}};
      r.points.push_back(p);
    }
  return r;
}

TEST(SweepFigures, ArrowsPointSeveralWaysInTheirColours) {
  const SweepResult r = Synthetic();
  plot::Figure f;
  f.width_px = 360, f.height_px = 320;
  f.panels = {ArrowFieldPanel(r, SweepSet::kSlice, "")};
  const fs::path out = hrlq::testing::TempDir() / "hrlq_sweep_arrows.png";
  const plot::PanelPlacement pl = plot::SaveFigure(f, out)[0];
  ImageProbe img(out);
  // Several hues among the arrows (one per direction around the square).
  EXPECT_GE(img.HueSectors(12, pl.left_px, pl.top_px, pl.right_px, pl.bottom_px), 5);
  // The arrow of (1, 0) points right: its colour right of the command, not left of it.
  const plot::Color c = plot::LatentColor(1, 0);
  auto count = [&](double x, double y) {
    return img.Count(c, 50, pl.ColumnOf(x) - 3, pl.RowOf(y) - 3, pl.ColumnOf(x) + 4, pl.RowOf(y) + 4);
  };
  EXPECT_GT(count(1.2, 0), 3);
  EXPECT_EQ(count(0.45, 0.0), 0);
  // The one at (0, 1) points up: its colour above, none below its start.
  const plot::Color up = plot::LatentColor(0, 1);
  EXPECT_GT(img.Count(up, 50, pl.ColumnOf(0) - 3, pl.RowOf(1.3) - 3, pl.ColumnOf(0) + 4, pl.RowOf(1.3) + 4), 3);
  EXPECT_EQ(img.Count(up, 50, pl.ColumnOf(0) - 3, pl.RowOf(0.55) - 3, pl.ColumnOf(0) + 4, pl.RowOf(0.55) + 4), 0);
  // The fallen centre: a grey cross, no arrow.
  EXPECT_GT(img.Count(plot::kGrey, 40, pl.ColumnOf(0) - 5, pl.RowOf(0) - 5, pl.ColumnOf(0) + 6, pl.RowOf(0) + 6), 3);
}

// The expert's one steering input: a row of arrows along x, no y axis to
// number, the input named on x; the left command's arrow points left.
TEST(SweepFigures, ARowOfSteeringInputsHasNoSecondAxis) {
  SweepResult r;
  r.latent_dim = 1;
  for (int i = 0; i <= 4; ++i) {
    SweepPoint p;
    p.u = -1 + 0.5 * i, p.v = 0;
    p.latent = Eigen::VectorXd::Constant(1, p.u);
    p.forward_m = 1, p.left_m = -p.u;  // -1: 1 m to the left
    r.points.push_back(p);
  }
  const plot::Panel p = ArrowFieldPanel(r, SweepSet::kSlice, "");
  EXPECT_FALSE(p.y_ticks);
  EXPECT_EQ(p.y_label, "");
  EXPECT_EQ(p.x_label, "steering input (-1 left, +1 right)");
  ASSERT_TRUE(p.y_range.has_value());
  EXPECT_LT(p.y_range->max - p.y_range->min, 0.6 * (p.x_range->max - p.x_range->min));
  EXPECT_TRUE(ArrowFieldPanel(Synthetic(), SweepSet::kSlice, "").y_ticks);
  plot::Figure f;
  f.width_px = 480, f.height_px = 240;
  f.panels = {p};
  const fs::path out = hrlq::testing::TempDir() / "hrlq_sweep_row.png";
  const plot::PanelPlacement pl = plot::SaveFigure(f, out)[0];
  ImageProbe img(out);
  // The arrow of -1 (left) ends up and left of its command, none of its colour right of it.
  const plot::Color c = plot::LatentColor(-1, 0);
  const double d = 0.25 * 2 * 0.95 * 0.5 / std::sqrt(2.0);  // its head's offset along each axis
  EXPECT_GT(img.Count(c, 50, pl.ColumnOf(-1 - d) - 3, pl.RowOf(d) - 3, pl.ColumnOf(-1 - d) + 4, pl.RowOf(d) + 4), 2);
  EXPECT_EQ(img.Count(c, 50, pl.ColumnOf(-1 + d) - 3, pl.RowOf(d) - 3, pl.ColumnOf(-1 + d) + 4, pl.RowOf(d) + 4), 0);
}

TEST(SweepFigures, TracksUseTheArrowColours) {
  const SweepResult r = Synthetic();
  plot::Figure f;
  f.width_px = 360, f.height_px = 320;
  f.panels = {TracksPanel(r, SweepSet::kSlice, "")};
  const fs::path out = hrlq::testing::TempDir() / "hrlq_sweep_tracks.png";
  const plot::PanelPlacement pl = plot::SaveFigure(f, out)[0];
  ImageProbe img(out);
  // The track of command (1, 0) ends 1 m to the right (left = -1): page (1, 0).
  const plot::Color c = plot::LatentColor(1, 0);
  EXPECT_GT(img.Count(c, 50, pl.ColumnOf(0.8) - 3, pl.RowOf(0) - 3, pl.ColumnOf(0.8) + 4, pl.RowOf(0) + 4), 2);
  EXPECT_GE(img.HueSectors(12, pl.left_px, pl.top_px, pl.right_px, pl.bottom_px), 5);
}

}  // namespace
}  // namespace hrlq::latent
