#include "learn/locomotion_problem.h"

#include <fmt/format.h>

#include "core/error.h"

namespace hrlq {

const char* TaskName(LearningTask t) {
  switch (t) {
    case LearningTask::kPath: return "path";
    case LearningTask::kExpertPretrain: return "expert_pretrain";
  }
  return "?";
}

const std::vector<std::pair<std::string, LearningTask>>& TaskNames() {
  static const std::vector<std::pair<std::string, LearningTask>> names = {
      {"path", LearningTask::kPath}, {"expert_pretrain", LearningTask::kExpertPretrain}};
  return names;
}

bool LocomotionProblemOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!sim.IsValid(error)) return false;
  if (task == LearningTask::kPath && !path) return fail("task path: no path given");
  if (!path_task.IsValid(error)) return false;
  if (eval_path_task && !eval_path_task->IsValid(error)) return false;
  if (task == LearningTask::kExpertPretrain && !expert.IsValid(error)) return false;
  for (const auto& b : frozen_blocks)
    if (b != "low_level" && b != "high_level")
      return fail(fmt::format("frozen block '{}': expected low_level or high_level", b));
  return true;
}

LocomotionProblem::LocomotionProblem(HierarchicalPolicy base, LocomotionProblemOptions options)
    : base_(std::move(base)), options_(std::move(options)) {
  std::string err;
  if (!options_.IsValid(&err)) throw InputError("training problem", 0, "", err);
  if (options_.task == LearningTask::kExpertPretrain && base_.method() != PolicyMethod::kExpert)
    throw InputError("training problem", 0, "method", "expert pre-training needs the expert method");
  if (std::abs(base_.spec().pmtg.control_period_s - options_.sim.control_period_s) > 1e-12)
    throw InputError("training problem", 0, "sim.control_period_s",
                     fmt::format("{} s differs from the policy's PMTG period {} s", options_.sim.control_period_s,
                                 base_.spec().pmtg.control_period_s));
  model_ = RobotModel::Create(options_.sim.model);
  free_mask_ = Eigen::VectorXd::Ones(base_.NumParameters());
  frozen_norm_mask_ = Eigen::VectorXd::Zero(base_.ObsStatsDim());
  for (const auto& b : options_.frozen_blocks) {
    if (b == "high_level" && !base_.HasHighLevel())
      throw InputError("training problem", 0, "freeze", "a flat policy has no high level");
    const ParameterLayout& pl = base_.layout();
    for (const auto& block : pl.blocks())
      if (block.name.rfind(b + ".", 0) == 0) free_mask_.segment(block.offset, block.size).setZero();
    for (const auto& block : base_.normalisation_layout().blocks())
      if (block.name == b) frozen_norm_mask_.segment(block.offset, block.size).setOnes();
  }
}

ObsNormalisation LocomotionProblem::EffectiveNormalisation(const ObsNormalisation& norm) const {
  if (frozen_norm_mask_.isZero()) return norm;
  ObsNormalisation out = norm;
  const ObsNormalisation stored = base_.normalisation();
  for (int i = 0; i < frozen_norm_mask_.size(); ++i)
    if (frozen_norm_mask_[i] != 0) {
      out.mean[i] = stored.mean[i];
      out.std[i] = stored.std[i];
    }
  return out;
}

EpisodeOutcome LocomotionProblem::Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                           uint64_t episode_seed, bool collect_obs_stats) const {
  return Run(params, norm, episode_seed, collect_obs_stats, options_.path_task);
}

EpisodeOutcome LocomotionProblem::EvaluateJudged(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                                 uint64_t episode_seed) const {
  return Run(params, norm, episode_seed, false, JudgedTask());
}

const PathTaskOptions& LocomotionProblem::JudgedTask() const {
  return options_.eval_path_task ? *options_.eval_path_task : options_.path_task;
}

EpisodeOutcome LocomotionProblem::Run(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                      uint64_t episode_seed, bool collect_obs_stats,
                                      const PathTaskOptions& task) const {
  const HierarchicalPolicy policy = base_.WithParameters(params);
  const ObsNormalisation n = EffectiveNormalisation(norm);
  MinitaurSim sim(model_, options_.sim);
  EpisodeOutcome out;
  if (options_.task == LearningTask::kPath) {
    RolloutOptions ro;
    ro.task = task;
    ro.collect_obs_stats = collect_obs_stats;
    ro.noise_seed = episode_seed;
    RolloutResult r = RunPathEpisode(policy, n, options_.path, sim, ro);
    out.episode_return = r.episode_return;
    out.env_steps = r.steps;
    out.obs_stats = std::move(r.obs_stats);
    out.progress = r.progress;
    out.success = r.reached_goal;
  } else {
    const ExpertEpisode e = MakeExpertEpisode(options_.expert, episode_seed);
    ExpertRewardOptions eo = options_.expert;
    eo.episode_steps = e.episode_steps;
    ExpertEpisodeResult r = RunExpertEpisode(policy, n, sim, eo, e.command, collect_obs_stats, false, episode_seed);
    out.episode_return = r.episode_return;
    out.env_steps = r.steps;
    out.obs_stats = std::move(r.obs_stats);
    // Progress: the fraction of the episode survived; success: did not fall.
    out.progress = static_cast<double>(r.steps) / std::max(1, eo.episode_steps);
    out.success = !r.fell;
  }
  return out;
}

HierarchicalPolicy LocomotionProblem::MakePolicy(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                                 int64_t count) const {
  HierarchicalPolicy p = base_.WithParameters(params);
  p.SetNormalisation(EffectiveNormalisation(norm), count);
  // A frozen level keeps its normaliser whole: mean and std (above) and the
  // sample count they came from, so that a reader checking that the low
  // level stayed frozen finds it unchanged.
  for (const auto& b : options_.frozen_blocks)
    if (b == "low_level") {
      PolicyLevel low = p.low_level();
      low.obs_count = base_.low_level().obs_count;
      p.SetLowLevel(low);
    } else if (b == "high_level" && p.HasHighLevel()) {
      PolicyLevel high = p.high_level();
      high.obs_count = base_.high_level().obs_count;
      p.SetHighLevel(high);
    }
  return p;
}

RolloutResult LocomotionProblem::RecordPathEpisode(const HierarchicalPolicy& policy, uint64_t episode_seed) const {
  HRLQ_CHECK(options_.task == LearningTask::kPath && options_.path, "RecordPathEpisode needs a path task");
  MinitaurSim sim(model_, options_.sim);
  RolloutOptions ro;
  ro.task = JudgedTask();
  ro.record_trajectory = true;
  ro.noise_seed = episode_seed;
  return RunPathEpisode(policy, policy.normalisation(), options_.path, sim, ro);
}

}  // namespace hrlq
