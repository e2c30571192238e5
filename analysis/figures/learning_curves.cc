#include "figures/learning_curves.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/csv.h"
#include "core/error.h"
#include "task/path.h"

namespace hrlq::figures {

std::vector<CurveSeries> ReadCurvesCsv(const std::filesystem::path& file) {
  const CsvTable t =
      ReadNumericCsv(file, {"method", "stage", "env_steps", "mean_eval_return", "se_eval_return", "n_seeds"},
                     {"se_eval_return", "mean_eval_progress"}, {"method", "stage"});
  if (t.rows.empty()) throw InputError(file.string(), 0, "", "no rows");
  const size_t c_steps = t.Column("env_steps"), c_mean = t.Column("mean_eval_return"),
               c_se = t.Column("se_eval_return"), c_n = t.Column("n_seeds");
  const bool has_held = std::find(t.header.begin(), t.header.end(), "n_held_at_goal") != t.header.end();
  const size_t c_held = has_held ? t.Column("n_held_at_goal") : 0;
  std::vector<CurveSeries> out;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& stage = t.Text(r, "stage");
    if (out.empty() || out.back().stage != stage) {
      for (const CurveSeries& s : out)
        if (s.stage == stage)
          throw InputError(file.string(), t.line_of_row[r], "stage",
                           fmt::format("rows of stage {} are not together", stage));
      out.push_back(CurveSeries{t.Text(r, "method"), stage, {}, {}, {}, 0});
    }
    CurveSeries& s = out.back();
    const double steps = t.rows[r][c_steps];
    if (!s.env_steps.empty() && steps <= s.env_steps.back())
      throw InputError(file.string(), t.line_of_row[r], "env_steps", "env steps must increase within a stage");
    s.env_steps.push_back(steps);
    s.mean_return_m.push_back(t.rows[r][c_mean]);
    const double se = t.rows[r][c_se];
    s.se_return_m.push_back(std::isnan(se) ? 0.0 : se);  // one seed: no band
    s.n_seeds = std::max(s.n_seeds, static_cast<int>(t.rows[r][c_n]));
    if (has_held) {
      const double held = t.rows[r][c_held];
      if (!(held >= 0 && held <= t.rows[r][c_n] && held == std::floor(held)))
        throw InputError(file.string(), t.line_of_row[r], "n_held_at_goal",
                         fmt::format("{} is not a count of at most n_seeds ({})", held, t.rows[r][c_n]));
      s.held_at_goal.push_back(static_cast<int>(held));
    }
  }
  return out;
}

double GoalReturnM(const Path& path) { return (path.start().xy - path.goal()).norm() - path.goal_radius_m(); }

plot::Color MethodColor(const std::string& method) {
  if (method == "flat") return plot::PaletteColor(1);    // vermillion
  if (method == "expert") return plot::PaletteColor(2);  // bluish green
  if (method == "latent") return plot::PaletteColor(0);  // blue
  return plot::PaletteColor(3);
}

plot::Panel LearningCurvePanel(const std::vector<CurveSeries>& series, const CurvePanelOptions& o) {
  plot::Panel p;
  p.title = o.title;
  p.x_label = o.millions ? "training env steps (millions)" : "training env steps";
  p.y_label = "eval return (m)";
  p.grid = true;
  p.legend = plot::LegendPosition::kBest;
  const double scale = o.millions ? 1e-6 : 1.0;
  // A method with several stages on the panel: its first stage in the
  // method's colour, each further one in a colour of its own, dashed, and
  // every one of them labelled with its stage.
  std::map<std::string, int> per_method;
  for (const CurveSeries& s : series) ++per_method[s.method];
  std::vector<plot::Color> colors;
  std::vector<bool> repeat;
  std::map<std::string, int> seen;
  int extra = 0;
  for (const CurveSeries& s : series) {
    const bool first = seen[s.method]++ == 0;
    colors.push_back(first ? MethodColor(s.method) : plot::PaletteColor(3 + extra++));
    repeat.push_back(!first);
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const CurveSeries& s = series[k];
    plot::Band band;
    const plot::Color c = colors[k];
    band.color = c.WithAlpha(0.25);
    for (size_t i = 0; i < s.env_steps.size(); ++i) {
      band.x.push_back(s.env_steps[i] * scale);
      band.lower.push_back(s.mean_return_m[i] - s.se_return_m[i]);
      band.upper.push_back(s.mean_return_m[i] + s.se_return_m[i]);
    }
    p.Add(band);
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const CurveSeries& s = series[k];
    plot::Line line;
    line.color = colors[k];
    line.width = 2.0;
    if (repeat[k]) line.style = plot::LineStyle::kDashed;
    // The stage names what was trained (a transfer is not a run from
    // scratch); the method too where the stage's name does not say it.
    const std::string seeds = fmt::format("{} seed{}", s.n_seeds, s.n_seeds == 1 ? "" : "s");
    line.label = s.stage.empty() || s.stage == s.method        ? fmt::format("{} ({})", s.method, seeds)
                 : s.stage.find(s.method) != std::string::npos ? fmt::format("{} ({})", s.stage, seeds)
                                                               : fmt::format("{} ({}, {})", s.stage, s.method, seeds);
    for (size_t i = 0; i < s.env_steps.size(); ++i) {
      line.x.push_back(s.env_steps[i] * scale);
      line.y.push_back(s.mean_return_m[i]);
    }
    // A curve of one evaluation (a run of one iteration) is a point: drawn
    // as a dot, since a line through one point shows nothing.
    if (line.x.size() == 1) {
      plot::Markers dot;
      dot.x = line.x, dot.y = line.y;
      dot.color = line.color;
      p.Add(dot);
    }
    p.Add(line);
  }
  // Where a seed stops at the goal: the held count goes up.
  bool labelled = false;
  for (size_t k = 0; k < series.size(); ++k) {
    const CurveSeries& s = series[k];
    plot::Markers stops;
    stops.shape = plot::MarkerShape::kDiamond;
    stops.color = plot::kBlack;  // on its method's curve; black stands out on every colour
    stops.size = 1.2;
    for (size_t i = 0; i < s.held_at_goal.size(); ++i)
      if (s.held_at_goal[i] > (i == 0 ? 0 : s.held_at_goal[i - 1])) {
        stops.x.push_back(s.env_steps[i] * scale);
        stops.y.push_back(s.mean_return_m[i]);
      }
    if (stops.x.empty()) continue;
    if (!labelled) stops.label = "a seed stops at the goal (held after)";
    labelled = true;
    p.Add(stops);
  }
  if (o.goal_return_m) {
    plot::RefLine goal;
    goal.value = *o.goal_return_m;
    goal.color = plot::kBlack;
    goal.label = fmt::format("goal reached ({:.2f} m)", *o.goal_return_m);
    p.Add(goal);
  }
  return p;
}

}  // namespace hrlq::figures
