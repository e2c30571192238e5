#include "compare/compare.h"

#include "figures/run_curves.h"
#include "study/aggregate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/csv.h"
#include "core/error.h"

namespace hrlq::compare {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The columns a reader needs: text ones (names), numbers (finite or NaN),
// and numbers that may also be infinite ("inf", as the aggregates write a
// seed that never reached the goal).
struct Columns {
  std::vector<std::string> text, numbers, extended;
};

struct Table {
  CsvTable t;
  double Get(size_t r, const std::string& column) const { return t.rows[r][t.Column(column)]; }
};

Table ReadTable(const fs::path& file, const Columns& c) {
  std::vector<std::string> required = c.text;
  required.insert(required.end(), c.numbers.begin(), c.numbers.end());
  required.insert(required.end(), c.extended.begin(), c.extended.end());
  const std::set<std::string> wanted(required.begin(), required.end());
  return {ReadNumericCsv(file, CsvSchema{required, c.numbers, c.extended, c.text,
                                         [&](const std::string& h) { return wanted.count(h) > 0; }, false})};
}

double NonNegativeCount(const Table& tb, size_t r, const std::string& column, bool nan_ok) {
  const double v = tb.Get(r, column);
  if (std::isnan(v) && nan_ok) return v;
  if (!(v >= 0) || v != std::floor(v) || std::isinf(v))
    throw InputError(tb.t.source, tb.t.line_of_row[r], column,
                     fmt::format("expected a count, got {}", FormatDouble(v)));
  return v;
}

std::string Num(double v) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "never" : "-inf";
  return fmt::format("{:.4g}", v);
}

// A steps ratio as ratios.csv means it: inf when only the latent stage never
// reached the goal, n/a when neither did.
std::string Ratio(double v) { return std::isnan(v) ? "n/a" : FormatDouble(v); }

std::string Fraction(double reached, double seeds) {
  if (std::isnan(reached)) return "n/a";
  return fmt::format("{}/{}", FormatDouble(reached), FormatDouble(seeds));
}

// Whether two values differ beyond their combined standard error. NaN se
// (one seed) counts as 0; two NaN values are the same, one NaN differs.
bool Beyond(double a, double se_a, double b, double se_b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) != std::isnan(b);
  const double sa = std::isnan(se_a) ? 0.0 : se_a, sb = std::isnan(se_b) ? 0.0 : se_b;
  return std::abs(a - b) > std::sqrt(sa * sa + sb * sb);
}

// The value of a step-function curve at `steps` (its last point at or before
// it); NaN before the first point.
double HoldAt(const figures::CurveSeries& c, double steps, const std::vector<double>& ys) {
  const auto it = std::upper_bound(c.env_steps.begin(), c.env_steps.end(), steps);
  if (it == c.env_steps.begin()) return kNaN;
  return ys[static_cast<size_t>(it - c.env_steps.begin()) - 1];
}

// " (final policy 2/5)" beside a reached count, when the file has it.
std::string FinalPolicies(const SummaryRow& s) {
  if (std::isnan(s.n_final_reached_goal)) return "";
  return fmt::format(" (final policy {}/{})", FormatDouble(s.n_final_reached_goal), FormatDouble(s.n_seeds));
}

}  // namespace

std::vector<SummaryRow> ReadSummaryCsv(const fs::path& file) {
  const Table tb =
      ReadTable(file, {{summary_csv::kPath, summary_csv::kMethod, summary_csv::kStage, summary_csv::kSetting},
                       {summary_csv::kNSeeds, summary_csv::kNReachedGoal, summary_csv::kFinalEvalReturnMean,
                        summary_csv::kFinalEvalReturnSe},
                       {summary_csv::kStepsToGoalMedian}});
  std::vector<SummaryRow> out;
  for (size_t r = 0; r < tb.t.rows.size(); ++r) {
    SummaryRow s;
    s.path = tb.t.Text(r, summary_csv::kPath);
    s.method = tb.t.Text(r, summary_csv::kMethod);
    s.stage = tb.t.Text(r, summary_csv::kStage);
    s.setting = tb.t.Text(r, summary_csv::kSetting);
    s.line = tb.t.line_of_row[r];
    if (s.stage.empty()) throw InputError(file.string(), s.line, summary_csv::kStage, "empty");
    for (const SummaryRow& o : out)
      if (o.stage == s.stage)
        throw InputError(file.string(), s.line, summary_csv::kStage,
                         fmt::format("stage {} appears twice (line {})", s.stage, o.line));
    s.n_seeds = NonNegativeCount(tb, r, summary_csv::kNSeeds, false);
    s.n_reached_goal = NonNegativeCount(tb, r, summary_csv::kNReachedGoal, true);
    if (s.n_reached_goal > s.n_seeds)
      throw InputError(
          file.string(), s.line, summary_csv::kNReachedGoal,
          fmt::format("{} seeds reached the goal of {}", FormatDouble(s.n_reached_goal), FormatDouble(s.n_seeds)));
    // Added later (files before it lack the column): NaN when absent.
    s.n_final_reached_goal = tb.t.HasColumn(summary_csv::kNFinalReachedGoal)
                                 ? NonNegativeCount(tb, r, summary_csv::kNFinalReachedGoal, true)
                                 : kNaN;
    if (s.n_final_reached_goal > s.n_seeds)
      throw InputError(file.string(), s.line, summary_csv::kNFinalReachedGoal,
                       fmt::format("{} final policies reached the goal of {}", FormatDouble(s.n_final_reached_goal),
                                   FormatDouble(s.n_seeds)));
    s.steps_to_goal_median = tb.Get(r, summary_csv::kStepsToGoalMedian);
    s.final_eval_return_mean = tb.Get(r, summary_csv::kFinalEvalReturnMean);
    s.final_eval_return_se = tb.Get(r, summary_csv::kFinalEvalReturnSe);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<RatioRow> ReadRatiosCsv(const fs::path& file) {
  const Table tb = ReadTable(
      file, {{ratios_csv::kPath, ratios_csv::kLatentStage, ratios_csv::kOtherStage, ratios_csv::kOtherMethod},
             {ratios_csv::kLatentReached, ratios_csv::kLatentSeeds, ratios_csv::kOtherReached, ratios_csv::kOtherSeeds},
             {ratios_csv::kStepsRatioOfMedians, ratios_csv::kStepsRatioMin, ratios_csv::kStepsRatioMax}});
  std::vector<RatioRow> out;
  for (size_t r = 0; r < tb.t.rows.size(); ++r) {
    RatioRow x;
    x.path = tb.t.Text(r, ratios_csv::kPath);
    x.latent_stage = tb.t.Text(r, ratios_csv::kLatentStage);
    x.other_stage = tb.t.Text(r, ratios_csv::kOtherStage);
    x.other_method = tb.t.Text(r, ratios_csv::kOtherMethod);
    x.line = tb.t.line_of_row[r];
    x.steps_ratio_of_medians = tb.Get(r, ratios_csv::kStepsRatioOfMedians);
    x.steps_ratio_min = tb.Get(r, ratios_csv::kStepsRatioMin);
    x.steps_ratio_max = tb.Get(r, ratios_csv::kStepsRatioMax);
    x.latent_reached = NonNegativeCount(tb, r, ratios_csv::kLatentReached, false);
    x.latent_seeds = NonNegativeCount(tb, r, ratios_csv::kLatentSeeds, false);
    x.other_reached = NonNegativeCount(tb, r, ratios_csv::kOtherReached, false);
    x.other_seeds = NonNegativeCount(tb, r, ratios_csv::kOtherSeeds, false);
    out.push_back(std::move(x));
  }
  return out;
}

Results ResultsFromRunFolders(const std::vector<fs::path>& dirs, const std::vector<std::string>& labels) {
  Results r;
  if (!dirs.empty()) r.dir = dirs.size() == 1 ? dirs.front() : dirs.front().parent_path();
  const std::vector<figures::RunSeries> series = figures::LoadRunSeries(dirs, labels);
  std::vector<StageSummary> summaries;
  for (const auto& s : series) {
    summaries.push_back(SummariseStage(s.runs));
    const StageSummary& x = summaries.back();
    SummaryRow row;
    row.path = x.group;
    row.method = MethodName(x.method);
    row.stage = x.stage;
    row.setting = x.setting;
    row.n_seeds = x.n_seeds;
    row.n_reached_goal = x.has_goal ? x.n_reached : std::numeric_limits<double>::quiet_NaN();
    row.steps_to_goal_median = x.steps_median;
    row.final_eval_return_mean = x.final_eval_return_mean;
    row.final_eval_return_se = x.final_eval_return_se;
    r.summary.push_back(row);
    if (!r.curves.count(x.group)) r.curves[x.group] = figures::CurvesOf(series, x.group);
  }
  for (const StepsRatio& q : LatentStepsRatios(summaries)) {
    RatioRow row;
    row.path = q.group;
    row.latent_stage = q.latent_stage;
    row.other_stage = q.other_stage;
    row.other_method = MethodName(q.other_method);
    row.steps_ratio_of_medians = q.ratio_of_medians;
    row.steps_ratio_min = q.ratio_min;
    row.steps_ratio_max = q.ratio_max;
    row.latent_reached = q.latent_reached;
    row.latent_seeds = q.latent_seeds;
    row.other_reached = q.other_reached;
    row.other_seeds = q.other_seeds;
    r.ratios.push_back(row);
  }
  return r;
}

Results LoadResults(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir.string(), 0, "", fs::exists(dir, ec) ? "not a folder" : "no such folder");
  Results r;
  r.dir = dir;
  const fs::path summary = dir / "summary.csv";
  // Run folders (hrl train's, or one run of a batch), not an experiment's
  // aggregates: aggregated here as hrl batch would, each run a stage named by
  // its run name.
  if (!fs::exists(summary, ec) &&
      (figures::IsRunFolder(dir) || !std::any_of(fs::directory_iterator(dir), {}, [](const auto& e) {
         return e.path().filename().string().starts_with("curves_");
       }))) {
    std::vector<fs::path> runs;
    try {
      runs = figures::RunFoldersIn(dir);
    } catch (const InputError&) {
      throw InputError(summary.string(), 0, "",
                       "no summary.csv and no run folders: not an experiment folder of hrl batch (or not aggregated "
                       "yet), nor a run folder or a folder of them");
    }
    return ResultsFromRunFolders(runs, {});
  }
  if (!fs::exists(summary, ec))
    throw InputError(summary.string(), 0, "",
                     "no summary.csv: not an experiment folder of hrl batch, or not aggregated yet");
  r.summary = ReadSummaryCsv(summary);
  if (fs::exists(dir / "ratios.csv", ec)) r.ratios = ReadRatiosCsv(dir / "ratios.csv");
  std::vector<fs::path> curve_files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.starts_with("curves_") && name.ends_with(".csv")) curve_files.push_back(e.path());
  }
  std::sort(curve_files.begin(), curve_files.end());
  for (const fs::path& f : curve_files) {
    const std::string name = f.filename().string();
    r.curves[name.substr(7, name.size() - 11)] = figures::ReadCurvesCsv(f);
  }
  return r;
}

std::vector<Claim> EvaluateClaims(const Results& r, const ClaimOptions& o) {
  std::vector<Claim> out;
  auto enough = [&](double reached, double seeds) {
    return seeds > 0 && reached >= o.min_reached_fraction * seeds - 1e-9;
  };
  const std::string pct = fmt::format("{:g}%", 100 * o.min_reached_fraction);
  // Claim 1.
  {
    Claim c{"claim1 " + o.train_path,
            fmt::format("on {} every method (flat, expert, latent) reaches the goal in at least {} "
                        "of its seeds",
                        o.train_path, pct),
            false, false, ""};
    std::set<std::string> methods;
    bool all = true;
    std::vector<std::string> parts;
    for (const SummaryRow& s : r.summary) {
      if (s.path != o.train_path) continue;
      methods.insert(s.method);
      const bool ok = enough(s.n_reached_goal, s.n_seeds);
      all = all && ok;
      parts.push_back(fmt::format("{} {}{}", s.stage, Fraction(s.n_reached_goal, s.n_seeds), FinalPolicies(s)));
    }
    c.evaluable = methods.count("flat") && methods.count("expert") && methods.count("latent");
    c.holds = c.evaluable && all;
    c.evidence = parts.empty() ? "no stage on this path" : fmt::format("reached goal: {}", fmt::join(parts, ", "));
    if (!parts.empty() && !c.evaluable) c.evidence += " (not every method is there)";
    out.push_back(std::move(c));
  }
  // Claim 2, per transfer path (file order of summary.csv).
  std::vector<std::string> paths;
  for (const SummaryRow& s : r.summary)
    if (s.path != o.train_path && s.method == "latent" && !std::isnan(s.n_reached_goal) &&
        std::find(paths.begin(), paths.end(), s.path) == paths.end())
      paths.push_back(s.path);
  for (const std::string& p : paths) {
    Claim c{"claim2 " + p,
            fmt::format("on {} the latent method reaches the goal in at least {} of its seeds, "
                        "with median steps to "
                        "goal at most {:g} times every other method's",
                        p, pct, o.max_steps_ratio),
            true, true, ""};
    std::vector<std::string> parts;
    for (const SummaryRow& s : r.summary) {
      if (s.path != p || s.method != "latent") continue;
      c.holds = c.holds && enough(s.n_reached_goal, s.n_seeds);
      parts.push_back(fmt::format("{} reached {}{}", s.stage, Fraction(s.n_reached_goal, s.n_seeds), FinalPolicies(s)));
    }
    int others = 0;
    for (const RatioRow& x : r.ratios) {
      if (x.path != p) continue;
      ++others;
      const double q = x.steps_ratio_of_medians;
      c.holds = c.holds && !std::isnan(q) && q <= o.max_steps_ratio;
      parts.push_back(fmt::format("vs {}: ratio of medians {} (range over seed pairs {} - {}; reached {} / {})",
                                  x.other_stage, std::isnan(q) ? "n/a" : FormatDouble(q), Ratio(x.steps_ratio_min),
                                  Ratio(x.steps_ratio_max), Fraction(x.latent_reached, x.latent_seeds),
                                  Fraction(x.other_reached, x.other_seeds)));
    }
    if (others == 0) {
      c.evaluable = false;
      c.holds = false;
      parts.push_back("no other method on this path in ratios.csv");
    }
    c.evidence = fmt::format("{}", fmt::join(parts, "; "));
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Change> CompareResults(const Results& fresh, const Results& ref) {
  std::vector<Change> out;
  std::set<std::string> groups;
  for (const auto& [g, _] : ref.curves) groups.insert(g);
  for (const auto& [g, _] : fresh.curves) groups.insert(g);
  for (const std::string& g : groups) {
    const auto rf = ref.curves.find(g), nf = fresh.curves.find(g);
    std::set<std::string> stages;
    if (rf != ref.curves.end())
      for (const auto& s : rf->second) stages.insert(s.stage);
    if (nf != fresh.curves.end())
      for (const auto& s : nf->second) stages.insert(s.stage);
    for (const std::string& stage : stages) {
      const figures::CurveSeries *a = nullptr, *b = nullptr;  // new, reference
      if (nf != fresh.curves.end())
        for (const auto& s : nf->second)
          if (s.stage == stage) a = &s;
      if (rf != ref.curves.end())
        for (const auto& s : rf->second)
          if (s.stage == stage) b = &s;
      Change c{"curve", g, stage, "", true};
      if (!a || !b) {
        c.detail = !a ? "only in the reference" : "only in the new results";
        out.push_back(std::move(c));
        continue;
      }
      int compared = 0, beyond = 0;
      double last_steps = kNaN, last_new = kNaN, last_new_se = kNaN, last_ref = kNaN, last_ref_se = kNaN;
      double worst = 0, worst_steps = kNaN;
      for (size_t i = 0; i < b->env_steps.size(); ++i) {
        const double s = b->env_steps[i];
        if (s > a->env_steps.back()) break;
        const double v = HoldAt(*a, s, a->mean_return_m), se = HoldAt(*a, s, a->se_return_m);
        if (std::isnan(v)) continue;
        ++compared;
        const bool moved = Beyond(v, se, b->mean_return_m[i], b->se_return_m[i]);
        beyond += moved;
        const double d = v - b->mean_return_m[i];
        if (moved && std::abs(d) > std::abs(worst)) worst = d, worst_steps = s;
        last_steps = s, last_new = v, last_new_se = se, last_ref = b->mean_return_m[i], last_ref_se = b->se_return_m[i];
      }
      if (compared == 0) {
        c.detail = fmt::format("no common env steps (new {} - {}, reference {} - {})", Num(a->env_steps.front()),
                               Num(a->env_steps.back()), Num(b->env_steps.front()), Num(b->env_steps.back()));
        out.push_back(std::move(c));
        continue;
      }
      c.moved = Beyond(last_new, last_new_se, last_ref, last_ref_se);
      c.detail = fmt::format(
          "at {} env steps {} ± {} -> {} ± {} ({:+.3g}); {} of {} common points beyond the "
          "standard error",
          Num(last_steps), Num(last_ref), Num(last_ref_se), Num(last_new), Num(last_new_se), last_new - last_ref,
          beyond, compared);
      if (beyond > 0) c.detail += fmt::format(", the largest {:+.3g} at {} env steps", worst, Num(worst_steps));
      if (b->env_steps.back() > a->env_steps.back())
        c.detail += fmt::format("; the new curve ends at {} env steps, the reference at {}", Num(a->env_steps.back()),
                                Num(b->env_steps.back()));
      out.push_back(std::move(c));
    }
  }
  for (const SummaryRow& b : ref.summary) {
    const SummaryRow* a = nullptr;
    for (const SummaryRow& s : fresh.summary)
      if (s.stage == b.stage) a = &s;
    if (!a) {
      out.push_back({"summary", b.path, b.stage, "only in the reference", true});
      continue;
    }
    if (a->setting != b.setting)
      out.push_back({"selected_setting", b.path, b.stage, fmt::format("{} -> {}", b.setting, a->setting), true});
    out.push_back(
        {"final_eval_return", b.path, b.stage,
         fmt::format("{} ± {} -> {} ± {}", Num(b.final_eval_return_mean), Num(b.final_eval_return_se),
                     Num(a->final_eval_return_mean), Num(a->final_eval_return_se)),
         Beyond(a->final_eval_return_mean, a->final_eval_return_se, b.final_eval_return_mean, b.final_eval_return_se)});
    const bool same_reached = (std::isnan(a->n_reached_goal) && std::isnan(b.n_reached_goal)) ||
                              (a->n_reached_goal == b.n_reached_goal && a->n_seeds == b.n_seeds);
    out.push_back(
        {"reached_goal", b.path, b.stage,
         fmt::format("{} -> {}", Fraction(b.n_reached_goal, b.n_seeds), Fraction(a->n_reached_goal, a->n_seeds)),
         !same_reached});
    const bool same_median = a->steps_to_goal_median == b.steps_to_goal_median ||
                             (std::isnan(a->steps_to_goal_median) && std::isnan(b.steps_to_goal_median));
    out.push_back({"steps_to_goal_median", b.path, b.stage,
                   fmt::format("{} -> {}", Num(b.steps_to_goal_median), Num(a->steps_to_goal_median)), !same_median});
  }
  for (const SummaryRow& a : fresh.summary) {
    bool known = false;
    for (const SummaryRow& b : ref.summary) known = known || b.stage == a.stage;
    if (!known) out.push_back({"summary", a.path, a.stage, "only in the new results", true});
  }
  return out;
}

Report MakeReport(const Results& fresh, const Results& ref, const ClaimOptions& o) {
  Report rep;
  std::string& t = rep.text;
  t += fmt::format("compare {} (new) against {} (reference)\n", fresh.dir.string(), ref.dir.string());
  const std::vector<Change> changes = CompareResults(fresh, ref);
  int moved = 0;
  t += "\nLearning curves (mean eval return, m; moved: beyond the combined standard error at the "
       "last common point):\n";
  for (const Change& c : changes)
    if (c.kind == "curve") {
      t += fmt::format("  {:6} curves_{} {}: {}\n", c.moved ? "MOVED" : "same", c.group, c.stage, c.detail);
      moved += c.moved;
    }
  t += "\nSummary (final eval return: moved beyond the combined standard error; goal counts and "
       "medians: any change):\n";
  for (const Change& c : changes)
    if (c.kind != "curve") {
      t += fmt::format("  {:6} {} {} {}: {}\n", c.moved ? "MOVED" : "same", c.group, c.stage, c.kind, c.detail);
      moved += c.moved;
    }
  const std::vector<Claim> cn = EvaluateClaims(fresh, o), cr = EvaluateClaims(ref, o);
  t += "\nClaims:\n";
  int lost = 0;
  std::set<std::string> ids;
  for (const Claim& c : cr) ids.insert(c.id);
  for (const Claim& c : cn) ids.insert(c.id);
  auto verdict = [](const Claim* c) {
    if (!c) return std::string("absent");
    if (!c->evaluable) return std::string("not evaluable");
    return std::string(c->holds ? "holds" : "fails");
  };
  auto find = [](const std::vector<Claim>& v, const std::string& id) -> const Claim* {
    for (const Claim& c : v)
      if (c.id == id) return &c;
    return nullptr;
  };
  // Reference order first, then claims only the new results have.
  std::vector<std::string> order;
  for (const Claim& c : cr) order.push_back(c.id);
  for (const Claim& c : cn)
    if (!find(cr, c.id)) order.push_back(c.id);
  for (const std::string& id : order) {
    const Claim *a = find(cn, id), *b = find(cr, id);
    const bool was = b && b->evaluable && b->holds, is = a && a->evaluable && a->holds;
    const char* tag = was && !is ? "LOST" : (!was && is ? "GAINED" : "same");
    lost += was && !is;
    t += fmt::format("  {:6} {}: reference {}, new {}: {}\n", tag, id, verdict(b), verdict(a), (a ? a : b)->text);
    if (b) t += fmt::format("           reference: {}\n", b->evidence);
    if (a) t += fmt::format("           new:       {}\n", a->evidence);
  }
  t += fmt::format("\n{} of {} compared values moved; {} claim(s) that held in the reference no longer hold\n", moved,
                   changes.size(), lost);
  rep.exit_code = lost > 0 ? 1 : 0;
  return rep;
}

Report ClaimsReport(const Results& r, const ClaimOptions& o) {
  Report rep;
  rep.text = fmt::format("claims in {}:\n", r.dir.string());
  for (const Claim& c : EvaluateClaims(r, o)) {
    rep.text +=
        fmt::format("  {:13} {}: {}\n", c.evaluable ? (c.holds ? "holds" : "fails") : "not evaluable", c.id, c.text);
    rep.text += fmt::format("                {}\n", c.evidence);
  }
  return rep;
}

}  // namespace hrlq::compare
