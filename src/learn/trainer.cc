#include "learn/trainer.h"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "core/error.h"
#include "learn/ars_checkpoint.h"

namespace hrlq {

bool TrainerOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string msg) {
    if (error) *error = std::move(msg);
    return false;
  };
  if (max_iterations < 0) return fail(fmt::format("max_iterations: must be >= 0, got {}", max_iterations));
  if (max_env_steps < 0) return fail(fmt::format("max_env_steps: must be >= 0, got {}", max_env_steps));
  if (max_iterations == 0 && max_env_steps == 0)
    return fail("max_iterations: no budget: set max_iterations or max_env_steps > 0");
  if (checkpoint_every < 0) return fail(fmt::format("checkpoint_every: must be >= 0, got {}", checkpoint_every));
  if ((checkpoint_every > 0 || checkpoint_at_end) && checkpoint_path.empty())
    return fail("checkpoint_path: must be set when checkpoint_every > 0 or checkpoint_at_end");
  return true;
}

std::string_view ToString(TrainingTermination t) {
  switch (t) {
    case TrainingTermination::kIterationBudget: return "iteration budget";
    case TrainingTermination::kEnvStepBudget: return "env step budget";
    case TrainingTermination::kStoppedByCallback: return "stopped by callback";
  }
  return "?";
}

std::string TrainingSummary::BriefReport() const {
  std::string s = fmt::format("ARS: {} ({}); {} iterations, {} env steps, {:.1f} s", ToString(termination), message,
                              state.iteration, state.env_steps, wall_s);
  if (!iterations.empty()) s += fmt::format(", eval return {:.6g}", iterations.back().eval_return);
  return s;
}

std::string TrainingSummary::FullReport() const {
  std::string s = BriefReport() + "\n";
  s += "iteration env_steps eval_return perturbed_mean sigma_r step_norm wall_s\n";
  for (const auto& r : iterations)
    s += fmt::format("{} {} {:.6g} {:.6g} {:.6g} {:.6g} {:.3f}\n", r.iteration, r.env_steps, r.eval_return,
                     r.perturbed_return_mean, r.sigma_r, r.step_norm, r.wall_s);
  return s;
}

namespace {
// Cost hints of a batch's jobs: the env steps the same slot took in the
// previous batch (the episodes of one policy have similar lengths, and a
// direction that ended early tends to end early again), or nothing yet.
void HintCosts(const std::vector<int64_t>& last_steps, std::vector<EpisodeJob>::iterator first,
               std::vector<EpisodeJob>::iterator last) {
  if (static_cast<int64_t>(last - first) != static_cast<int64_t>(last_steps.size())) return;
  for (size_t i = 0; first != last; ++first, ++i) first->cost_hint = static_cast<double>(last_steps[i]);
}
std::vector<int64_t> Steps(std::vector<EpisodeOutcome>::const_iterator first,
                           std::vector<EpisodeOutcome>::const_iterator last) {
  std::vector<int64_t> steps;
  for (; first != last; ++first) steps.push_back(first->env_steps);
  return steps;
}
}  // namespace

TrainingSummary TrainArs(const ArsOptions& options, const TrainerOptions& trainer, const Problem& problem,
                         Executor& executor, ArsState state, const IterationCallback& on_iteration) {
  std::string error;
  HRLQ_CHECK(options.IsValid(&error), "invalid ArsOptions: " + error);
  HRLQ_CHECK(trainer.IsValid(&error), "invalid TrainerOptions: " + error);
  CheckArsStateFits(state, problem, "initial ARS state");
  const auto start = std::chrono::steady_clock::now();
  auto reported = start;  // when the last iteration was reported
  TrainingSummary summary;

  auto checkpoint = [&] {
    if (!executor.IsRoot()) return;
    SaveArsCheckpoint(trainer.checkpoint_path, {options, state});
    ++summary.checkpoints_written;
  };
  // Whether iteration state.iteration is to run; if not, says why.
  auto budget_left = [&] {
    if (trainer.max_iterations > 0 && state.iteration >= trainer.max_iterations) {
      summary.termination = TrainingTermination::kIterationBudget;
      summary.message = fmt::format("reached {} iterations", trainer.max_iterations);
      return false;
    }
    if (trainer.max_env_steps > 0 && state.env_steps >= trainer.max_env_steps) {
      summary.termination = TrainingTermination::kEnvStepBudget;
      summary.message = fmt::format("reached {} env steps", trainer.max_env_steps);
      return false;
    }
    return true;
  };
  // The iteration `state` has just completed, evaluation included: callback,
  // then checkpoint. False: the callback stopped training.
  auto report = [&](IterationReport r) {
    const auto now = std::chrono::steady_clock::now();
    r.wall_s = std::chrono::duration<double>(now - reported).count();
    reported = now;
    summary.iterations.push_back(r);
    const bool go_on = !on_iteration || on_iteration(summary.iterations.back(), state);
    if (trainer.checkpoint_every > 0 && state.iteration % trainer.checkpoint_every == 0) checkpoint();
    if (!go_on) {
      summary.termination = TrainingTermination::kStoppedByCallback;
      summary.message = fmt::format("after iteration {}", state.iteration);
    }
    return go_on;
  };

  // The pipeline (learn/ars.h, "Overlap"): each batch holds the evaluation
  // of the iteration last updated (`awaiting`) and the perturbed episodes of
  // the next one; both run under the same normalisation and parameters.
  std::optional<IterationReport> awaiting;
  std::vector<int64_t> eval_steps, perturbed_steps;  // of the last batch, for the hints
  for (;;) {
    const bool next = budget_left();
    if (!next && !awaiting) break;
    std::vector<EpisodeJob> batch;
    if (awaiting) batch = ArsEvaluationJobs(options, state);
    const auto num_eval = static_cast<std::ptrdiff_t>(batch.size());
    ArsPerturbation perturbation;
    if (next) {
      perturbation = ArsPerturbedJobs(options, problem, state);
      batch.insert(batch.end(), perturbation.jobs.begin(), perturbation.jobs.end());
    }
    HintCosts(eval_steps, batch.begin(), batch.begin() + num_eval);
    HintCosts(perturbed_steps, batch.begin() + num_eval, batch.end());
    const ObsNormalisation norm = next ? perturbation.norm : ArsNormalisation(options, problem, state);

    std::vector<EpisodeOutcome> out;
    bool split = false;
    try {
      out = executor.Run(problem, norm, batch);
    } catch (...) {
      if (!(awaiting && next)) throw;
      // An episode failed. Run the two halves apart, so that what fails
      // fails where RunArsIteration would: the evaluation before its
      // iteration's callback, the next iteration after it.
      split = true;
      out = executor.Run(problem, norm, {batch.begin(), batch.begin() + num_eval});
    }
    if (awaiting) {
      ApplyArsEvaluation(options, {out.begin(), out.begin() + num_eval}, &*awaiting, &state);
      eval_steps = Steps(out.begin(), out.begin() + num_eval);
      const bool go_on = report(*awaiting);
      awaiting.reset();
      if (!go_on) break;
    }
    if (!next) break;
    if (split) {
      const std::vector<EpisodeOutcome> rest = executor.Run(problem, norm, perturbation.jobs);
      out.insert(out.end(), rest.begin(), rest.end());
    }
    const std::vector<EpisodeOutcome> perturbed(out.begin() + num_eval, out.end());
    perturbed_steps = Steps(perturbed.begin(), perturbed.end());
    const IterationReport r = ApplyArsPerturbed(options, problem, perturbation, perturbed, &state);
    if (options.eval_episodes > 0)
      awaiting = r;
    else if (!report(r))
      break;
  }
  if (trainer.checkpoint_at_end) checkpoint();
  summary.state = std::move(state);
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace hrlq
