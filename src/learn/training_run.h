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
// results to an uninterrupted run; a folder of another config is an error.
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
  int64_t env_steps = 0;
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

// Reads a run folder's manifest status ("running", "finished") and config
// hash; empty strings if there is none.
struct RunFolderInfo {
  std::string status;
  std::string config_hash;
  int64_t iterations = 0;
};
RunFolderInfo ReadRunFolder(const std::filesystem::path& run_dir);

}  // namespace hrlq
