#include "figures/repertoire_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hrlq::figures {

plot::Panel RepertoirePanel(const std::vector<RepertoireRow>& rows, const std::vector<PathDemand>& paths,
                            const std::string& title) {
  plot::Panel p;
  p.title = title;
  p.x_label = "curvature walked under a fixed command (1/m; + left, - right)";
  p.y_label = "";
  p.grid = true;
  p.y_ticks = false;
  p.legend = plot::LegendPosition::kBelow;
  const int n = static_cast<int>(rows.size());
  double lo = 0, hi = 0;
  for (const auto& r : rows) {
    if (r.commands.steady.empty()) continue;
    lo = std::min(lo, r.commands.min_per_m);
    hi = std::max(hi, r.commands.max_per_m);
  }
  for (const auto& d : paths) {
    for (double k : {d.demand.left_curvature_per_m, -d.demand.right_curvature_per_m})
      if (std::isfinite(k)) lo = std::min(lo, k), hi = std::max(hi, k);
  }
  const double margin = 0.08 * std::max(hi - lo, 0.2);
  p.x_range = plot::AxisRange{lo - margin, hi + margin};
  p.y_range = plot::AxisRange{-0.5, n + 0.2};
  // Each path's demand: a line at -right and at +left, one colour per path
  // (a side that needs no turn draws none).
  for (size_t i = 0; i < paths.size(); ++i) {
    const plot::Color c = plot::PaletteColor(static_cast<int>(i));
    const TurnDemand& d = paths[i].demand;
    bool labelled = false;
    for (const auto& [k, side] :
         {std::pair{-d.right_curvature_per_m, "right"}, std::pair{d.left_curvature_per_m, "left"}}) {
      if (!std::isfinite(k) || k == 0) continue;
      plot::RefLine l;
      l.value = k;
      l.horizontal = false;
      l.color = c;
      l.width = 2.0;
      l.style = plot::LineStyle::kDashed;
      if (!labelled)
        l.label = fmt::format("{} needs right {:.2f}, left {:.2f}", paths[i].name, d.right_curvature_per_m,
                              d.left_curvature_per_m);
      labelled = true;
      p.Add(l);
      (void)side;
    }
  }
  plot::RefLine zero;
  zero.value = 0;
  zero.horizontal = false;
  zero.color = plot::kBlack;
  zero.width = 1.0;
  zero.style = plot::LineStyle::kSolid;
  p.Add(zero);
  // Rows: the range as a grey bar, each command a dot, the label above.
  for (int i = 0; i < n; ++i) {
    const RepertoireRow& r = rows[static_cast<size_t>(i)];
    const double y = n - 1 - i;
    plot::Text t;
    t.x = lo - margin * 0.9;
    t.y = y + 0.3;
    t.text = fmt::format("{} ({} commands, {} fall)", r.label, r.commands.steady.size(), r.commands.fallen);
    t.size = 0.8;
    p.Add(t);
    if (r.commands.steady.empty()) continue;
    plot::Line bar;
    bar.x = {r.commands.min_per_m, r.commands.max_per_m};
    bar.y = {y, y};
    bar.color = plot::kGrey;
    bar.width = 6.0;
    p.Add(bar);
    plot::Markers m;
    for (const auto& c : r.commands.steady) {
      m.x.push_back(c.curvature_per_m);
      m.y.push_back(y);
    }
    m.color = plot::kBlack;
    m.size = 0.5;
    p.Add(m);
  }
  return p;
}

}  // namespace hrlq::figures
