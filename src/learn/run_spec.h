#pragma once
// A run resolved once, at the edge. `hrl train`, `hrl batch` and the folder
// readers build a RunSpec from a config: the config itself, the path file
// parsed, the initial policy's low level loaded, and the hashes that
// identify the run (config, path geometry, initial policy bytes, identity).
// Each file is opened once, here; nothing below (the problem, the run
// folder's match, the manifest, the trainer) opens a file by name.
#include <map>
#include <memory>
#include <string>

#include "control/policy_io.h"
#include "learn/training_config.h"
#include "task/path.h"

namespace hrlq {

struct RunSpec {
  TrainingConfig config;
  // config.path parsed; null when the config names none (or, for a task
  // without a path, names one that does not read).
  std::shared_ptr<const Path> path;
  // config.init_policy's low level; null without one (or, when probing, when
  // the file is not there yet).
  std::shared_ptr<const TransferableLowLevel> init_low_level;
  std::string path_hash;             // PathGeometryHash of *path; "" without
  std::string init_policy_hash;      // FNV-1a of the initial policy's bytes; "" without
  std::string config_hash;           // TrainingConfigHash(config): its text's, as config.yaml has it
  std::string identity;              // RunIdentity (learn/run_folder.h): the run whatever it is called
  std::string budget_free_identity;  // the same without budgets
};

// Path files parsed once for many runs (a batch's runs share a few paths).
// Path files are inputs that do not change during a command; policy files
// can (a stage's initial policy is its dependency's output), so they are
// never cached.
class PathCache {
 public:
  // The parsed path (InputError naming the file if it does not read).
  std::shared_ptr<const Path> Get(const std::string& file);

 private:
  std::map<std::string, std::shared_ptr<const Path>> paths_;
};

enum class ResolveMode {
  // Training: the path (task path) and the initial policy must read.
  kTrain,
  // Probing a folder (is this run done?): an initial policy that is not
  // there yet (a dependency not trained) leaves init_policy_hash empty.
  kProbe,
};

// Validates `config` (InputError naming config.name) and reads the files it
// names (InputError naming the file, line and field).
RunSpec ResolveRun(TrainingConfig config, PathCache* paths = nullptr, ResolveMode mode = ResolveMode::kTrain);

}  // namespace hrlq
