#pragma once
// Running an experiment (study/experiment.h): every needed training run in
// dependency order, the selection of each stage's setting, and the
// aggregation of the final runs (study/aggregate.h). `hrl batch` is a thin
// wrapper around RunBatch.
//
// Results folder (results_dir, default results/<experiment>):
//   <stage>/<setting-id>/seed<k>/  one run (RunTraining owns its contents)
//   <stage>/selection.json, selection.md  which setting won and why
//   curves_<path>.csv, summary.csv, ratios.csv, summary.md  (aggregate.h)
//
// Order of work, per stage in dependency order: every setting on the sweep
// seeds; the selection; the winner on the final seeds that were not sweep
// seeds (the others are the same folders). Runs are done through a
// RunFunction (RunTraining in the CLI; anything in tests), which is called
// for every needed run, finished or not: it skips finished runs and resumes
// interrupted ones.
//
// Before anything runs, the plan is checked: a run folder holding another
// config, and (with --only) a dependency that is not finished, are errors.
// The experiment itself was validated when it was loaded.
//
// Under MPI every rank calls RunBatch with the same experiment; only the
// root writes and prints, and the decisions taken from files (the plan's
// checks, each stage's winner) are the root's, shared through
// BatchOptions::share_from_root, which also serves as a barrier after every
// run (so no rank reads a policy before the root has written it).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "learn/executor.h"
#include "learn/training_run.h"
#include "study/experiment.h"
#include "study/selection.h"

namespace hrlq {

using RunFunction = std::function<RunOutcome(const TrainingConfig&, const std::filesystem::path& run_dir)>;
using RunFolderReader = std::function<RunFolderInfo(const std::filesystem::path& run_dir)>;
// What a batch reads of a run folder by default: the RunFolder's own state
// (RunFolder::Info, the object RunTraining writes through).
inline RunFolderInfo ReadRunFolderState(const std::filesystem::path& run_dir) { return RunFolder(run_dir).Info(); }

struct BatchOptions {
  // Stages to run (names); empty: all. A stage's dependencies that are not
  // listed must already be finished (their winner and the runs it needs).
  std::vector<std::string> only;
  // Print the plan (runs, settings, seeds, done / partial / to do) and stop:
  // nothing runs, nothing is written.
  bool dry_run = false;
  // No runs: only the aggregation, from the finished final runs.
  bool aggregate_only = false;
  // Finished runs trained elsewhere (hrl train's run folders): a run of the
  // batch whose folder is empty and whose config is one of these but for its
  // name (RunIdentityHash) is copied from it (AdoptRunFolder) instead of
  // trained. The dry run names the run it would adopt.
  std::vector<AdoptableRun> adopt;
  // The experiment's folder, instead of the file's results_dir.
  std::filesystem::path results_dir;
  // Whether this process writes files and prints (Executor::IsRoot()).
  bool is_root = true;
  // Receives the batch's lines (plan, run start / finish, selections);
  // default: stdout. Only called on the root.
  std::function<void(const std::string&)> print;
  // Collective under MPI: returns the root's `value` on every rank. Default:
  // the value itself (one process).
  std::function<int64_t(int64_t)> share_from_root;

  bool IsValid(std::string* error) const;  // dry_run and aggregate_only exclude each other
};

enum class RunState { kToDo, kPartial, kDone };
std::string_view ToString(RunState s);  // "to do", "partial", "done"

struct BatchRun {
  std::string stage, setting;
  uint64_t seed = 0;
  bool sweep = false;  // part of the sweep (else a final seed of the winner)
  std::filesystem::path dir;
  RunState before = RunState::kToDo;  // as found (root's view)
  RunOutcome outcome;                 // from the RunFunction
};

struct BatchResult {
  std::vector<BatchRun> runs;                   // every RunFunction call, in order
  int trained = 0;                              // calls that trained (RunStatus::kFinished)
  int already_finished = 0;                     // calls that found the run finished
  std::map<std::string, Selection> selections;  // by stage (root only)
  std::map<std::string, std::string> winners;   // stage -> winning setting id
  std::vector<std::filesystem::path> written;   // selection and aggregate files (root)
  std::vector<std::string> plan;                // the plan's lines (dry run)
};

// Runs the experiment; see the top of this file. Throws InputError for a bad
// plan (before anything runs) or what the RunFunction throws.
BatchResult RunBatch(const Experiment& experiment, const BatchOptions& options, const RunFunction& run,
                     const RunFolderReader& read_folder = ReadRunFolderState);

// LoadExperiment(file), then RunBatch: a malformed file runs nothing.
BatchResult RunBatchFile(const std::filesystem::path& file, const BatchOptions& options, const RunFunction& run,
                         const RunFolderReader& read_folder = ReadRunFolderState);

// The label of a batch run in progress lines: its name without the
// experiment ("stage/setting/seed<k>" of "experiment/stage/setting/seed<k>").
std::string BatchRunLabel(const std::string& run_name);

// What `hrl batch` runs: RunBatchFile with each run trained by RunTraining on
// `executor` (labelled by BatchRunLabel; no per-iteration lines if `quiet`),
// and options.is_root and options.share_from_root taken from the executor.
// Collective under MPI.
BatchResult RunBatchFile(const std::filesystem::path& file, BatchOptions options, Executor& executor, bool quiet);

}  // namespace hrlq
