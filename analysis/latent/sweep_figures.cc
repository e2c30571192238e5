#include "latent/sweep_figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hrlq::latent {
namespace {

std::vector<const SweepPoint*> PointsOf(const SweepResult& r, SweepSet set) {
  std::vector<const SweepPoint*> out;
  for (const SweepPoint& p : r.points)
    if (p.set == set) out.push_back(&p);
  return out;
}

std::string AxisName(const SweepResult& r, SweepSet set, int which) {
  if (set == SweepSet::kCube) return fmt::format("principal direction {} of displacement", which + 1);
  return fmt::format("latent {}", r.axes[which]);
}

}  // namespace

plot::Panel ArrowFieldPanel(const SweepResult& r, SweepSet set, const std::string& title) {
  plot::Panel p;
  p.title = title;
  // k = 1 (the expert's steering input): one row of commands along x, and no
  // second axis to name or number.
  const bool one_d = r.latent_dim == 1 && set == SweepSet::kSlice;
  p.x_label = one_d ? "steering input (-1 left, +1 right)" : AxisName(r, set, 0);
  p.y_label = one_d ? "" : AxisName(r, set, 1);
  p.y_ticks = !one_d;
  p.equal_aspect = true;
  p.legend = plot::LegendPosition::kNone;
  const auto pts = PointsOf(r, set);
  double umin = -1, umax = 1, vmin = -1, vmax = 1;
  for (const SweepPoint* q : pts)
    umin = std::min(umin, q->u), umax = std::max(umax, q->u), vmin = std::min(vmin, q->v), vmax = std::max(vmax, q->v);
  // The longest arrow spans about one lattice spacing (a row of commands: a
  // quarter of its width, so that arrows overlap their neighbours but keep
  // a readable length).
  const int n = std::max(2, static_cast<int>(std::lround(std::sqrt(static_cast<double>(pts.size())))));
  const double spacing = one_d ? 0.25 * (umax - umin) : (umax - umin) / (n - 1);
  double longest = 0;
  for (const SweepPoint* q : pts) longest = std::max(longest, std::hypot(q->forward_m, q->left_m));
  const double scale = longest > 0 ? 0.95 * spacing / longest : 0;
  const double pad = 0.6 * spacing;
  p.x_range = plot::AxisRange{umin - pad, umax + pad};
  p.y_range = one_d ? plot::AxisRange{-1.2 * pad, 1.2 * pad} : plot::AxisRange{vmin - pad, vmax + pad};
  plot::Markers fallen;
  fallen.shape = plot::MarkerShape::kCross;
  fallen.color = plot::kGrey;
  for (const SweepPoint* q : pts) {
    if (q->fell_fraction >= 0.5) {
      fallen.x.push_back(q->u), fallen.y.push_back(q->v);
      continue;
    }
    // Start heading up: forward is +y on the page, left is -x.
    const double dx = -q->left_m * scale, dy = q->forward_m * scale;
    plot::Arrow a;
    a.x0 = q->u - 0.5 * dx, a.y0 = q->v - 0.5 * dy;  // centred on the command
    a.x1 = q->u + 0.5 * dx, a.y1 = q->v + 0.5 * dy;
    a.color = plot::LatentColor(std::clamp(q->u, -1.0, 1.0), std::clamp(q->v, -1.0, 1.0));
    a.width = 2.0;
    // A row's commands are closer than its arrows are long: heads of at most
    // about half the commands' spacing, so that neighbours' heads stay apart.
    a.head_fraction = one_d ? 0.15 : 0.35;
    a.min_head =
        one_d ? 0.45 * (umax - umin) / std::max<double>(1, static_cast<double>(pts.size()) - 1) : 0.12 * spacing;
    p.Add(a);
  }
  // The arrows' length scale, below the commands: a round length walked, as
  // long as the arrows draw it, and the episode it was walked in.
  if (scale > 0) {
    double bar_m = 0.1;
    for (double c : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0})
      if (c <= 0.6 * longest) bar_m = c;
    const double y = p.y_range->min - 0.35 * spacing;
    p.y_range->min -= 0.7 * spacing;
    plot::Arrow bar;
    bar.x0 = umin, bar.y0 = y, bar.x1 = umin + bar_m * scale, bar.y1 = y;
    bar.color = plot::kBlack;
    bar.width = 2.0;
    bar.head_fraction = 0.25;
    p.Add(bar);
    plot::Text t;
    t.x = bar.x1 + 0.15 * spacing, t.y = y;
    t.text = r.episode_s > 0 ? fmt::format("{:g} m walked in {:g} s ({} steps)", bar_m, r.episode_s, r.steps)
                             : fmt::format("{:g} m walked", bar_m);
    t.size = 0.9;
    p.Add(t);
  }
  if (!fallen.x.empty()) {
    fallen.label = "fell";
    p.legend = plot::LegendPosition::kOutsideRight;
    p.Add(fallen);
  }
  return p;
}

plot::Panel TracksPanel(const SweepResult& r, SweepSet set, const std::string& title) {
  plot::Panel p;
  p.title = title;
  // Tracks in the start frame, the start heading up the page: a track that
  // turns left runs to negative x.
  p.x_label = "sideways from the start heading (m; + right, - left)";
  p.y_label = "ahead of the start (m)";
  p.equal_aspect = true;
  p.grid = true;
  p.legend = plot::LegendPosition::kNone;
  for (const SweepPoint* q : PointsOf(r, set)) {
    const plot::Color c = plot::LatentColor(std::clamp(q->u, -1.0, 1.0), std::clamp(q->v, -1.0, 1.0));
    for (const auto& track : q->tracks) {
      plot::Line l;
      l.color = c.WithAlpha(q->tracks.size() > 1 ? 0.7 : 1.0);
      l.width = 1.5;
      for (const auto& xy : track) l.x.push_back(-xy.y()), l.y.push_back(xy.x());
      p.Add(l);
    }
  }
  // A square view (tracks mostly go ahead; a narrow panel hides the turns).
  const plot::AxisRange xr = plot::ResolvedXRange(p), yr = plot::ResolvedYRange(p);
  const double half = 0.5 * std::max(xr.max - xr.min, yr.max - yr.min);
  const double xc = 0.5 * (xr.min + xr.max), yc = 0.5 * (yr.min + yr.max);
  p.x_range = plot::AxisRange{xc - half, xc + half};
  p.y_range = plot::AxisRange{yc - half, yc + half};
  plot::Markers start;
  start.x = {0};
  start.y = {0};
  start.shape = plot::MarkerShape::kTriangle;
  start.color = plot::kBlack;
  start.size = 1.2;
  p.Add(start);
  return p;
}

plot::Figure SweepFigure(const SweepResult& r, SweepSet set, const std::string& title) {
  plot::Figure f;
  f.cols = 2;
  f.width_px = 1100, f.height_px = 520;
  f.title = title;
  f.panels = {ArrowFieldPanel(r, set,
                              (set == SweepSet::kSlice ? std::string("where each command goes")
                                                       : std::string("where each command goes (cube sample)")) +
                                  (r.episode_s > 0 ? fmt::format(" in {:g} s", r.episode_s) : std::string())),
              TracksPanel(r, set,
                          r.episode_s > 0 ? fmt::format("tracks over {:g} s, same colours", r.episode_s)
                                          : std::string("tracks, same colours"))};
  return f;
}

}  // namespace hrlq::latent
