#include "study/selection.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>

namespace hrlq {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

// For tables: "n/a" without a value, "never" for steps that never came.
std::string Cell(double x) {
  if (std::isnan(x)) return "n/a";
  if (std::isinf(x)) return x > 0 ? "never" : "-inf";
  return fmt::format("{:.6g}", x);
}

// a strictly ranks above b (NaN ranks below any number).
bool Higher(double a, double b) {
  if (std::isnan(a)) return false;
  if (std::isnan(b)) return true;
  return a > b;
}

bool Better(SelectionMetric by, const SettingScores& a, const SettingScores& b) {
  if (by != SelectionMetric::kStepsToSuccess) return Higher(a.mean, b.mean);
  if (a.reached != b.reached) return a.reached > b.reached;
  if (a.reached > 0 && a.mean != b.mean) return a.mean < b.mean;
  return Higher(a.mean_final_eval_return, b.mean_final_eval_return);
}

bool Tied(SelectionMetric by, const SettingScores& a, const SettingScores& b) {
  return !Better(by, a, b) && !Better(by, b, a);
}

std::string Describe(SelectionMetric by, const SettingScores& s, size_t n_seeds) {
  if (by == SelectionMetric::kStepsToSuccess) {
    if (s.reached == 0)
      return fmt::format("reached the goal on 0/{} sweep seed{}, mean final eval return {}", n_seeds,
                         n_seeds == 1 ? "" : "s", Cell(s.mean_final_eval_return));
    return fmt::format("reached the goal on {}/{} sweep seed{} after {} env steps on average", s.reached, n_seeds,
                       n_seeds == 1 ? "" : "s", Cell(s.mean));
  }
  return fmt::format("mean {} {} over {} sweep seed{}", ToString(by), Cell(s.mean), n_seeds, n_seeds == 1 ? "" : "s");
}

}  // namespace

double RunScore(const SelectionRule& rule, const LearningCurve& curve) {
  switch (rule.by) {
    case SelectionMetric::kFinalEvalReturn: return FinalEvalReturn(curve, rule.last_evals);
    case SelectionMetric::kAreaUnderCurve: return AreaUnderCurve(curve);
    case SelectionMetric::kStepsToSuccess: return StepsToSuccess(curve);
  }
  return kNaN;
}

Selection SelectSetting(const std::string& stage, const SelectionRule& rule, std::vector<SettingScores> settings) {
  HRLQ_CHECK(!settings.empty(), "SelectSetting: no settings");
  Selection sel;
  sel.stage = stage;
  sel.rule = rule;
  for (auto& s : settings) {
    std::vector<double> scores, finals;
    bool all = true;
    s.reached = 0;
    for (const auto& x : s.seeds) {
      finals.push_back(x.final_eval_return);
      if (rule.by == SelectionMetric::kStepsToSuccess) {
        if (std::isfinite(x.score)) {
          scores.push_back(x.score);
          ++s.reached;
        }
      } else if (std::isfinite(x.score)) {
        scores.push_back(x.score);
      } else {
        all = false;
      }
    }
    s.mean = all ? Mean(scores) : kNaN;
    bool finals_ok = !finals.empty();
    for (double f : finals) finals_ok = finals_ok && std::isfinite(f);
    s.mean_final_eval_return = finals_ok ? Mean(finals) : kNaN;
  }
  std::vector<int> order(settings.size());
  std::iota(order.begin(), order.end(), 0);
  // Stable: ties keep the grid order.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (Better(rule.by, settings[a], settings[b])) return true;
    if (Better(rule.by, settings[b], settings[a])) return false;
    return settings[a].index < settings[b].index;
  });
  for (size_t r = 0; r < order.size(); ++r) settings[order[r]].rank = static_cast<int>(r) + 1;
  sel.winner = order[0];
  sel.settings = std::move(settings);

  const SettingScores& w = sel.settings[sel.winner];
  const size_t n = w.seeds.size();
  if (sel.settings.size() == 1) {
    sel.reason = fmt::format("{} is the only setting ({})", w.setting_id, Describe(rule.by, w, n));
  } else {
    const SettingScores& next = sel.settings[order[1]];
    if (Tied(rule.by, w, next))
      sel.reason = fmt::format("{} ties with {} ({}); the first in grid order wins", w.setting_id, next.setting_id,
                               Describe(rule.by, w, n));
    else
      sel.reason = fmt::format("{} is best by {}: {}; runner-up {}: {}", w.setting_id, ToString(rule.by),
                               Describe(rule.by, w, n), next.setting_id, Describe(rule.by, next, n));
  }
  return sel;
}

std::string SelectionJson(const Selection& s) {
  nlohmann::json j;
  j["stage"] = s.stage;
  j["rule"] = {{"by", std::string(ToString(s.rule.by))}, {"last_evals", s.rule.last_evals}};
  j["winner"] = s.Winner().setting_id;
  j["reason"] = s.reason;
  nlohmann::json settings = nlohmann::json::array();
  for (const auto& x : s.settings) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, v] : x.values) values[k] = v;
    nlohmann::json seeds = nlohmann::json::array();
    for (const auto& sd : x.seeds)
      seeds.push_back(
          {{"seed", sd.seed}, {"score", Number(sd.score)}, {"final_eval_return", Number(sd.final_eval_return)}});
    nlohmann::json o = {{"id", x.setting_id},     {"index", x.index},
                        {"rank", x.rank},         {"values", values},
                        {"mean", Number(x.mean)}, {"mean_final_eval_return", Number(x.mean_final_eval_return)},
                        {"seeds", seeds}};
    if (s.rule.by == SelectionMetric::kStepsToSuccess) o["reached"] = x.reached;
    settings.push_back(o);
  }
  j["settings"] = settings;
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& k : s.skipped) skipped.push_back({{"values", k.values}, {"reason", k.reason}});
  j["skipped"] = skipped;
  return j.dump(2) + "\n";
}

std::string SelectionMarkdown(const Selection& s) {
  const SettingScores& w = s.Winner();
  std::string md = fmt::format("# Selection: {}\n\n", s.stage);
  md += fmt::format("Rule: `{}`", ToString(s.rule.by));
  if (s.rule.by == SelectionMetric::kFinalEvalReturn && s.rule.last_evals > 1)
    md += fmt::format(" (mean of the last {} evaluations)", s.rule.last_evals);
  md += " over the sweep seeds; exact ties go to the first setting in grid order.\n\n";
  md += fmt::format("**Winner: `{}`**. {}.\n\n", w.setting_id, s.reason);
  std::vector<std::string> axes;
  for (const auto& [k, v] : w.values) axes.push_back(k);
  md += "| rank | setting |";
  for (const auto& a : axes) md += " " + a + " |";
  for (const auto& sd : w.seeds) md += fmt::format(" seed {} |", sd.seed);
  md += " mean |";
  if (s.rule.by == SelectionMetric::kStepsToSuccess) md += " reached | mean final eval return |";
  md += "\n|---|---|";
  for (size_t i = 0; i < axes.size() + w.seeds.size() + 1; ++i) md += "---|";
  if (s.rule.by == SelectionMetric::kStepsToSuccess) md += "---|---|";
  md += "\n";
  std::vector<const SettingScores*> by_rank;
  for (const auto& x : s.settings) by_rank.push_back(&x);
  std::sort(by_rank.begin(), by_rank.end(), [](auto* a, auto* b) { return a->rank < b->rank; });
  for (const SettingScores* x : by_rank) {
    md += fmt::format("| {} | `{}` |", x->rank, x->setting_id);
    for (const auto& [k, v] : x->values) md += " " + v + " |";
    for (const auto& sd : x->seeds) md += " " + Cell(sd.score) + " |";
    md += " " + Cell(x->mean) + " |";
    if (s.rule.by == SelectionMetric::kStepsToSuccess)
      md += fmt::format(" {}/{} | {} |", x->reached, x->seeds.size(), Cell(x->mean_final_eval_return));
    md += "\n";
  }
  if (!s.skipped.empty()) {
    md += "\nLeft out as invalid (skip_invalid_settings):\n\n";
    for (const auto& k : s.skipped) md += "- " + k.values + ": " + k.reason + "\n";
  }
  return md;
}

}  // namespace hrlq
