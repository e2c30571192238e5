#pragma once
// The paper's learning problems as ARS problems (learn/problem.h): the flat,
// expert and latent hierarchical policies on a path (reward: progress toward
// the path's end), and the expert's low-level pre-training (steering reward).
//
// The parameter vector is the policy's (HierarchicalPolicy::layout()).
// Frozen blocks (e.g. "low_level" for transfer and for the expert's high-level
// training) get FreeMask() = 0, so ARS never perturbs or moves them, and their
// observation normalisation is the one stored with the base policy, whatever
// ARS's running statistics say.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "control/expert_reward.h"
#include "control/hierarchical_policy.h"
#include "control/rollout.h"
#include "learn/problem.h"
#include "sim/sim_options.h"
#include "task/path.h"

namespace hrlq {

enum class LearningTask {
  kPath,            // follow a path: the paper's task
  kExpertPretrain,  // the expert's low level: steering reward, no path
};

const char* TaskName(LearningTask t);  // "path", "expert_pretrain"
// Every task with its name (for readers of configs).
const std::vector<std::pair<std::string, LearningTask>>& TaskNames();

struct LocomotionProblemOptions {
  LearningTask task = LearningTask::kPath;
  SimOptions sim;
  std::shared_ptr<const Path> path;  // kPath
  PathTaskOptions path_task;         // e.g. a shorter time limit for training
  // The task of evaluation episodes (EvaluateJudged, RecordPathEpisode),
  // e.g. the path file's time limit under longer training episodes; unset:
  // path_task.
  std::optional<PathTaskOptions> eval_path_task;
  ExpertRewardOptions expert;  // kExpertPretrain
  // Parameter blocks held fixed at the base policy's values ("low_level",
  // "high_level").
  std::vector<std::string> frozen_blocks;

  bool IsValid(std::string* error) const;
};

class LocomotionProblem : public Problem {
 public:
  // `base` gives the shapes, the values of frozen blocks and their
  // normalisation. Throws InputError on invalid options or unknown blocks.
  LocomotionProblem(HierarchicalPolicy base, LocomotionProblemOptions options);

  int Dim() const override { return base_.NumParameters(); }
  int ObsStatsDim() const override { return base_.ObsStatsDim(); }
  Eigen::VectorXd FreeMask() const override { return free_mask_; }
  EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                          bool collect_obs_stats) const override;
  EpisodeOutcome EvaluateJudged(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                uint64_t episode_seed) const override;

  const HierarchicalPolicy& base() const { return base_; }
  const LocomotionProblemOptions& options() const { return options_; }
  // The normalisation an episode really uses: `norm` with frozen blocks
  // replaced by the base policy's.
  ObsNormalisation EffectiveNormalisation(const ObsNormalisation& norm) const;
  // The policy of `params` with normalisation `norm` (effective) and sample
  // count `count`, e.g. to save.
  HierarchicalPolicy MakePolicy(const Eigen::VectorXd& params, const ObsNormalisation& norm, int64_t count) const;
  // One recorded evaluation episode of `policy` (for evaluation files and
  // figures), under the judged task (eval_path_task if set).
  RolloutResult RecordPathEpisode(const HierarchicalPolicy& policy, uint64_t episode_seed) const;

 private:
  EpisodeOutcome Run(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                     bool collect_obs_stats, const PathTaskOptions& task) const;
  const PathTaskOptions& JudgedTask() const;

  HierarchicalPolicy base_;
  LocomotionProblemOptions options_;
  std::shared_ptr<const RobotModel> model_;
  Eigen::VectorXd free_mask_;
  Eigen::VectorXd frozen_norm_mask_;  // 1 where the normalisation is frozen
};

}  // namespace hrlq
