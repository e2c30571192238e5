#pragma once
// What a search method optimises: a black-box episode return of a flat
// parameter vector. ARS (src/learn/ars.h) sees only this interface; the
// locomotion problems (flat, expert, latent hierarchical; src/learn/
// locomotion_problem.h) and the test problems (quadratic, linear-quadratic
// regulator) implement it.
#include <Eigen/Core>
#include <cstdint>

#include "core/obs_normalisation.h"
#include "core/running_stats.h"

namespace hrlq {

struct EpisodeOutcome {
  double episode_return = 0;  // sum of rewards
  int64_t env_steps = 0;      // low-level steps taken
  // Raw (unnormalised) observations visited, when requested (ARS V2 updates
  // its normaliser from the perturbed rollouts).
  RunningStats obs_stats;
  // Task-specific extras, e.g. the fraction of the path completed in [0, 1].
  double progress = 0;
  bool success = false;
};

class Problem {
 public:
  virtual ~Problem() = default;
  // Length of the parameter vector.
  virtual int Dim() const = 0;
  // Length of the concatenated observation vector that V2 normalises (0 if none).
  virtual int ObsStatsDim() const = 0;
  // Which parameters the search may change (1) and which it must keep (0);
  // e.g. a transferred low-level is frozen. Default: all free.
  virtual Eigen::VectorXd FreeMask() const { return Eigen::VectorXd::Ones(Dim()); }
  // Runs one episode. Must be safe to call concurrently from many threads on
  // the same object, and deterministic in (params, norm, seed).
  virtual EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                                  bool collect_obs_stats) const = 0;
  // Runs one evaluation episode (the learning curve's, not a perturbed
  // one), under the task as it is judged, which may differ from the
  // training episodes' (e.g. training episodes longer than the path's time
  // limit). Same contract as Evaluate; default: Evaluate without statistics.
  virtual EpisodeOutcome EvaluateJudged(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                        uint64_t episode_seed) const {
    return Evaluate(params, norm, episode_seed, false);
  }
};

}  // namespace hrlq
