#pragma once
// One training run: a config (YAML), a run folder, and ARS until the budget,
// with checkpoints and resume. `hrl train` runs one; `hrl batch` many.
//
// Run folder (all files written atomically; documented in results/README.md):
//   config.yaml      the resolved config (every field, defaults included)
//   manifest.json    project version, config hash, seed, start and end times,
//                    machine, executor, status (running | finished), budgets
//   progress.csv     one row per iteration (IterationReport::CsvHeader())
//   checkpoint.json  ARS options and state, every checkpoint_every iterations
//                    and at the end (resume point)
//   policy.json      the current policy (written with each checkpoint; the
//                    final policy when status is finished)
//   eval_trajectory.csv  one recorded evaluation episode of the final policy
//                        (path tasks)
//
// Resume: a folder whose manifest says finished with the same config hash is
// left alone; one with a checkpoint of the same config hash continues from it
// (progress rows past the checkpoint are dropped), giving bit-identical
// results to an uninterrupted run; a folder of the same config with a
// smaller budget continues from its last checkpoint (a longer run, identical
// to one with the longer budget from the start); a folder of another config,
// or one trained from an initial policy file that has changed since, is an
// error.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "control/expert_reward.h"
#include "io/yaml_fields.h"
#include "learn/ars.h"
#include "learn/executor.h"
#include "learn/trainer.h"
#include "sim/sim_options.h"

namespace hrlq {

struct TrainingConfig {
  std::string name = "run";
  // Policy.
  std::string method = "latent";  // flat | expert | latent
  int latent_dim = 4;             // latent only
  bool high_level_bias = false;
  bool low_level_bias = false;
  // Task.
  std::string task = "path";  // path | expert_pretrain
  std::string path;           // path file (task path)
  // Episode length for training, s; 0: the path file's time limit.
  double episode_time_limit_s = 0;
  // End an episode (training and evaluation) that has not advanced
  // no_progress_m along the path for no_progress_s seconds (0: never, the
  // paper's rule). See PathTaskOptions.
  double no_progress_s = 0;
  double no_progress_m = 0.1;
  // Initialisation: a policy file whose low level is reused under a fresh
  // high level (transfer, expert high-level training); "" = zeros.
  std::string init_policy;
  // Parameter blocks held fixed: [low_level] for transfer.
  std::vector<std::string> freeze;
  ArsOptions ars;
  // Budgets (at least one): iterations, training environment steps.
  int64_t max_iterations = 100;
  int64_t max_env_steps = 0;
  int64_t checkpoint_every = 10;
  SimOptions sim;
  ExpertRewardOptions expert;  // task expert_pretrain

  bool IsValid(std::string* error) const;
};

void VisitTrainingConfig(YamlFields& f, TrainingConfig* c);
// Throws InputError naming the file, line and field.
TrainingConfig TrainingConfigFromYaml(const YAML::Node& node, const std::string& source);
TrainingConfig LoadTrainingConfig(const std::string& path);
// A config file given to `hrl train`: as LoadTrainingConfig, and its name
// must be one folder name (it becomes results/train/<name>; hrl batch names
// its runs <experiment>/<stage>/<setting>/seed<k> from checked parts).
TrainingConfig LoadStandaloneTrainingConfig(const std::string& path);
YAML::Node TrainingConfigToYaml(const TrainingConfig& c);
std::string TrainingConfigText(const TrainingConfig& c);  // the YAML, as saved
// 16 hex digits (FNV-1a 64 of TrainingConfigText), identifies a config.
std::string TrainingConfigHash(const TrainingConfig& c);

struct RunOptions {
  bool quiet = false;    // no progress lines
  bool restart = false;  // discard a previous run in the folder
  // Called with each progress line (root only); default prints to stdout.
  std::function<void(const std::string&)> print;
  // Label for progress lines, e.g. "latent/path1/seed3".
  std::string label;
};

enum class RunStatus { kFinished, kAlreadyFinished };

struct RunOutcome {
  RunStatus status = RunStatus::kFinished;
  int64_t iterations = 0;
  int64_t env_steps = 0;       // training (perturbed) episodes' steps
  int64_t eval_env_steps = 0;  // evaluation episodes' steps
  double final_eval_return = 0;
  double final_eval_progress = 0;
  double wall_s = 0;  // of this call
  int64_t resumed_from_iteration = -1;  // -1: fresh start
  std::filesystem::path policy_file;
};

// Runs (or resumes, or skips) the run of `config` in `run_dir`. Collective
// under MPI: every rank calls it; only the root writes.
RunOutcome RunTraining(const TrainingConfig& config, const std::filesystem::path& run_dir, Executor& executor,
                       const RunOptions& options = {});

// Hash of the config without its budgets (max_iterations, max_env_steps):
// two configs with the same budget-free hash train the same sequence of
// iterations, one just stops later.
std::string TrainingConfigBudgetFreeHash(const TrainingConfig& c);
// 16 hex digits (FNV-1a 64) of a file's bytes; "" if it cannot be read.
std::string FileHash(const std::filesystem::path& file);

// Reads a run folder's manifest status ("running", "finished") and config
// hash; empty strings if there is none. Also what a budget extension needs:
// the budget-free hash of the folder's config.yaml, the iteration and steps
// of its checkpoint (-1: none), and the hash of the initial policy it was
// trained from (manifest; "" for folders written before it was recorded).
struct RunFolderInfo {
  std::string status;
  std::string config_hash;
  int64_t iterations = 0;
  std::string budget_free_hash;
  int64_t checkpoint_iteration = -1;
  int64_t checkpoint_env_steps = -1;
  std::string init_policy_hash;
};
RunFolderInfo ReadRunFolder(const std::filesystem::path& run_dir);

// How a run folder relates to a config:
//   kEmpty        no run there;
//   kSame         a run of this config (finished, or interrupted: resume);
//   kLongerBudget a run of this config with other budgets whose checkpoint
//                 is within this config's budget: it continues from the
//                 checkpoint, with the result a run with this budget from the
//                 start would have had (a longer run of a finished one);
//   kOther        anything else (*why says what: another config, a budget
//                 the run already went past, a changed initial policy).
enum class FolderMatch { kEmpty, kSame, kLongerBudget, kOther };
FolderMatch MatchRunFolder(const TrainingConfig& config, const RunFolderInfo& info, std::string* why);

}  // namespace hrlq
