#pragma once
// Hyper-parameter selection: score each setting of a stage on its sweep
// seeds by the stage's rule, pick the best, and say why (selection.json and
// selection.md in the stage's folder).
//
// Ranking (SelectionMetric in study/experiment.h):
//   final_eval_return, area_under_curve: the higher mean over the sweep seeds
//     wins; a setting with a seed that has no score (no finite evaluation)
//     has no mean and ranks below every setting that has one.
//   steps_to_success: more sweep seeds that reached the goal wins; then the
//     lower mean steps over those seeds; then the higher mean final
//     evaluation return.
// Exact ties go to the setting that comes first in the grid's expansion
// order (the first axis varies slowest, values in file order), so the
// choice is deterministic and the file's author decides it by ordering
// the values.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "learn/learning_curve.h"
#include "study/experiment.h"

namespace hrlq {

struct SeedScore {
  uint64_t seed = 0;
  double score = 0;              // the rule's metric for this run (NaN: none; steps: +inf = never)
  double final_eval_return = 0;  // FinalEvalReturn(curve, last_evals), for the record and ties
};

struct SettingScores {
  std::string setting_id;
  int index = 0;                                            // grid expansion order
  std::vector<std::pair<std::string, std::string>> values;  // grid axis -> value
  std::vector<SeedScore> seeds;                             // the sweep seeds, in order
  // Filled by SelectSetting:
  double mean = 0;  // mean score (steps_to_success: over the seeds that reached the goal); NaN if none
  int reached = 0;  // steps_to_success: seeds that reached the goal
  double mean_final_eval_return = 0;
  int rank = 0;  // 1 = the winner
};

struct Selection {
  std::string stage;
  SelectionRule rule;
  std::vector<SettingScores> settings;  // grid expansion order
  int winner = 0;                       // index into settings
  std::string reason;                   // one sentence: which won and why
  std::vector<SkippedSetting> skipped;  // grid combinations left out as invalid

  const SettingScores& Winner() const { return settings[winner]; }
};

// The rule's metric of one run.
double RunScore(const SelectionRule& rule, const LearningCurve& curve);

// Means, ranks, winner and reason; `settings` need their per-seed scores
// (at least one setting).
Selection SelectSetting(const std::string& stage, const SelectionRule& rule, std::vector<SettingScores> settings);

// selection.json: {"stage", "rule": {"by", "last_evals"}, "winner", "reason",
// "settings": [{"id", "index", "rank", "values", "mean", "reached",
// "mean_final_eval_return", "seeds": [{"seed", "score", "final_eval_return"}]}],
// "skipped": [...]}; NaN and infinity are written as null.
std::string SelectionJson(const Selection& s);
// A Markdown table of the same, best first.
std::string SelectionMarkdown(const Selection& s);

}  // namespace hrlq
