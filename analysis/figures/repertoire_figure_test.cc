#include "figures/repertoire_figure.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <filesystem>
#include <fstream>

#include "testing/image_probe.h"

namespace hrlq::figures {
namespace {

// One row per sweep (a bar over its range and a dot per command, its label
// with the counts), and per path a dashed line at -right and +left demand
// (none for a side that needs no turn).
TEST(RepertoireFigure, RowsAndDemandLines) {
  RepertoireRow a{"a", {}}, b{"b", {}};
  a.commands.steady = {{-0.2, 0.3}, {0.1, 0.3}, {0.5, 0.3}};
  a.commands.min_per_m = -0.2, a.commands.max_per_m = 0.5;
  b.commands.fallen = 4;  // every command fell: a label, no bar
  TurnDemand both, left_only;
  both.right_curvature_per_m = 0.38, both.left_curvature_per_m = 0.2;
  left_only.right_curvature_per_m = 0, left_only.left_curvature_per_m = 0.46;
  const plot::Panel p = RepertoirePanel({a, b}, {{"p2", both}, {"p1", left_only}}, "t");
  int markers = 0, bars = 0, texts = 0;
  std::vector<double> vertical;
  for (const auto& e : p.elements) {
    if (const auto* m = std::get_if<plot::Markers>(&e)) markers += static_cast<int>(m->x.size());
    if (std::holds_alternative<plot::Line>(e)) ++bars;
    if (const auto* t = std::get_if<plot::Text>(&e)) {
      ++texts;
      EXPECT_TRUE(t->text == "a (3 commands, 0 fall)" || t->text == "b (0 commands, 4 fall)") << t->text;
    }
    if (const auto* r = std::get_if<plot::RefLine>(&e); r && !r->horizontal && r->value != 0)
      vertical.push_back(r->value);
  }
  EXPECT_EQ(markers, 3);
  EXPECT_EQ(bars, 1);
  EXPECT_EQ(texts, 2);
  EXPECT_EQ(vertical, (std::vector<double>{-0.38, 0.2, 0.46}));
  // Every demand line and dot lies inside the x range.
  EXPECT_LT(p.x_range->min, -0.38);
  EXPECT_GT(p.x_range->max, 0.5);
  EXPECT_FALSE(p.y_ticks);
  const auto out = testing::TempDir() / "repertoire_figure_test.png";
  plot::Figure f;
  f.panels.push_back(p);
  plot::SaveFigure(f, out);
  EXPECT_TRUE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace hrlq::figures
