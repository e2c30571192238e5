#pragma once
// A training run's config: the struct, its validation, its one visitor (YAML
// in and out: every field is written, defaults included), and the hashes of
// its text and of a path's geometry (a run's identity, built from them, is
// in learn/run_folder.h). The format is documented in bench/EXPERIMENTS.md.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "control/expert_reward.h"
#include "control/hierarchical_policy.h"
#include "io/yaml_fields.h"
#include "learn/ars.h"
#include "learn/locomotion_problem.h"
#include "sim/sim_options.h"
#include "task/path.h"

namespace hrlq {

struct TrainingConfig {
  std::string name = "run";
  // Policy.
  PolicyMethod method = PolicyMethod::kLatent;  // "flat" | "expert" | "latent"
  int latent_dim = 4;                           // latent only
  bool high_level_bias = false;
  bool low_level_bias = false;
  // Expert only: a mirror-symmetric low level (PolicySpec::low_level_mirror,
  // a declared variant, not the paper's). Set on the pre-training; a stage
  // that reuses the low level gets it from the policy file.
  bool low_level_mirror = false;
  // What the high level (flat: its first four inputs) sees: "pose", the
  // paper's world pose, or "path", the pose in the path's frame (a declared
  // variant; PolicySpec::high_level_input). Task path only.
  HighLevelInput high_level_input = HighLevelInput::kPose;
  // Task.
  LearningTask task = LearningTask::kPath;  // "path" | "expert_pretrain"
  std::string path;                         // path file (task path)
  // Episode length, s, of training and (unless eval_time_limit_s is set)
  // evaluation episodes; 0: the path file's time limit.
  double episode_time_limit_s = 0;
  // Episode length of the evaluation episodes (the learning curve, the
  // recorded final episode), s; 0: as the training episodes. With
  // episode_time_limit_s longer than the path's limit and this at the
  // path's, training episodes run on past the limit while the goal is
  // judged within it.
  double eval_time_limit_s = 0;
  // End an episode (training and evaluation) that has not advanced
  // no_progress_m along the path for no_progress_s seconds (0: never, the
  // paper's rule). See PathTaskOptions.
  double no_progress_s = 0;
  double no_progress_m = 0.1;
  // Initialisation: a policy file whose low level is reused under a fresh
  // high level (transfer, expert high-level training); "" = zeros.
  std::string init_policy;
  // The high level's initial weights drawn from N(0, std^2) (a stream of
  // ars.seed) instead of zeros. With both levels at zero the latent channel
  // starts at a saddle: a command is 0 whatever the pose, so perturbing the
  // low level's command weights changes nothing, and perturbing the high
  // level changes nothing while those weights are 0. 0 (default): zeros, as
  // ARS starts.
  double high_level_init_std = 0;
  // The low level's weights on the command inputs (the last CommandDim()
  // columns of low_level.weights) drawn from N(0, std^2) (another stream of
  // ars.seed) instead of zeros, the rest of the low level at zero: from the
  // first update every command moves the PMTG's parameters, so the low level
  // starts with a repertoire for ARS to shape rather than none. A new low
  // level only (not with init_policy). 0 (default): zeros.
  double low_level_command_init_std = 0;
  // Parameter blocks held fixed: [low_level] for transfer.
  std::vector<std::string> freeze;
  ArsOptions ars;
  // Budgets (at least one): iterations, training environment steps.
  int64_t max_iterations = 100;
  int64_t max_env_steps = 0;
  int64_t checkpoint_every = 10;
  // Stop after the first evaluation that reaches the goal (eval_success >
  // 0.5, the rule of steps_to_success): the steps until the goal, the
  // learning curve up to there and the final policy (the one evaluated) are
  // those of the same run without it, which would go on to the budget. For
  // experiments that measure steps until the goal and need no more (the
  // transfer stages). Task path only. Like the budgets, not part of the
  // budget-free identity: such a run can be continued with a larger budget
  // or without the stop.
  bool stop_at_goal = false;
  SimOptions sim;
  ExpertRewardOptions expert;  // task expert_pretrain
  // The PMTG of a new policy (section pmtg: every PmtgOptions field but
  // control_period_s, which is the sim's; absent fields keep their
  // defaults). Absent: the defaults, or, with init_policy, the transferred
  // low level's PMTG (a low level runs only on the PMTG it was trained on).
  // Written when present.
  std::optional<PmtgOptions> pmtg;

  bool IsValid(std::string* error) const;
};

void VisitTrainingConfig(YamlFields& f, TrainingConfig* c);
// Throws InputError naming the file, line and field.
TrainingConfig TrainingConfigFromYaml(const YAML::Node& node, const std::string& source);
TrainingConfig LoadTrainingConfig(const std::string& path);
// A config file given to `hrl train`: as LoadTrainingConfig; without a
// `name` field its name is the file's without the extension
// (examples/flat.yaml: flat). The name must be one folder name (it becomes results/train/<name>; hrl batch names
// its runs <experiment>/<stage>/<setting>/seed<k> from checked parts). With
// `name_is_folder` false (hrl train --out: the name names no folder) it may
// also be such a path of folder names, so that a batch run's own
// config.yaml trains (or continues) that run.
TrainingConfig LoadStandaloneTrainingConfig(const std::string& path, bool name_is_folder = true);
YAML::Node TrainingConfigToYaml(const TrainingConfig& c);
std::string TrainingConfigText(const TrainingConfig& c);  // the YAML, as saved
// 16 hex digits (FNV-1a 64 of TrainingConfigText), identifies a config.
std::string TrainingConfigHash(const TrainingConfig& c);

// 16 hex digits (FNV-1a 64) of `text`, as TrainingConfigHash hashes a config's.
std::string FileHashOfText(const std::string& text);
// 16 hex digits (FNV-1a 64) of the geometry of a path: its parsed spec
// (centreline kind, points, resolution, width, start, goal radius, time
// limit), so that a path file's comments and formatting do not count. A
// run's config names its path file, not its contents: the manifest keeps
// this hash so that a run is not resumed or reused on a path whose geometry
// has changed since.
std::string PathGeometryHash(const Path& path);

}  // namespace hrlq
