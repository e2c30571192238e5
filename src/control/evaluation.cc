#include "control/evaluation.h"

#include "core/random.h"
#include "sim/minitaur_sim.h"
#include "sim/robot_model.h"

namespace hrlq {

EvaluationSummary EvaluateOnPath(const HierarchicalPolicy& policy, std::shared_ptr<const Path> path,
                                 const SimOptions& sim_options, const EvaluationOptions& options,
                                 const std::function<void(int, const RolloutResult&)>& on_episode) {
  MinitaurSim sim(RobotModel::Create(sim_options.model), sim_options);
  RolloutOptions ro;
  if (options.time_limit_s > 0) ro.task.time_limit_s = options.time_limit_s;
  const ObsNormalisation norm = policy.normalisation();
  EvaluationSummary s;
  double sum_return = 0, sum_along = 0;
  for (int e = 0; e < options.episodes; ++e) {
    ro.noise_seed = DeriveSeed(options.seed, {static_cast<uint64_t>(e)});
    ro.record_trajectory = e == 0 && options.record_first;
    const RolloutResult r = RunPathEpisode(policy, norm, path, sim, ro);
    sum_return += r.episode_return;
    sum_along += r.along_path_m;
    s.goals += r.reached_goal;
    if (on_episode) on_episode(e, r);
  }
  s.episodes = options.episodes;
  if (s.episodes > 0) {
    s.mean_return = sum_return / s.episodes;
    s.mean_along_path_m = sum_along / s.episodes;
  }
  return s;
}

}  // namespace hrlq
