#pragma once
// Two experiments' aggregates side by side (`hrl compare NEW REFERENCE`): what
// moved beyond its standard error, per learning curve and per summary row, and
// the paper's claims in both, with the claims that held in the
// reference and no longer hold.
//
// It reads what `hrl batch` writes into an experiment folder
// (bench/EXPERIMENTS.md, "Results folder"): summary.csv, ratios.csv and every
// curves_<group>.csv, through the CSV layer (core/csv.h) and the learning-curve
// reader of analysis/figures.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "figures/learning_curves.h"

namespace hrlq::compare {

// One row of summary.csv: the final runs of one stage's selected setting.
struct SummaryRow {
  std::string path, method, stage, setting;
  double n_seeds = 0;
  double n_reached_goal = 0;        // NaN for tasks without a goal (expert_pretrain)
  double n_final_reached_goal = 0;  // seeds whose final policy reaches it; NaN without a goal or in older files
  double steps_to_goal_median = 0;  // inf: never
  double final_eval_return_mean = 0, final_eval_return_se = 0;  // se NaN with one seed
  int line = 0;
};

// One row of ratios.csv: a latent stage against another stage on one path.
struct RatioRow {
  std::string path, latent_stage, other_stage, other_method;
  double steps_ratio_of_medians = 0;  // 0: only the other never reached; NaN: neither did
  double steps_ratio_min = 0, steps_ratio_max = 0;
  double latent_reached = 0, latent_seeds = 0, other_reached = 0, other_seeds = 0;
  int line = 0;
};

// An experiment folder's aggregates.
struct Results {
  std::filesystem::path dir;
  std::vector<SummaryRow> summary;
  std::vector<RatioRow> ratios;
  std::map<std::string, std::vector<figures::CurveSeries>> curves;  // group (curves_<group>.csv) -> stages
};

// Throws InputError naming the file, line and column: a missing folder or
// summary.csv, missing columns, cells that are not numbers (inf, -inf and NaN
// are numbers here, as CsvWriter writes them), repeated stages.
std::vector<SummaryRow> ReadSummaryCsv(const std::filesystem::path& file);
std::vector<RatioRow> ReadRatiosCsv(const std::filesystem::path& file);
// summary.csv is required; ratios.csv and the curves are read when present.
// A run folder, or a folder of run folders (hrl train's results/train),
// instead: ResultsFromRunFolders of its runs.
Results LoadResults(const std::filesystem::path& dir);
// Run folders aggregated as hrl batch would (study/aggregate.h): each a stage
// named by its run name (figures/run_curves.h; runs given one label are seeds
// of one stage), its path a group.
Results ResultsFromRunFolders(const std::vector<std::filesystem::path>& dirs, const std::vector<std::string>& labels);

// The claims the comparison checks: the paper's central ones, made testable.
struct ClaimOptions {
  std::string train_path = "path1";   // claim 1's path; claim 2 on every other path with a latent stage
  double min_reached_fraction = 0.8;  // "at least 4 of 5 seeds"
  double max_steps_ratio = 0.5;       // "at most half of flat's and of expert's"
};

struct Claim {
  std::string id;          // "claim1 path1", "claim2 path2"
  std::string text;        // what it says
  bool evaluable = false;  // the stages it needs are in the results
  bool holds = false;
  std::string evidence;  // the numbers behind the verdict
};

// Claim 1 (on options.train_path): every method's stage on it reaches the
// goal in at least min_reached_fraction of its seeds (and flat, expert and
// latent are all there). Claim 2 (on every other path with a latent stage and
// a goal): the latent stage reaches it in at least that fraction of its seeds,
// and its ratio of median steps to goal against every other stage on the path
// is at most max_steps_ratio (0, only the other never reached, passes; NaN,
// neither did, fails).
std::vector<Claim> EvaluateClaims(const Results& r, const ClaimOptions& options);

// A value in both folders and whether it moved beyond its standard error.
struct Change {
  std::string kind;   // "curve", "selected_setting", "final_eval_return", "reached_goal",
                      // "steps_to_goal_median"
  std::string group;  // curves group or summary path
  std::string stage;
  std::string detail;  // one line for the report
  bool moved = false;  // beyond the combined standard error (or any change, for counts)
};

// Per curve: at every env-step count of the reference curve that the new one
// covers, the new curve's value there (it holds its last point, as the
// curves' own resampling does) against the reference's; a point moved when
// |new - ref| > sqrt(se_new^2 + se_ref^2) (with one seed both are 0: any
// difference). The curve moved when its last common point did; the detail
// counts the points that moved. Curves in only one folder are reported.
// Per summary row: the final evaluation return the same way; the selected
// setting, the seeds that reached the goal and the median steps to goal when
// they changed.
std::vector<Change> CompareResults(const Results& fresh, const Results& reference);

struct Report {
  std::string text;
  int exit_code = 0;  // 1 when a claim that held in the reference no longer holds
};
Report MakeReport(const Results& fresh, const Results& reference, const ClaimOptions& options);
// The claims of one folder alone, with their numbers (the index page of
// make reproduce-all); exit_code 0.
Report ClaimsReport(const Results& r, const ClaimOptions& options);

}  // namespace hrlq::compare
