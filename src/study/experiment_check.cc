#include "study/experiment_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "control/policy_io.h"
#include "core/error.h"
#include "io/yaml_tree.h"
#include "task/path_io.h"

namespace hrlq {

std::string StageField(const ExperimentStage& s) { return fmt::format("stages[{}]", s.index); }

namespace {

// Where a config field is set for a stage: its grid axis, the stage entry,
// the defaults; the stage's line otherwise.
int FieldLine(const ExperimentStage& stage, const YAML::Node& stage_node, const YAML::Node& defaults,
              const std::string& key) {
  for (const auto& a : stage.grid)
    if (a.field == key) return a.line;
  if (int l = KeyLine(stage_node, key)) return l;
  if (int l = KeyLine(defaults, key)) return l;
  return stage.line;
}

}  // namespace

void CheckStageRuns(const Experiment& e, const std::vector<YAML::Node>& stage_nodes, const YAML::Node& defaults) {
  const std::string& source = e.source;
  // Every config any stage could run: each stage's settings, for every setting
  // its inherit_from stage could select.
  const int n = static_cast<int>(e.stages.size());
  std::vector<std::vector<StageSetting>> possible(n);
  std::map<std::string, bool> files_checked;
  std::map<std::string, TransferableLowLevel> low_levels;  // init_policy files, by name
  // Per stage, per setting id: the policy its runs start from (zero weights),
  // whose low level a stage with init_from reuses.
  std::vector<std::map<std::string, HierarchicalPolicy>> outputs(n);
  for (int i : e.order) {
    const ExperimentStage& st = e.stages[i];
    const std::string field = StageField(st);
    // Pairs (low-level source setting, setting of this stage) that can occur.
    std::vector<std::pair<const StageSetting*, StageSetting>> pairs;
    if (st.inherit_dep < 0) {
      for (StageSetting& s : ExpandSettings(e, st, nullptr).settings) pairs.emplace_back(nullptr, std::move(s));
    } else {
      for (const StageSetting& w : possible[st.inherit_dep]) {
        for (StageSetting& s : ExpandSettings(e, st, &w.config).settings) pairs.emplace_back(&w, std::move(s));
        if (pairs.size() > static_cast<size_t>(kMaxStageSettings))
          throw InputError(source, st.line, field,
                           fmt::format("more than {} possible settings (its grid times the settings of {}); "
                                       "make the grids smaller",
                                       kMaxStageSettings, st.inherit_from));
      }
    }
    if (st.init_dep >= 0) {
      // The low level comes from init_from's winner: it must fit, by the very
      // check the run makes at its start (StartingPolicy), with its message.
      // With inherit_from = init_from, the setting came from that very
      // winner; otherwise any of init_from's settings may meet any of these.
      const ExperimentStage& d = e.stages[st.init_dep];
      auto check = [&](const StageSetting& w, const StageSetting& s) {
        const std::string planned =
            (RunDir(e.results_dir, d.name, w.id, WinnerSeeds(d).front()) / "policy.json").string();
        const TransferableLowLevel low = PlannedLowLevel(outputs[st.init_dep].at(w.id), planned);
        try {
          outputs[i].emplace(s.id, StartingPolicy(s.config, &low));
        } catch (const InputError& ie) {
          throw InputError(source, KeyLine(stage_nodes[i], "init_from"), field + ".init_from",
                           fmt::format("the low level of {} (setting {}) cannot be reused by setting {}: {}", d.name,
                                       w.id, s.id, ie.what()));
        }
      };
      for (const auto& [w, s] : pairs) {
        if (st.inherit_dep == st.init_dep) {
          check(*w, s);
        } else {
          for (const StageSetting& x : possible[st.init_dep]) check(x, s);
        }
      }
      // Every run needs the dependency's run with the same seed.
      const std::vector<uint64_t> have = WinnerSeeds(d);
      for (uint64_t s : WinnerSeeds(st))
        if (std::find(have.begin(), have.end(), s) == have.end())
          throw InputError(source, KeyLine(stage_nodes[i], "init_from"), field + ".init_from",
                           fmt::format("seed {} has no run in {} (its seeds and sweep_seeds); each run starts "
                                       "from the policy of the same seed",
                                       s, d.name));
    }
    std::set<std::string> ids;
    for (auto& [w, s] : pairs)
      if (ids.insert(s.id).second) possible[i].push_back(std::move(s));
    // Selection among several settings needs evaluations.
    if (possible[i].size() > 1 || st.grid.size() > 0)
      for (const auto& s : possible[i])
        if (s.config.ars.eval_episodes < 1)
          throw InputError(source, st.grid_line ? st.grid_line : st.line, field + ".ars.eval_episodes",
                           fmt::format("setting {}: selection by {} needs evaluations, but ars.eval_episodes is 0",
                                       s.id, ToString(st.select.by)));
    // Files the runs read.
    for (const auto& s : possible[i]) {
      const TrainingConfig& c = s.config;
      if (c.task == LearningTask::kPath && !files_checked.count("path:" + c.path)) {
        files_checked["path:" + c.path] = true;
        try {
          LoadPathFile(c.path);
        } catch (const InputError& ie) {
          throw InputError(source, FieldLine(st, stage_nodes[i], defaults, "path"), field + ".path",
                           "path file: " + std::string(ie.what()));
        }
      }
      if (st.init_from.empty() && !c.init_policy.empty()) {
        for (uint64_t seed : WinnerSeeds(st)) {  // "{seed}" names a file per seed
          const std::string file = InitPolicyForSeed(c.init_policy, seed);
          const int line = FieldLine(st, stage_nodes[i], defaults, "init_policy");
          auto low = low_levels.find(file);
          if (low == low_levels.end()) {
            try {
              low = low_levels.emplace(file, LoadLowLevel(file)).first;
            } catch (const InputError& ie) {
              throw InputError(source, line, field + ".init_policy", "policy file: " + std::string(ie.what()));
            }
          }
          // The check the run makes at its start, with its message.
          try {
            outputs[i].emplace(s.id, StartingPolicy(c, &low->second));
          } catch (const InputError& ie) {
            throw InputError(
                source, line, field + ".init_policy",
                fmt::format("setting {}, seed {}: the low level cannot be reused: {}", s.id, seed, ie.what()));
          }
        }
      } else if (st.init_dep < 0) {
        outputs[i].emplace(s.id, StartingPolicy(c, nullptr));
      }
    }
  }
}

}  // namespace hrlq
