#include "learn/unicycle_problem.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "control/hierarchical_policy.h"
#include "control/rollout.h"
#include "core/checks.h"
#include "core/error.h"
#include "learn/learning_curve.h"

namespace hrlq {

namespace {
PolicySpec ExpertSpec(const UnicycleOptions& o) {
  PolicySpec spec;
  spec.method = PolicyMethod::kExpert;
  spec.min_duration_steps = o.min_duration_steps;
  spec.max_duration_steps = o.max_duration_steps;
  spec.high_level_input = o.input;
  return spec;
}
}  // namespace

bool UnicycleOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(FiniteInRange(speed_mps, 0, 10) && speed_mps > 0)) return fail("speed_mps: must be in (0, 10]");
  if (!(FiniteInRange(max_turn_rate_radps, 0, 10) && max_turn_rate_radps > 0))
    return fail("max_turn_rate_radps: must be in (0, 10]");
  if (!(FiniteInRange(control_period_s, 0, 1) && control_period_s > 0))
    return fail("control_period_s: must be in (0, 1]");
  if (min_duration_steps < 1 || max_duration_steps < min_duration_steps)
    return fail("min_duration_steps, max_duration_steps: need 1 <= min <= max");
  return task.IsValid(error);
}

UnicycleProblem::UnicycleProblem(std::shared_ptr<const Path> path, UnicycleOptions options)
    : path_(std::move(path)), options_(std::move(options)), high_level_(ExpertSpec(options_)) {
  HRLQ_CHECK(path_ != nullptr, "UnicycleProblem: no path");
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("unicycle options", 0, "", why);
  const ParameterBlock* w = high_level_.layout().Find("high_level.weights");
  HRLQ_CHECK(w && w->offset == 0 && w->size == Dim(),
             "UnicycleProblem: the expert's high level is not 2 x 4 at the front");
}

EpisodeOutcome UnicycleProblem::Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                         uint64_t /*episode_seed*/, bool collect_obs_stats) const {
  return Run(params, norm, collect_obs_stats).outcome;
}

UnicycleEpisode UnicycleProblem::Run(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                     bool collect_obs_stats) const {
  HRLQ_CHECK(params.size() == Dim(), "UnicycleProblem: wrong parameter count");
  // The expert's high level itself decides (its weights are the first
  // block of its parameters); only the o_h part of the normalisation is read.
  Eigen::VectorXd all = Eigen::VectorXd::Zero(high_level_.NumParameters());
  all.head(Dim()) = params;
  const HierarchicalPolicy policy = high_level_.WithParameters(all);
  ObsNormalisation full{Eigen::VectorXd::Zero(policy.ObsStatsDim()), Eigen::VectorXd::Ones(policy.ObsStatsDim())};
  full.mean.head(kInputs) = norm.mean.head(kInputs);
  full.std.head(kInputs) = norm.std.head(kInputs);
  PolicyState state = policy.NewState(full);
  PathTask task(path_, options_.task);
  Eigen::Vector2d xy = path_->start().xy;
  double yaw = path_->start().yaw_rad;
  task.Reset(xy);
  UnicycleEpisode e;
  if (collect_obs_stats) e.outcome.obs_stats = RunningStats(kInputs);
  const double dt = options_.control_period_s;
  double rate = 0;
  int left = 0;
  for (int64_t step = 0; !task.done(); ++step) {
    // Only the steps that decide or collect statistics need the view (the
    // path frame costs a projection).
    const bool decide = left == 0;
    PolicyObservation seen;
    if (decide || collect_obs_stats) seen = PolicyView(policy.spec(), *path_, xy, yaw);
    if (collect_obs_stats)
      e.outcome.obs_stats.Push(Eigen::Vector4d(seen.x_m, seen.y_m, std::cos(seen.yaw_rad), std::sin(seen.yaw_rad)));
    if (decide) {
      const HighLevelDecision d = policy.Decide(seen, &state);
      rate = -d.command[0] * options_.max_turn_rate_radps;
      left = d.duration_steps;
      ++e.decisions;
    }
    const double mid = yaw + 0.5 * rate * dt;
    xy += options_.speed_mps * dt * Eigen::Vector2d(std::cos(mid), std::sin(mid));
    yaw += rate * dt;
    --left;
    const PathTaskStep s = task.Step(xy, false, static_cast<double>(step + 1) * dt);
    e.outcome.episode_return += s.reward;
  }
  e.outcome.env_steps = task.state().steps;
  e.outcome.progress = task.progress();
  e.termination = task.termination();
  e.outcome.success = e.termination == Termination::kGoal;
  return e;
}

UnicycleTraining TrainUnicycle(const UnicycleProblem& problem, const ArsOptions& ars, int64_t max_iterations,
                               Executor& executor) {
  UnicycleTraining t;
  ArsState state = InitialArsState(problem);
  while (t.iterations < max_iterations) {
    const IterationReport r = RunArsIteration(ars, problem, executor, &state);
    t.iterations = r.iteration;
    t.best_progress = std::max(t.best_progress, r.eval_progress);
    if (EvalReachedGoal(r.eval_success)) {
      t.goal_iteration = r.iteration;
      t.goal_env_steps = r.env_steps;
      break;
    }
  }
  return t;
}

}  // namespace hrlq
