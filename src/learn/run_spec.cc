#include "learn/run_spec.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "learn/run_folder.h"
#include "task/path_io.h"

namespace hrlq {

std::shared_ptr<const Path> PathCache::Get(const std::string& file) {
  auto it = paths_.find(file);
  if (it == paths_.end()) it = paths_.emplace(file, LoadPathFile(file)).first;
  return it->second;
}

RunSpec ResolveRun(TrainingConfig config, PathCache* paths, ResolveMode mode) {
  std::string err;
  if (!config.IsValid(&err)) throw InputError(config.name, 0, "", err);
  RunSpec s;
  s.config = std::move(config);
  const TrainingConfig& c = s.config;
  if (!c.path.empty()) {
    PathCache local;
    try {
      s.path = (paths ? paths : &local)->Get(c.path);
    } catch (const InputError&) {
      // A task without a path (expert pre-training) does not need the file.
      if (c.task == LearningTask::kPath) throw;
    }
    if (s.path) s.path_hash = PathGeometryHash(*s.path);
  }
  if (!c.init_policy.empty()) {
    std::string bytes;
    bool read = true;
    try {
      bytes = ReadFileOrThrow(c.init_policy, InputKind::kPolicy);
    } catch (const InputError&) {
      if (mode == ResolveMode::kTrain) throw;
      read = false;
    }
    if (read) {
      s.init_policy_hash = FileHashOfText(bytes);
      if (mode == ResolveMode::kTrain)
        s.init_low_level = std::make_shared<const TransferableLowLevel>(ParseLowLevel(bytes, c.init_policy));
    }
  }
  s.config_hash = TrainingConfigHash(c);
  s.identity = RunIdentity(c, s.path_hash, s.init_policy_hash, false);
  s.budget_free_identity = RunIdentity(c, s.path_hash, s.init_policy_hash, true);
  return s;
}

}  // namespace hrlq
