#include "replay/replay_figures.h"

#include <fmt/format.h>

#include <algorithm>

#include "figures/path_figure.h"

namespace hrlq::replay {

namespace {
const plot::Color kSimColor{120, 150, 200};
const plot::Color kIdentifiedColor{150, 90, 200};
bool Synthetic(const std::vector<SegmentResult>& segments) {
  return std::any_of(segments.begin(), segments.end(), [](const SegmentResult& s) { return s.Synthetic(); });
}
std::string SyntheticPrefix(const std::vector<SegmentResult>& segments) {
  return Synthetic(segments) ? "SYNTHETIC (emulated robot): " : "";
}
}  // namespace

plot::Figure HardwareFigure(const std::vector<SegmentResult>& segments, const Path& path, int w, int h) {
  std::vector<figures::RolloutTrace> traces;
  bool sim_labelled = false;
  // Simulated runs first, so the real ones are drawn on top.
  bool identified_labelled = false;
  for (const auto& s : segments) {
    for (const auto& sim : s.sims) {
      figures::RolloutTrace t;
      for (const auto& ts : sim.trajectory) t.xy.push_back(ts.base.head<2>());
      t.color = kSimColor;
      if (!sim_labelled) t.label = s.identified_sims.empty() ? "simulated" : "simulated, nominal";
      sim_labelled = true;
      traces.push_back(std::move(t));
    }
    for (const auto& sim : s.identified_sims) {
      figures::RolloutTrace t;
      for (const auto& ts : sim.trajectory) t.xy.push_back(ts.base.head<2>());
      t.color = kIdentifiedColor;
      if (!identified_labelled) t.label = "simulated, identified";
      identified_labelled = true;
      traces.push_back(std::move(t));
    }
  }
  int real_index = 0;
  for (const auto& s : segments)
    for (const auto& r : s.real) {
      figures::RolloutTrace t;
      for (const auto& p : r.track.poses) t.xy.push_back(p.position.head<2>());
      for (const auto& d : r.decisions) t.decisions.push_back({d.x_m, d.y_m});
      t.color = figures::TraceColor(real_index);
      t.label = fmt::format("real: {} ({})", s.name, real_index);
      ++real_index;
      traces.push_back(std::move(t));
    }
  figures::PathPanelOptions o;
  o.title = fmt::format("{}{}: real (motion capture, dots: high-level decisions) and simulated runs",
                        SyntheticPrefix(segments), path.name());
  figures::PathPanelOptions po = o;
  po.trace_width = 2.0;
  plot::Figure f;
  f.width_px = w;
  f.height_px = h;
  f.panels = {figures::PathPanel(path, traces, po)};
  // Thinner simulated lines: PathPanel draws every trace at one width, so
  // set the simulated ones after.
  for (auto& e : f.panels[0].elements)
    if (auto* l = std::get_if<plot::Line>(&e);
        l &&
        ((l->color.r == kSimColor.r && l->color.g == kSimColor.g && l->color.b == kSimColor.b) ||
         (l->color.r == kIdentifiedColor.r && l->color.g == kIdentifiedColor.g && l->color.b == kIdentifiedColor.b)))
      l->width = 1.0;
  return f;
}

plot::Figure TimelineFigure(const std::vector<SegmentResult>& segments, int command_dim, int w, int h) {
  plot::Figure f;
  f.width_px = w;
  f.height_px = h;
  f.title = SyntheticPrefix(segments) + "High-level decisions (real: reconstructed; simulated: their own)";
  double t_max = 0;  // one time axis for every panel
  auto add_panel = [&](const std::string& title, const std::vector<HighLevelRecord>& decisions, double t_end) {
    t_max = std::max(t_max, t_end);
    plot::Panel p;
    p.title = title;
    p.x_label = "time (s)";
    p.y_label = "command";
    p.y_range = plot::AxisRange{-1.1, 1.1};
    p.legend = plot::LegendPosition::kOutsideRight;
    for (int k = 0; k < command_dim; ++k) {
      plot::Line l;
      l.color = plot::PaletteColor(k);
      l.width = 2;
      l.label = fmt::format("l_{}", k);
      plot::Markers m;
      m.color = l.color;
      m.size = 0.8;
      for (size_t i = 0; i < decisions.size(); ++i) {
        const double t0 = decisions[i].t_s;
        const double t1 = i + 1 < decisions.size() ? decisions[i + 1].t_s : std::max(t0, t_end);
        const double v = decisions[i].command[k];
        l.x.insert(l.x.end(), {t0, t1});
        l.y.insert(l.y.end(), {v, v});
        m.x.push_back(t0);
        m.y.push_back(v);
      }
      p.Add(std::move(l));
      p.Add(std::move(m));
    }
    f.panels.push_back(std::move(p));
  };
  for (const auto& s : segments)
    for (const auto& r : s.real) {
      if (f.panels.size() >= 4) break;
      add_panel(fmt::format("segment {}, {}", s.name, r.name), r.decisions, r.track.t_s.back());
    }
  // The first segment's first simulated run of each simulation, for the
  // decisions' timing against the real ones.
  if (!segments.empty() && !f.panels.empty()) {
    const SegmentResult& s = segments.front();
    for (const bool identified : {false, true}) {
      const auto& sims = identified ? s.identified_sims : s.sims;
      if (sims.empty() || sims[0].decisions.empty()) continue;
      add_panel(fmt::format("segment {}, simulated run 0{}", s.name,
                            identified                  ? " (identified)"
                            : s.identified_sims.empty() ? ""
                                                        : " (nominal)"),
                sims[0].decisions, sims[0].duration_s);
    }
  }
  if (f.panels.empty()) {
    plot::Panel p;
    p.title = "no real runs";
    f.panels.push_back(p);
  }
  if (t_max > 0)
    for (auto& p : f.panels) p.x_range = plot::AxisRange{-0.02 * t_max, 1.02 * t_max};
  f.rows = static_cast<int>(f.panels.size());
  f.height_px = std::max(h, 200 * f.rows + 60);  // at least 200 px a panel
  return f;
}

plot::Figure MotorFigure(const SegmentResult& s, int w, int h, double window_s) {
  plot::Figure f;
  f.width_px = w;
  f.height_px = h;
  f.rows = 2;
  f.cols = 4;
  f.title = fmt::format("{}Motor angles, segment {}, first {:g} s: real (robot log) and simulated",
                        s.Synthetic() ? "SYNTHETIC (emulated robot): " : "", s.name, window_s);
  for (int m = 0; m < 8; ++m) {
    plot::Panel p;
    p.title = fmt::format("motor {}", m);
    p.x_label = "time (s)";
    p.y_label = m % 4 == 0 ? "angle (rad)" : "";
    p.legend = m == 0 ? plot::LegendPosition::kBest : plot::LegendPosition::kNone;
    // The first simulated run of each simulation.
    for (const bool identified : {false, true}) {
      const auto& sims = identified ? s.identified_sims : s.sims;
      if (sims.empty()) continue;
      plot::Line l;
      l.color = identified ? kIdentifiedColor : kSimColor;
      l.width = 1.5;
      l.label = identified ? "simulated, identified" : s.identified_sims.empty() ? "simulated" : "simulated, nominal";
      for (const auto& ts : sims[0].trajectory) {
        if (ts.t_s > window_s) break;
        l.x.push_back(ts.t_s);
        l.y.push_back(ts.motor_angle[m]);
      }
      p.Add(std::move(l));
    }
    if (!s.real.empty()) {
      // Valid steps only; a gap (communication drop) breaks the line.
      plot::Line l;
      l.color = figures::TraceColor(0);
      l.width = 1.5;
      l.label = "real";
      const auto& steps = s.real[0].robot.steps;
      for (size_t i = 0; i < steps.size() && steps[i].t_s <= window_s; ++i) {
        if (!steps[i].valid) {
          if (!l.x.empty()) {
            p.Add(l);
            l.x.clear();
            l.y.clear();
            l.label.clear();
          }
          continue;
        }
        l.x.push_back(steps[i].t_s);
        l.y.push_back(steps[i].angle[m]);
      }
      if (!l.x.empty()) p.Add(std::move(l));
    }
    f.panels.push_back(std::move(p));
  }
  return f;
}

std::vector<std::filesystem::path> WriteReplayFigures(const std::vector<SegmentResult>& segments, const Path& path,
                                                      int command_dim, const std::filesystem::path& dir, bool pdf) {
  std::vector<std::string> ext = {".png"};
  if (pdf) ext.push_back(".pdf");
  std::vector<std::filesystem::path> out;
  auto add = [&](const plot::Figure& f, const char* stem) {
    for (const auto& p : plot::SaveFigureAs(f, dir / stem, ext)) out.push_back(p);
  };
  add(HardwareFigure(segments, path), "hardware");
  if (command_dim > 0) add(TimelineFigure(segments, command_dim), "timeline");
  if (!segments.empty()) add(MotorFigure(segments[0]), "motors");
  return out;
}

}  // namespace hrlq::replay
