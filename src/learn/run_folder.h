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
#include <optional>
#include <string>
#include <vector>

#include "control/hierarchical_policy.h"
#include "core/csv.h"
#include "core/folder_lock.h"
#include "learn/training_config.h"

namespace hrlq {

struct RunSpec;

// The identity of a run: what makes two runs the same run whatever they or
// their files are called. Schema 2 (kRunIdentitySchema): FNV-1a 64 of the
// schema's name and the config's full text (every field, defaults
// included) without its name, with the path by its geometry
// (PathGeometryHash) and the initial policy by its bytes; budget-free:
// without max_iterations, max_env_steps and stop_at_goal (two such runs
// train the same iterations, one stops later). 16 hex digits.
// A new policy's config without a pmtg section counts as one naming the
// default PMTG. Schema 1 was the config text's hash alone (manifests
// before the schema have only config_hash): such a folder's identity is
// recomputed from its config.yaml, as today's reader resolves it (its PMTG,
// when the section is absent, from its policy file: the default of its
// day), and its manifest's path and policy hashes, so that old and
// committed runs still match. A change of
// what the identity covers bumps the schema; a manifest of a later schema
// than this program's is another config.
inline constexpr int kRunIdentitySchema = 2;
std::string RunIdentity(TrainingConfig config, const std::string& path_hash, const std::string& init_policy_hash,
                        bool budget_free);

// Reads a run folder's manifest status ("running", "finished") and config
// hash (of its config.yaml's text as written); empty strings if there is
// none. Also what matching it to a spec needs: the folder's config as
// today's reader resolves it, with the manifest's budgets (none when it
// does not read), the hash of its config.yaml's bytes, the manifest's
// identity schema (1 before the schema), the iteration and steps of its
// checkpoint (-1: none), and the hashes of the initial policy and the path
// it was trained on (manifest; "" for folders written before they were
// recorded).
struct RunFolderInfo {
  std::string status;
  std::string config_hash;
  int64_t iterations = 0;
  int identity_schema = 1;
  std::optional<TrainingConfig> saved;
  std::string saved_text_hash;  // FNV-1a of config.yaml's bytes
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

// RunIdentity of a spec (its budgets included).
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
