#pragma once
// Evaluation of a policy on a path: a number of episodes, each with its own
// sensor-noise seed derived from one root seed, so that episode e is the same
// whoever runs it (`hrl eval`, the analysis tools). The caller reports each
// episode (a table, trajectory files) through a callback.
#include <cstdint>
#include <functional>
#include <memory>

#include "control/hierarchical_policy.h"
#include "control/rollout.h"
#include "sim/sim_options.h"
#include "task/path.h"

namespace hrlq {

struct EvaluationOptions {
  int episodes = 1;
  uint64_t seed = 0;          // root seed; episode e's noise seed is DeriveSeed(seed, {e})
  double time_limit_s = 0;    // > 0: overrides the path file's time limit
  bool record_first = false;  // record the first episode's trajectory
};

struct EvaluationSummary {
  int episodes = 0;
  double mean_return = 0;
  double mean_along_path_m = 0;
  int goals = 0;  // episodes that reached the goal
};

// Runs the episodes in order in one simulation built from `sim_options`;
// `on_episode(e, result)` is called after each.
EvaluationSummary EvaluateOnPath(const HierarchicalPolicy& policy, std::shared_ptr<const Path> path,
                                 const SimOptions& sim_options, const EvaluationOptions& options,
                                 const std::function<void(int, const RolloutResult&)>& on_episode = nullptr);

}  // namespace hrlq
