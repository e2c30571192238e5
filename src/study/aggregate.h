#pragma once
// Aggregation of an experiment's final runs (the winning setting of each
// stage on its final seeds) into the paper's comparison:
//
//   curves_<path>.csv  learning curves per stage on one path (or task): mean
//                      and standard error over seeds on the common grid of
//                      AggregateCurves (learn/learning_curve.h). Columns
//                      method,stage,env_steps,mean_eval_return,se_eval_return,
//                      mean_eval_progress,n_seeds,n_held_at_goal (seeds
//                      that stopped at the goal hold their last evaluation
//                      to the end of the others).
//   summary.csv        one row per stage: env steps to path completion (the
//                      first evaluation that reached the goal) as median,
//                      quartiles, min and max over seeds, a seed that never
//                      reached it counting as +infinity (it needed more than
//                      its budget; "inf" in the file), how many did (NaN for
//                      tasks without a goal, e.g. expert_pretrain); the
//                      final eval return's mean and standard error over seeds;
//                      n_final_reached_goal: seeds whose last evaluation (the
//                      final policy, the one transfers reuse) reached it.
//   ratios.csv         per path, the latent method's steps to completion over
//                      each other method's: the ratio of the medians, and its
//                      range over every pairing of a latent seed with a seed
//                      of the other method (min and max of latent_i / other_j;
//                      pairs where both never reached the goal are left out).
//                      Below 1: the latent method completes the path sooner.
//   summary.md         the same tables for reading.
// NaN (no value, e.g. no evaluations, or a standard error of one seed) is
// written "NaN", infinity "inf": pandas and R read both as numbers.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "control/hierarchical_policy.h"
#include "learn/learning_curve.h"

namespace hrlq {

// The final runs of one stage.
struct StageRuns {
  std::string stage;
  PolicyMethod method = PolicyMethod::kLatent;
  std::string group;     // the path's name (task path) or the task (e.g. expert_pretrain)
  std::string setting;   // the winning setting's id
  bool has_goal = true;  // a path task; else the steps-to-goal columns are NaN
  std::vector<uint64_t> seeds;
  std::vector<LearningCurve> curves;  // one per seed
};

struct StageSummary {
  std::string stage;
  PolicyMethod method = PolicyMethod::kLatent;
  std::string group, setting;
  bool has_goal = true;
  int n_seeds = 0;
  int n_reached = 0;        // seeds whose evaluations reached the goal (at least once)
  int n_final_reached = 0;  // seeds whose last evaluation (the final policy) reached it
  // Env steps to the first evaluation that reached the goal, over all seeds
  // (never = +inf).
  double steps_median = 0, steps_q1 = 0, steps_q3 = 0, steps_min = 0, steps_max = 0;
  std::vector<double> steps;  // per seed
  double final_eval_return_mean = 0;
  double final_eval_return_se = 0;
  double final_eval_progress_mean = 0;
};
StageSummary SummariseStage(const StageRuns& runs);

struct StepsRatio {
  std::string group, latent_stage, other_stage;
  PolicyMethod other_method = PolicyMethod::kFlat;
  double ratio_of_medians = 0;          // latent median / other median
  double ratio_min = 0, ratio_max = 0;  // over seed pairings
  int latent_reached = 0, other_reached = 0, latent_seeds = 0, other_seeds = 0;
};
// For every path, every latent stage against every non-latent stage.
std::vector<StepsRatio> LatentStepsRatios(const std::vector<StageSummary>& summaries);

// summary.csv and ratios.csv: each table's columns spelled once, for its
// writer (SummaryCsv, RatiosCsv: the header in the order of
// SummaryCsvHeader, RatiosCsvHeader) and its readers (hrl compare).
namespace summary_csv {
inline constexpr char kPath[] = "path";
inline constexpr char kMethod[] = "method";
inline constexpr char kStage[] = "stage";
inline constexpr char kSetting[] = "setting";
inline constexpr char kNSeeds[] = "n_seeds";
inline constexpr char kNReachedGoal[] = "n_reached_goal";
inline constexpr char kNNeverReachedGoal[] = "n_never_reached_goal";
inline constexpr char kStepsToGoalMedian[] = "steps_to_goal_median";
inline constexpr char kStepsToGoalQ1[] = "steps_to_goal_q1";
inline constexpr char kStepsToGoalQ3[] = "steps_to_goal_q3";
inline constexpr char kStepsToGoalMin[] = "steps_to_goal_min";
inline constexpr char kStepsToGoalMax[] = "steps_to_goal_max";
inline constexpr char kFinalEvalReturnMean[] = "final_eval_return_mean";
inline constexpr char kFinalEvalReturnSe[] = "final_eval_return_se";
inline constexpr char kFinalEvalProgressMean[] = "final_eval_progress_mean";
inline constexpr char kNFinalReachedGoal[] = "n_final_reached_goal";
}  // namespace summary_csv
namespace ratios_csv {
inline constexpr char kPath[] = "path";
inline constexpr char kLatentStage[] = "latent_stage";
inline constexpr char kOtherStage[] = "other_stage";
inline constexpr char kOtherMethod[] = "other_method";
inline constexpr char kStepsRatioOfMedians[] = "steps_ratio_of_medians";
inline constexpr char kStepsRatioMin[] = "steps_ratio_min";
inline constexpr char kStepsRatioMax[] = "steps_ratio_max";
inline constexpr char kLatentReached[] = "latent_reached";
inline constexpr char kLatentSeeds[] = "latent_seeds";
inline constexpr char kOtherReached[] = "other_reached";
inline constexpr char kOtherSeeds[] = "other_seeds";
}  // namespace ratios_csv
const std::vector<std::string>& SummaryCsvHeader();
const std::vector<std::string>& RatiosCsvHeader();

// File contents (see the top of this file). `runs` of one group for CurvesCsv.
std::string CurvesCsv(const std::vector<StageRuns>& runs);
std::string SummaryCsv(const std::vector<StageSummary>& summaries);
std::string RatiosCsv(const std::vector<StepsRatio>& ratios);
// `missing`: stages left out (their final runs are not all finished).
std::string SummaryMarkdown(const std::string& experiment, const std::vector<StageSummary>& summaries,
                            const std::vector<StepsRatio>& ratios, const std::vector<std::string>& missing);

// Writes all of the above into `dir` atomically; returns the files written.
std::vector<std::filesystem::path> WriteAggregates(const std::filesystem::path& dir, const std::string& experiment,
                                                   const std::vector<StageRuns>& runs,
                                                   const std::vector<std::string>& missing);

}  // namespace hrlq
