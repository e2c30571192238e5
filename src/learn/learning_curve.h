#pragma once
// Learning curves: a run's evaluations against training env steps (read from
// its progress.csv), the scores that compare runs, and the mean and standard
// error of several seeds' curves on a common grid of env steps.
//
// Resampling (AggregateCurves): each seed's curve is a step function that
// holds its last finite evaluation (eval_return, and eval_progress of the
// same row) until the next; iterations without an evaluation (NaN, as with
// ars.eval_episodes = 0) hold the previous value. The grid is every env-step
// count at which some seed evaluated, from the first count at which every
// seed has a value to the smallest final env-step count of the seeds: the
// range all seeds cover, so every point averages the same seeds. A seed whose
// last evaluation reached the goal (EndsAtTheGoal: a run with stop_at_goal
// that stopped there) does not end the range: its policy is final, so it
// holds that evaluation to the end of the others (n_held_at_goal counts such
// seeds at each point); when every seed ended at the goal the range runs to
// the last of them. Seeds with no finite evaluation at all are left out
// (n_seeds says how many remain).
// Env steps are the run's own training steps: a run starting from another
// run's policy (transfer) counts from 0.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace hrlq {

struct LearningCurve {
  std::string source;               // the progress.csv, for messages
  std::vector<double> env_steps;    // training env steps after each iteration, non-decreasing
  std::vector<double> eval_return;  // per iteration; NaN where none was run
  std::vector<double> eval_progress;
  std::vector<double> eval_success;  // fraction of evaluation episodes that reached the goal

  bool empty() const { return env_steps.empty(); }
  double final_env_steps() const { return env_steps.empty() ? 0 : env_steps.back(); }
};

// A run's progress.csv, read: the one place the file is opened. Its one
// schema is IterationReport::CsvHeader() (learn/ars.h), its one writer
// RunFolder (learn/run_folder.h). The rows are kept as text, so that a
// resume keeps them as they are (evaluation cells may be NaN) and a
// truncated last row (a process killed while writing it) is only counted
// when it reads.
class ProgressCsv {
 public:
  // InputError naming the file if it does not read (ReadFileOrThrow).
  static ProgressCsv Read(const std::filesystem::path& progress_csv);
  const std::string& source() const { return source_; }
  const std::string& text() const { return text_; }  // the file as read
  // The rows whose first cell (the iteration) is an integer of at most
  // `iteration`, each with its newline: what a resume at that checkpoint keeps.
  std::string RowsUpTo(int64_t iteration, int64_t* count) const;
  // The rows written (non-empty lines after the header).
  int64_t Rows() const;
  // The learning curve (ParseLearningCurve).
  LearningCurve Curve() const;

 private:
  std::string source_, text_;
};

// Reads the columns env_steps, eval_return, eval_progress, eval_success of a
// progress.csv (IterationReport::CsvHeader()). Cells must be numbers; "nan"
// is accepted in the evaluation columns. Throws InputError naming the file,
// line and column. ReadLearningCurve(f) is ProgressCsv::Read(f).Curve().
LearningCurve ReadLearningCurve(const std::filesystem::path& progress_csv);
LearningCurve ParseLearningCurve(const std::string& text, const std::string& source);

// Scores of one run (see SelectionMetric in study/experiment.h).
// Mean of the last `last_evals` finite eval returns; NaN if there are none.
double FinalEvalReturn(const LearningCurve& c, int last_evals = 1);
// Mean of the finite eval returns, each weighted by the env steps of its
// iteration (env_steps[i] - env_steps[i-1], from 0); NaN if there are none.
double AreaUnderCurve(const LearningCurve& c);
// Whether an evaluation counts as reaching the goal: more than half of its
// episodes did (NaN: no). StepsToSuccess and stop_at_goal use it.
inline bool EvalReachedGoal(double eval_success) { return eval_success > 0.5; }
// Env steps at the first evaluation in which more than half of the
// evaluation episodes reached the goal (eval_success > 0.5: with one episode,
// that episode; with 3, two of them, so that one lucky episode under sensor
// noise is not a success); +infinity if none (never reached the goal within
// its budget).
double StepsToSuccess(const LearningCurve& c);
// Whether the last finite evaluation of `c` reached the goal (EvalReachedGoal).
bool EndsAtTheGoal(const LearningCurve& c);

// Statistics over seeds.
double Mean(std::span<const double> x);           // NaN if empty
double StandardError(std::span<const double> x);  // sample std / sqrt(n); NaN if n < 2
// Quantile q in [0, 1] of `x` by linear interpolation between order
// statistics (R's type 7, numpy's default); +infinity entries sort last.
// NaN if x is empty or holds a NaN.
double Quantile(std::vector<double> x, double q);

struct CurvePoint {
  double env_steps = 0;
  double mean_eval_return = 0;
  double se_eval_return = 0;  // NaN with one seed
  double mean_eval_progress = 0;
  int n_seeds = 0;
  int n_held_at_goal = 0;  // of n_seeds, those past their last step, holding a goal evaluation
};
// The seeds' mean curve and its standard error on the common grid described
// at the top of this file.
// has_goal false (a task without a goal, as expert_pretrain, whose
// evaluations count every episode a success): no seed holds.
std::vector<CurvePoint> AggregateCurves(const std::vector<LearningCurve>& seeds, bool has_goal = true);

}  // namespace hrlq
