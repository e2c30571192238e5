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
#include <filesystem>
#include <functional>
#include <string>

#include "control/policy_io.h"
#include "learn/executor.h"
#include "learn/run_folder.h"
#include "learn/run_spec.h"
#include "learn/trainer.h"
#include "learn/training_config.h"

namespace hrlq {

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
  double wall_s = 0;                    // of this call
  int64_t resumed_from_iteration = -1;  // -1: fresh start
  std::filesystem::path policy_file;
};

// The policy a run of `config` starts from, before any random initial
// weights: a new one of the config's shapes, or, with `low` (what the
// config's init_policy holds), `low` under a new high level. The one place
// that decides whether a low level fits a config: throws InputError naming
// low.source and the first field that differs (TransferLowLevel), the
// message a run gives at its start and the experiment check before any run.
HierarchicalPolicy StartingPolicy(const TrainingConfig& config, const TransferableLowLevel* low);

// The low level `policy` would hand to a transfer, as if read from `source`:
// for checking a stage against a dependency's policy that is not trained yet
// (its shapes and PMTG are known from its config; its weights do not matter).
TransferableLowLevel PlannedLowLevel(const HierarchicalPolicy& policy, const std::string& source);

// Runs (or resumes, or skips) the run of `spec` in `run_dir`: the problem,
// the folder's lock and match, the starting state, the training with its
// progress rows and checkpoints, the final policy and episode, the manifest
// (RunFolder writes every file). Collective under MPI: every rank calls it;
// only the root writes.
RunOutcome RunTraining(const RunSpec& spec, const std::filesystem::path& run_dir, Executor& executor,
                       const RunOptions& options = {});
// The same, resolving `config` first (ResolveRun).
RunOutcome RunTraining(const TrainingConfig& config, const std::filesystem::path& run_dir, Executor& executor,
                       const RunOptions& options = {});

}  // namespace hrlq
