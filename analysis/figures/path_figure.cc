#include "figures/path_figure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace hrlq::figures {

RolloutTrace TraceFromSamples(const std::vector<TrajectorySample>& samples, std::string label) {
  RolloutTrace t;
  t.label = std::move(label);
  t.xy.reserve(samples.size());
  for (const TrajectorySample& s : samples) {
    t.xy.push_back(s.com);
    if (s.decided) t.decisions.push_back(s.com);
  }
  return t;
}

RolloutTrace TraceFromTrajectory(const TrajectoryCsv& trajectory, std::string label) {
  return TraceFromSamples(trajectory.samples, std::move(label));
}

plot::Color TraceColor(int index) {
  static constexpr std::array<plot::Color, 8> kBright = {
      plot::Color{255, 150, 30}, plot::Color{80, 190, 255}, plot::Color{240, 90, 200},  plot::Color{130, 230, 80},
      plot::Color{255, 230, 60}, plot::Color{255, 90, 80},  plot::Color{170, 140, 255}, plot::Color{60, 230, 210}};
  const int n = static_cast<int>(kBright.size());
  return kBright[((index % n) + n) % n];
}

plot::Panel PathPanel(const Path& path, const std::vector<RolloutTrace>& traces, const PathPanelOptions& o) {
  plot::Panel p;
  p.title = o.title.empty() ? path.name() : o.title;
  p.x_label = "x (m)";
  p.y_label = "y (m)";
  p.equal_aspect = true;
  p.legend = o.legend;
  p.background = o.outside;

  const std::vector<Eigen::Vector2d> outline = path.RegionOutline();
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  auto grow = [&](const Eigen::Vector2d& q) {
    xmin = std::min(xmin, q.x()), xmax = std::max(xmax, q.x());
    ymin = std::min(ymin, q.y()), ymax = std::max(ymax, q.y());
  };
  for (const auto& q : outline) grow(q);
  // The goal disc whole (it may reach past the region's end).
  const double gr = path.goal_radius_m();
  grow(path.goal() - Eigen::Vector2d(gr, gr));
  grow(path.goal() + Eigen::Vector2d(gr, gr));
  for (const RolloutTrace& t : traces)
    for (const auto& q : t.xy) grow(q);
  p.x_range = plot::AxisRange{xmin - o.margin_m, xmax + o.margin_m};
  p.y_range = plot::AxisRange{ymin - o.margin_m, ymax + o.margin_m};

  plot::Polygon region;
  region.fill = o.region;
  region.label = "allowed region";
  for (const auto& q : outline) region.x.push_back(q.x()), region.y.push_back(q.y());
  p.Add(region);

  plot::Line centre;
  centre.color = o.centreline;
  centre.width = 1.0;
  centre.style = plot::LineStyle::kDashed;
  for (const auto& q : path.samples()) centre.x.push_back(q.x()), centre.y.push_back(q.y());
  p.Add(centre);

  // The goal disc (where the goal counts as reached), outlined.
  plot::Polygon goal;
  goal.fill = o.goal.WithAlpha(0.35);
  goal.edge = o.goal;
  goal.edge_width = 1.5;
  goal.label = "goal";
  for (int i = 0; i < 48; ++i) {
    const double a = 2 * std::numbers::pi * i / 48;
    goal.x.push_back(path.goal().x() + path.goal_radius_m() * std::cos(a));
    goal.y.push_back(path.goal().y() + path.goal_radius_m() * std::sin(a));
  }
  p.Add(goal);

  for (size_t i = 0; i < traces.size(); ++i) {
    const RolloutTrace& t = traces[i];
    const plot::Color c = t.color.value_or(TraceColor(static_cast<int>(i)));
    plot::Line l;
    l.color = c;
    l.width = o.trace_width;
    l.label = t.label;
    for (const auto& q : t.xy) l.x.push_back(q.x()), l.y.push_back(q.y());
    p.Add(l);
  }
  // Decision dots above every trace, so that none hides another's.
  bool labelled = false;
  for (size_t i = 0; i < traces.size() && o.decision_dot_size > 0; ++i) {
    const RolloutTrace& t = traces[i];
    if (t.decisions.empty()) continue;
    const plot::Color c = t.color.value_or(TraceColor(static_cast<int>(i)));
    plot::Markers rim, dot;
    rim.color = plot::kWhite;
    rim.size = 1.45 * o.decision_dot_size;
    dot.color = c;
    dot.size = o.decision_dot_size;
    for (const auto& q : t.decisions) {
      rim.x.push_back(q.x()), rim.y.push_back(q.y());
      dot.x.push_back(q.x()), dot.y.push_back(q.y());
    }
    // One legend entry for the dots; with several traces each dot takes its
    // trace's colour (a label saying so made legends too wide to fit).
    if (!labelled) dot.label = "high-level decision", labelled = true;
    p.Add(rim);
    p.Add(dot);
  }

  plot::Markers start;
  start.x = {path.start().xy.x()};
  start.y = {path.start().xy.y()};
  start.color = o.start;
  start.shape = plot::MarkerShape::kTriangle;
  start.size = 1.4;
  start.label = "start";
  p.Add(start);
  return p;
}

}  // namespace hrlq::figures
