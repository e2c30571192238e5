#pragma once
// A training run's folder (the files are listed in learn/training_run.h): what
// is there (manifest, config, checkpoint), how it relates to a config (the
// same run, a longer budget of it, or another), the rows of progress.csv a
// resume keeps, and the manifest's time and machine entries.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "control/hierarchical_policy.h"
#include "core/csv.h"
#include "core/folder_lock.h"
#include "learn/training_config.h"

namespace hrlq {

struct RunSpec;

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
  // TrainingConfigHash of the folder's config.yaml as today's reader resolves
  // it: a field added since the run was trained reads as its default (the old
  // behaviour), so the run still matches the config it was trained with
  // although the saved text, and so config_hash, lack the field.
  std::string resolved_hash;
  int64_t checkpoint_iteration = -1;
  int64_t checkpoint_env_steps = -1;
  std::string init_policy_hash;
  std::string path_hash;  // PathGeometryHash of the run's path; "" in manifests written before it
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
FolderMatch MatchRunFolder(const RunSpec& spec, const RunFolderInfo& info, std::string* why);

// Whether `dir` is a run folder (it holds manifest.json and config.yaml).
bool IsRunFolder(const std::filesystem::path& dir);
// `dir` itself if it is a run folder, else the run folders below it (any
// depth, not inside a run folder), in name order; InputError naming `dir`
// if it is not a folder or holds none.
std::vector<std::filesystem::path> RunFoldersIn(const std::filesystem::path& dir);

// What makes two runs the same run whatever they are called: the config
// without its name, with the path file by its geometry (spec.path_hash)
// and the initial policy by its bytes (spec.init_policy_hash). 16 hex digits.
std::string RunIdentityHash(const RunSpec& spec);

// A finished run another command trained (hrl train's results/train/<name>)
// that a batch can take as one of its runs instead of training it again.
struct AdoptableRun {
  std::filesystem::path dir;
  std::string identity;  // RunIdentityHash of its config
};
// The finished runs among `dirs` whose folder is consistent (the manifest's
// config hash is its config.yaml's, and the path and initial policy it was
// trained on are unchanged); the others are left out, each with a warning.
std::vector<AdoptableRun> AdoptableRuns(const std::vector<std::filesystem::path>& dirs);
// The first of `runs` that is the run of `config`, or nullptr.
const AdoptableRun* FindAdoptable(const std::vector<AdoptableRun>& runs, const RunSpec& spec);
// Copies the run folder `from` into the empty `to` as the run of `config`
// (the same run under another name): its files as they are, but config.yaml
// (config's text) and the manifest (config_hash and name of `config`,
// "adopted_from": `from`). Written atomically, file by file, the manifest
// last, so that an interrupted adoption leaves no finished-looking folder.
void AdoptRunFolder(const std::filesystem::path& from, const TrainingConfig& config, const std::filesystem::path& to);

// The text of progress.csv to keep when resuming at checkpoint iteration
// `iteration`: the header and the rows of iterations 1..iteration, as they
// are (evaluation cells may be NaN). Throws InputError, before anything is
// written, if the file is missing or rows are missing. Not resuming: the
// header alone.
std::string KeptProgressRows(const std::filesystem::path& progress_csv, const std::vector<std::string>& header,
                             bool resumed, int64_t iteration);

// A run folder as its writer sees it: the one writer of its manifest,
// config.yaml, progress.csv and policy.json (the checkpoint is the
// trainer's, at checkpoint()). Root only under MPI.
//   Lock()          one writer per folder (core/folder_lock.h), before Info();
//   Info()          what is there (ReadRunFolder);
//   Start()         config.yaml, the manifest saying running, progress.csv
//                   with the rows a resume keeps (checked before anything is
//                   written), then open for appending;
//   AppendProgress  one row per iteration, flushed;
//   WritePolicy     the current (at the end: final) policy;
//   Finish          the manifest saying finished, with the run's numbers;
//   MarkFailed      the manifest saying failed, with the error (never throws:
//                   the original error is the one to report).
class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path manifest() const { return dir_ / "manifest.json"; }
  std::filesystem::path progress_csv() const { return dir_ / "progress.csv"; }
  std::filesystem::path checkpoint() const { return dir_ / "checkpoint.json"; }
  std::filesystem::path policy() const { return dir_ / "policy.json"; }
  std::filesystem::path eval_trajectory() const { return dir_ / "eval_trajectory.csv"; }

  void Lock();
  RunFolderInfo Info() const { return ReadRunFolder(dir_); }
  // `manifest` holds the run's entries (status running); resumed: the
  // progress rows up to `iteration` are kept.
  void Start(const RunSpec& spec, nlohmann::json manifest, bool resumed, int64_t iteration);
  void AppendProgress(const std::vector<double>& row);
  void CloseProgress();
  void WritePolicy(const HierarchicalPolicy& policy) const;
  // Sets status finished, finished_at and `fields`, and writes the manifest.
  void Finish(const nlohmann::json& fields);
  void MarkFailed(const std::string& error, int64_t iterations) noexcept;

 private:
  std::filesystem::path dir_;
  std::unique_ptr<FolderLock> lock_;
  nlohmann::json manifest_;
  std::unique_ptr<std::ofstream> csv_out_;
  std::unique_ptr<CsvWriter> csv_;
};

// "2026-01-31T12:00:00Z" (UTC, now).
std::string NowIso();
// {"hostname", "cpu", "hardware_threads"} of this machine, for manifests.
nlohmann::json MachineJson();

}  // namespace hrlq
