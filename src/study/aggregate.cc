#include "study/aggregate.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// For Markdown: a few significant digits; "never" for infinite steps.
std::string Cell(double x, const char* inf = "never") {
  if (std::isnan(x)) return "n/a";
  if (std::isinf(x)) return x > 0 ? inf : "-inf";
  return fmt::format("{:.4g}", x);
}

std::string FileSafe(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  return s;
}
}  // namespace

StageSummary SummariseStage(const StageRuns& r) {
  StageSummary s;
  s.stage = r.stage;
  s.method = r.method;
  s.group = r.group;
  s.setting = r.setting;
  s.has_goal = r.has_goal;
  s.n_seeds = static_cast<int>(r.curves.size());
  std::vector<double> finals, progress;
  bool finals_ok = true;
  for (const auto& c : r.curves) {
    const double steps = StepsToSuccess(c);
    s.steps.push_back(steps);
    s.n_reached += std::isfinite(steps);
    const double f = FinalEvalReturn(c, 1);
    finals_ok = finals_ok && std::isfinite(f);
    finals.push_back(f);
    // The progress and success of the same evaluation as the final return:
    // whether the run's final policy reaches the goal.
    for (size_t i = c.eval_return.size(); i-- > 0;)
      if (std::isfinite(c.eval_return[i])) {
        if (std::isfinite(c.eval_progress[i])) progress.push_back(c.eval_progress[i]);
        if (i < c.eval_success.size() && c.eval_success[i] >= 1) ++s.n_final_reached;
        break;
      }
  }
  if (!s.has_goal) {
    s.steps.assign(s.steps.size(), kNaN);
    s.n_reached = 0;
    s.n_final_reached = 0;
  }
  s.steps_median = Quantile(s.steps, 0.5);
  s.steps_q1 = Quantile(s.steps, 0.25);
  s.steps_q3 = Quantile(s.steps, 0.75);
  s.steps_min = Quantile(s.steps, 0);
  s.steps_max = Quantile(s.steps, 1);
  // A seed without a finite evaluation leaves the mean undefined rather than
  // quietly averaging the others.
  s.final_eval_return_mean = finals_ok ? Mean(finals) : kNaN;
  s.final_eval_return_se = finals_ok ? StandardError(finals) : kNaN;
  s.final_eval_progress_mean = progress.size() == r.curves.size() ? Mean(progress) : kNaN;
  return s;
}

std::vector<StepsRatio> LatentStepsRatios(const std::vector<StageSummary>& summaries) {
  std::vector<StepsRatio> out;
  for (const auto& l : summaries) {
    if (l.method != PolicyMethod::kLatent) continue;
    for (const auto& o : summaries) {
      if (o.group != l.group || o.method == PolicyMethod::kLatent || !l.has_goal || !o.has_goal) continue;
      StepsRatio r;
      r.group = l.group;
      r.latent_stage = l.stage;
      r.other_stage = o.stage;
      r.other_method = o.method;
      r.latent_reached = l.n_reached;
      r.other_reached = o.n_reached;
      r.latent_seeds = l.n_seeds;
      r.other_seeds = o.n_seeds;
      auto ratio = [](double a, double b) { return (std::isinf(a) && std::isinf(b)) ? kNaN : a / b; };
      r.ratio_of_medians = ratio(l.steps_median, o.steps_median);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      bool any = false;
      for (double a : l.steps)
        for (double b : o.steps) {
          const double q = ratio(a, b);
          if (std::isnan(q)) continue;
          lo = std::min(lo, q);
          hi = std::max(hi, q);
          any = true;
        }
      r.ratio_min = any ? lo : kNaN;
      r.ratio_max = any ? hi : kNaN;
      out.push_back(r);
    }
  }
  return out;
}

std::string CurvesCsv(const std::vector<StageRuns>& runs) {
  std::ostringstream out;
  CsvWriter w(out, {"method", "stage", "env_steps", "mean_eval_return", "se_eval_return", "mean_eval_progress",
                    "n_seeds", "n_held_at_goal"});
  for (const auto& r : runs)
    for (const CurvePoint& p : AggregateCurves(r.curves, r.has_goal))
      w.Row({MethodName(r.method), r.stage, p.env_steps, p.mean_eval_return, p.se_eval_return, p.mean_eval_progress,
             p.n_seeds, p.n_held_at_goal});
  return out.str();
}

const std::vector<std::string>& SummaryCsvHeader() {
  using namespace summary_csv;
  static const std::vector<std::string> header = {kPath,
                                                  kMethod,
                                                  kStage,
                                                  kSetting,
                                                  kNSeeds,
                                                  kNReachedGoal,
                                                  kNNeverReachedGoal,
                                                  kStepsToGoalMedian,
                                                  kStepsToGoalQ1,
                                                  kStepsToGoalQ3,
                                                  kStepsToGoalMin,
                                                  kStepsToGoalMax,
                                                  kFinalEvalReturnMean,
                                                  kFinalEvalReturnSe,
                                                  kFinalEvalProgressMean,
                                                  kNFinalReachedGoal};
  return header;
}

const std::vector<std::string>& RatiosCsvHeader() {
  using namespace ratios_csv;
  static const std::vector<std::string> header = {
      kPath,          kLatentStage,   kOtherStage,  kOtherMethod,  kStepsRatioOfMedians, kStepsRatioMin,
      kStepsRatioMax, kLatentReached, kLatentSeeds, kOtherReached, kOtherSeeds};
  return header;
}

std::string SummaryCsv(const std::vector<StageSummary>& summaries) {
  std::ostringstream out;
  CsvWriter w(out, SummaryCsvHeader());
  for (const auto& x : summaries)
    w.Row({x.group, MethodName(x.method), x.stage, x.setting, x.n_seeds,
           x.has_goal ? CsvCell(x.n_reached) : CsvCell(kNaN),
           x.has_goal ? CsvCell(x.n_seeds - x.n_reached) : CsvCell(kNaN), x.steps_median, x.steps_q1, x.steps_q3,
           x.steps_min, x.steps_max, x.final_eval_return_mean, x.final_eval_return_se, x.final_eval_progress_mean,
           x.has_goal ? CsvCell(x.n_final_reached) : CsvCell(kNaN)});
  return out.str();
}

std::string RatiosCsv(const std::vector<StepsRatio>& ratios) {
  std::ostringstream out;
  CsvWriter w(out, RatiosCsvHeader());
  for (const auto& r : ratios)
    w.Row({r.group, r.latent_stage, r.other_stage, MethodName(r.other_method), r.ratio_of_medians, r.ratio_min,
           r.ratio_max, r.latent_reached, r.latent_seeds, r.other_reached, r.other_seeds});
  return out.str();
}

std::string SummaryMarkdown(const std::string& experiment, const std::vector<StageSummary>& summaries,
                            const std::vector<StepsRatio>& ratios, const std::vector<std::string>& missing) {
  std::string md = fmt::format("# {}: summary\n\n", experiment);
  md +=
      "Final runs of each stage's selected setting. Steps to goal: training env steps until the "
      "first "
      "evaluation that reached the goal, over seeds; a seed that never did counts as never "
      "(infinite), so "
      "the median is \"never\" when half of the seeds or more never did. Final eval return: the "
      "last "
      "evaluation of each seed, mean and standard error over seeds. Final policy at goal: seeds whose last "
      "evaluation (the final policy; with stop_at_goal, the one that stopped the run) reached the goal.\n\n";
  md +=
      "| path | method | stage | setting | seeds | reached goal | final policy at goal | steps to goal: median | "
      "IQR | min - max | final eval return |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& x : summaries)
    md += fmt::format("| {} | {} | {} | `{}` | {} | {} | {} | {} | {} - {} | {} - {} | {} ± {} |\n", x.group,
                      MethodName(x.method), x.stage, x.setting, x.n_seeds,
                      x.has_goal ? fmt::format("{}/{}", x.n_reached, x.n_seeds) : "n/a",
                      x.has_goal ? fmt::format("{}/{}", x.n_final_reached, x.n_seeds) : "n/a", Cell(x.steps_median),
                      Cell(x.steps_q1), Cell(x.steps_q3), Cell(x.steps_min), Cell(x.steps_max),
                      Cell(x.final_eval_return_mean), Cell(x.final_eval_return_se));
  if (!ratios.empty()) {
    md +=
        "\nSteps to goal of the latent method over each other method on the same path: ratio of "
        "the medians, "
        "and its range over every pairing of a latent seed with a seed of the other method (below "
        "1: the "
        "latent method completes the path sooner).\n\n"
        "\"never\" counts as infinite: 0 means the other method's median is never, inf the latent "
        "one's, n/a both.\n\n"
        "| path | latent stage | other stage | other method | reached goal: latent / other | ratio of "
        "medians | range over seed pairs |\n"
        "|---|---|---|---|---|---|---|\n";
    for (const auto& r : ratios)
      md +=
          fmt::format("| {} | {} | {} | {} | {}/{} / {}/{} | {} | {} - {} |\n", r.group, r.latent_stage, r.other_stage,
                      MethodName(r.other_method), r.latent_reached, r.latent_seeds, r.other_reached, r.other_seeds,
                      Cell(r.ratio_of_medians, "inf"), Cell(r.ratio_min, "inf"), Cell(r.ratio_max, "inf"));
  }
  if (!missing.empty()) {
    md += "\nNot included (final runs not all finished):";
    for (const auto& m : missing) md += " " + m;
    md += "\n";
  }
  return md;
}

std::vector<fs::path> WriteAggregates(const fs::path& dir, const std::string& experiment,
                                      const std::vector<StageRuns>& runs, const std::vector<std::string>& missing) {
  std::vector<fs::path> written;
  std::map<std::string, std::vector<StageRuns>> by_group;
  std::vector<std::string> groups;  // first appearance order
  std::vector<StageSummary> summaries;
  for (const auto& r : runs) {
    if (!by_group.count(r.group)) groups.push_back(r.group);
    by_group[r.group].push_back(r);
    summaries.push_back(SummariseStage(r));
  }
  for (const auto& g : groups) {
    const fs::path f = dir / ("curves_" + FileSafe(g) + ".csv");
    WriteFileAtomic(f, CurvesCsv(by_group[g]));
    written.push_back(f);
  }
  const std::vector<StepsRatio> ratios = LatentStepsRatios(summaries);
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"summary.csv", SummaryCsv(summaries)},
                                   {"ratios.csv", RatiosCsv(ratios)},
                                   {"summary.md", SummaryMarkdown(experiment, summaries, ratios, missing)}}) {
    WriteFileAtomic(dir / name, text);
    written.push_back(dir / name);
  }
  return written;
}

}  // namespace hrlq
