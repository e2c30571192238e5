#include "figures/timeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace hrlq::figures {

std::vector<double> CurvatureAlong(const TrajectoryCsv& tr, const Path& path) {
  const std::vector<double>& kappa = path.sample_curvature();
  std::vector<double> out;
  out.reserve(tr.samples.size());
  for (const TrajectorySample& s : tr.samples) {
    const PathProjection p = path.Project(s.com);
    // The segment's curvature: the mean of its two end samples'.
    const double k = 0.5 * (std::abs(kappa[p.segment]) + std::abs(kappa[p.segment + 1]));
    out.push_back(k);
  }
  return out;
}

std::vector<DecisionSpan> DecisionSpans(const TrajectoryCsv& tr, const Path& path) {
  const std::vector<double> kappa = CurvatureAlong(tr, path);
  std::vector<size_t> rows;
  for (size_t i = 0; i < tr.samples.size(); ++i)
    if (tr.samples[i].decided) rows.push_back(i);
  if (rows.empty())
    throw InputError(tr.source, 0, "decided",
                     "no high-level decisions (a flat or expert policy, or a trajectory without a high level)");
  std::vector<DecisionSpan> spans;
  for (size_t d = 0; d < rows.size(); ++d) {
    const size_t a = rows[d];
    const size_t b = d + 1 < rows.size() ? rows[d + 1] : tr.samples.size() - 1;
    const TrajectorySample& s = tr.samples[a];
    DecisionSpan span;
    span.step = s.step;
    span.t_s = s.t_s;
    span.end_t_s = tr.samples[b].t_s;
    span.duration_steps = s.duration_steps;
    span.command = s.command;
    double sum = 0;
    const size_t last = std::max(a, b > a ? b - 1 : a);
    for (size_t i = a; i <= last; ++i) sum += kappa[i];
    span.mean_abs_curvature_per_m = sum / static_cast<double>(last - a + 1);
    span.s_start_m = path.Project(s.com).s_m;
    span.s_end_m = path.Project(tr.samples[b].com).s_m;
    spans.push_back(std::move(span));
  }
  return spans;
}

namespace {
std::vector<double> Ranks(const std::vector<double>& x) {
  std::vector<size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&x](size_t i, size_t j) { return x[i] < x[j]; });
  std::vector<double> r(x.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && x[idx[j + 1]] == x[idx[i]]) ++j;
    const double avg = 0.5 * (static_cast<double>(i) + static_cast<double>(j)) + 1.0;
    for (size_t k = i; k <= j; ++k) r[idx[k]] = avg;
    i = j + 1;
  }
  return r;
}
}  // namespace

double SpearmanRho(const std::vector<double>& a, const std::vector<double>& b) {
  HRLQ_CHECK(a.size() == b.size(), "sizes differ");
  const size_t n = a.size();
  if (n < 3) return std::nan("");
  const std::vector<double> ra = Ranks(a), rb = Ranks(b);
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n, mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  if (saa == 0 || sbb == 0) return std::nan("");
  return sab / std::sqrt(saa * sbb);
}

double DurationCurvatureRho(const std::vector<DecisionSpan>& spans) {
  std::vector<double> d, k;
  for (const DecisionSpan& s : spans) {
    d.push_back(s.duration_steps);
    k.push_back(s.mean_abs_curvature_per_m);
  }
  return SpearmanRho(d, k);
}

plot::Figure TimelineFigure(const TrajectoryCsv& tr, const Path& path, const std::string& title) {
  const std::vector<DecisionSpan> spans = DecisionSpans(tr, path);
  const double rho = DurationCurvatureRho(spans);
  plot::Figure f;
  f.rows = 3;
  f.width_px = 900, f.height_px = 720;
  f.title = title;
  const double t_end = tr.samples.back().t_s;

  plot::Panel dur;
  dur.title = std::isnan(rho)
                  ? fmt::format("chosen durations ({} decisions; too few for a rank correlation)", spans.size())
                  : fmt::format("chosen durations (rank correlation with curvature {:+.2f})", rho);
  dur.y_label = "duration (steps)";
  dur.x_range = plot::AxisRange{0, t_end};
  dur.grid = true;
  dur.legend = plot::LegendPosition::kNone;
  plot::Markers dots;
  dots.color = plot::PaletteColor(0);
  for (const DecisionSpan& s : spans) {
    plot::Line l;
    l.x = {s.t_s, s.end_t_s};
    l.y = {static_cast<double>(s.duration_steps), static_cast<double>(s.duration_steps)};
    l.color = plot::PaletteColor(0);
    l.width = 3;
    dur.Add(l);
    dots.x.push_back(s.t_s), dots.y.push_back(s.duration_steps);
  }
  dur.Add(dots);
  dur.y_range = plot::AxisRange{0, 750};

  plot::Panel cmd;
  cmd.title = "latent command";
  cmd.y_label = "value";
  cmd.x_range = plot::AxisRange{0, t_end};
  cmd.y_range = plot::AxisRange{-1.1, 1.1};
  cmd.grid = true;
  cmd.legend = plot::LegendPosition::kOutsideRight;
  for (int i = 0; i < tr.command_dim; ++i) {
    plot::Line l;
    l.color = plot::PaletteColor(i);
    l.width = 2;
    l.label = fmt::format("latent {}", i);
    for (const DecisionSpan& s : spans) {
      l.x.insert(l.x.end(), {s.t_s, s.end_t_s});
      l.y.insert(l.y.end(), {s.command[i], s.command[i]});
    }
    cmd.Add(l);
  }

  plot::Panel curv;
  curv.title = "path curvature at the robot";
  curv.x_label = "time (s)";
  curv.y_label = "|curvature| (1/m)";
  curv.x_range = plot::AxisRange{0, t_end};
  curv.grid = true;
  curv.legend = plot::LegendPosition::kNone;
  plot::Line k;
  k.color = plot::kBlack;
  k.width = 1.5;
  const std::vector<double> kappa = CurvatureAlong(tr, path);
  for (size_t i = 0; i < tr.samples.size(); ++i) k.x.push_back(tr.samples[i].t_s), k.y.push_back(kappa[i]);
  for (const DecisionSpan& s : spans) {
    plot::RefLine r;
    r.horizontal = false;
    r.value = s.t_s;
    r.color = plot::PaletteColor(0).WithAlpha(0.6);
    for (plot::Panel* p : {&dur, &cmd, &curv}) p->Add(r);
  }
  curv.Add(k);
  for (plot::Panel* p : {&dur, &cmd, &curv}) p->right_margin_chars = 13.0;  // aligned time axes, room for the legend
  f.panels = {dur, cmd, curv};
  return f;
}

}  // namespace hrlq::figures
