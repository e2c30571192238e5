#pragma once
// Experiment files: the paper's comparison as data (bench/experiments/*.yaml; the format
// is documented in bench/EXPERIMENTS.md).
//
// An experiment is a list of stages. A stage trains one method on one task
// from a TrainingConfig (the experiment's `defaults` overlaid with the
// stage's own fields), over an optional grid of hyper-parameters: every
// combination of the grid's axes is a *setting*. Each setting is trained on
// the stage's sweep seeds, the settings are compared by the stage's selection
// rule, and the winning setting is trained on the stage's final seeds (runs
// already done in the sweep are the same folders, so they are reused). A stage
// may start its policies from another stage's (`init_from`: the final
// policy.json of that stage's winning setting, same seed) and copy fields
// of another stage's winning config (`inherit_from`, `inherit`), which
// orders the stages.
//
// Loading validates everything that can be known before training: every
// field of every section, every expanded config (for every setting the
// dependencies could select), the dependency graph, seeds, that path and
// policy files exist and parse. A malformed file throws one InputError
// "file:line: field: problem" and nothing runs.
//
//   Experiment e = LoadExperiment("bench/experiments/paper.yaml");
//   for (int s : e.order) { const ExperimentStage& st = e.stages[s]; ... }
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "learn/training_run.h"

namespace hrlq {

// How the settings of a stage are compared (on its sweep seeds).
enum class SelectionMetric {
  // Mean over the sweep seeds of each run's final evaluation return (the
  // mean of its last `last_evals` finite evaluations). Higher wins.
  kFinalEvalReturn,
  // Mean over the sweep seeds of each run's evaluation return averaged over
  // training, every evaluation weighted by the env steps of its iteration
  // (the area under the learning curve divided by its length). Higher wins:
  // it rewards learning fast as well as well.
  kAreaUnderCurve,
  // Training env steps until the first evaluation that reached the goal
  // (eval_success > 0.5, a majority of its episodes). More seeds that
  // reached it wins; then the fewer mean steps over those seeds; then the
  // higher final evaluation return.
  kStepsToSuccess,
};
std::string_view ToString(SelectionMetric m);  // "final_eval_return", ...
std::optional<SelectionMetric> SelectionMetricFromString(std::string_view s);

struct SelectionRule {
  SelectionMetric by = SelectionMetric::kFinalEvalReturn;
  // Evaluations averaged for a run's final evaluation return (>= 1): more
  // smooths the noise of a single evaluation episode.
  int last_evals = 1;

  bool IsValid(std::string* error) const;
};

// One axis of a stage's grid: a dotted TrainingConfig field and its values.
struct GridAxis {
  std::string field;               // e.g. "ars.num_directions"
  std::vector<YAML::Node> values;  // as written, in file order
  int line = 0;                    // of the axis in the experiment file
};

// One point of a stage's grid: the complete config of its runs except the
// per-run fields (name, ars.seed, init_policy), which RunConfig() sets.
struct StageSetting {
  std::string id;  // e.g. "N16_b8_lr0.02_nu0.03_k4" (see SettingId)
  int index = 0;   // position in the grid's expansion order: the tie-break
  // Grid axis -> value as written, in axis order (empty without a grid).
  std::vector<std::pair<std::string, std::string>> values;
  TrainingConfig config;
};

// A grid combination left out because its config is invalid (only with
// skip_invalid_settings).
struct SkippedSetting {
  std::string values;  // "ars.num_directions=4, ars.top_directions=8"
  std::string reason;  // the config's validation error
};

struct StageSettings {
  std::vector<StageSetting> settings;  // at least one
  std::vector<SkippedSetting> skipped;
};

// The most settings a stage may have (its grid, times the settings it may
// inherit from): each is a config to build and check, and a folder per seed.
inline constexpr int kMaxStageSettings = 10000;

struct ExperimentStage {
  std::string name;
  std::string description;
  int index = 0;  // in the file
  int line = 0;   // of the stage's entry
  // "" or the stage whose winning setting's final policies initialise this
  // stage's runs (same seed).
  std::string init_from;
  // Fields copied from the winning config of stage `inherit_from` (default:
  // init_from) before the grid applies: dotted names; default with init_from:
  // latent_dim, low_level_bias, the fields the shape of a low level depends
  // on. E.g. a path-2 stage taking its ARS hyper-parameters from the same
  // method's path-1 winner.
  std::vector<std::string> inherit;
  std::string inherit_from;  // "" (nothing inherited) or a stage
  // The stage graph's (study/stage_graph.h) indices of init_from's and
  // inherit_from's stages, -1 for none.
  int init_dep = -1;
  int inherit_dep = -1;
  std::vector<GridAxis> grid;
  int grid_line = 0;
  bool skip_invalid_settings = false;
  std::vector<uint64_t> sweep_seeds;  // settings are compared on these
  std::vector<uint64_t> seeds;        // the winner is trained on these
  SelectionRule select;
  // The stage's config overrides as written (defaults overlaid with the
  // stage's TrainingConfig fields), before inheritance and the grid.
  YAML::Node config_node;
};

struct Experiment {
  std::string name;
  std::string description;
  std::string source;  // the file, for messages
  // Where the experiment's folder goes: `results_dir` of the file, default
  // "results/<name>"; relative to the working directory.
  std::filesystem::path results_dir;
  std::vector<ExperimentStage> stages;  // file order
  std::vector<int> order;               // stage indices, dependencies first

  // nullptr if there is no such stage.
  const ExperimentStage* Find(std::string_view stage_name) const;
};

// Parses and validates an experiment (see the top of this file); throws
// InputError for the first problem.
Experiment ParseExperiment(const std::string& text, const std::string& source);
Experiment LoadExperiment(const std::filesystem::path& file);

// The settings of `stage`: the grid applied to the stage's config, after the
// inherited fields of `inherit_winner` (the config of inherit_from's winning
// setting; nullptr without inherit_from). Throws InputError for an invalid
// combination unless the stage skips them. Settings come in expansion order:
// the first axis varies slowest.
StageSettings ExpandSettings(const Experiment& experiment, const ExperimentStage& stage,
                             const TrainingConfig* inherit_winner);

// A short, stable, readable name of a config's hyper-parameters: ARS's
// N (directions), b (directions used by the update), lr (step size), nu
// (noise), k (latent dimension, latent method only), then any other grid
// axis as <last name component><value>, e.g. "N16_b8_lr0.02_nu0.03_k4",
// "N8_b8_lr0.01_nu0.05_versionV1". Numbers are written in their shortest
// exact form; characters outside [A-Za-z0-9.-] become '-'.
std::string SettingId(const TrainingConfig& config, const std::vector<std::string>& extra_fields);

// results_dir/<stage>/<setting-id>/seed<k>
std::filesystem::path RunDir(const std::filesystem::path& results_dir, const std::string& stage,
                             const std::string& setting_id, uint64_t seed);

// The config of one run: the setting's, named "<experiment>/<stage>/<setting>/seed<k>",
// ars.seed = k, and with init_from, init_policy = the policy.json of the
// dependency's run for k (its winning setting `dependency_setting_id`);
// without it, a hand-written init_policy with "{seed}" in it names each
// seed's own file (InitPolicyForSeed).
TrainingConfig RunConfig(const Experiment& experiment, const ExperimentStage& stage, const StageSetting& setting,
                         uint64_t seed, const std::filesystem::path& results_dir,
                         const std::string& dependency_setting_id);

// A hand-written init_policy for seed k: every "{seed}" replaced by k (so
// that one stage reuses each seed's own low level from another experiment's
// results); a name without it is every seed's.
std::string InitPolicyForSeed(const std::string& init_policy, uint64_t seed);

// Seeds run with the winning setting: sweep_seeds, then seeds not among them.
std::vector<uint64_t> WinnerSeeds(const ExperimentStage& stage);

}  // namespace hrlq
