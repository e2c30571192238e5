#include "learn/trainer.h"

#include <fmt/format.h>

#include <chrono>

#include "core/error.h"
#include "learn/ars_checkpoint.h"

namespace hrlq {

bool TrainerOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string msg) {
    if (error) *error = std::move(msg);
    return false;
  };
  if (max_iterations < 0)
    return fail(fmt::format("max_iterations: must be >= 0, got {}", max_iterations));
  if (max_env_steps < 0)
    return fail(fmt::format("max_env_steps: must be >= 0, got {}", max_env_steps));
  if (max_iterations == 0 && max_env_steps == 0)
    return fail("max_iterations: no budget: set max_iterations or max_env_steps > 0");
  if (checkpoint_every < 0)
    return fail(fmt::format("checkpoint_every: must be >= 0, got {}", checkpoint_every));
  if ((checkpoint_every > 0 || checkpoint_at_end) && checkpoint_path.empty())
    return fail("checkpoint_path: must be set when checkpoint_every > 0 or checkpoint_at_end");
  return true;
}

std::string_view ToString(TrainingTermination t) {
  switch (t) {
    case TrainingTermination::kIterationBudget:
      return "iteration budget";
    case TrainingTermination::kEnvStepBudget:
      return "env step budget";
    case TrainingTermination::kStoppedByCallback:
      return "stopped by callback";
  }
  return "?";
}

std::string TrainingSummary::BriefReport() const {
  std::string s =
      fmt::format("ARS: {} ({}); {} iterations, {} env steps, {:.1f} s", ToString(termination),
                  message, state.iteration, state.env_steps, wall_s);
  if (!iterations.empty()) s += fmt::format(", eval return {:.6g}", iterations.back().eval_return);
  return s;
}

std::string TrainingSummary::FullReport() const {
  std::string s = BriefReport() + "\n";
  s += "iteration env_steps eval_return perturbed_mean sigma_r step_norm wall_s\n";
  for (const auto& r : iterations)
    s += fmt::format("{} {} {:.6g} {:.6g} {:.6g} {:.6g} {:.3f}\n", r.iteration, r.env_steps,
                     r.eval_return, r.perturbed_return_mean, r.sigma_r, r.step_norm, r.wall_s);
  return s;
}

TrainingSummary TrainArs(const ArsOptions& options, const TrainerOptions& trainer,
                         const Problem& problem, Executor& executor, ArsState state,
                         const IterationCallback& on_iteration) {
  std::string error;
  HRLQ_CHECK(options.IsValid(&error), "invalid ArsOptions: " + error);
  HRLQ_CHECK(trainer.IsValid(&error), "invalid TrainerOptions: " + error);
  CheckArsStateFits(state, problem, "initial ARS state");
  const auto start = std::chrono::steady_clock::now();
  TrainingSummary summary;

  auto checkpoint = [&] {
    if (!executor.IsRoot()) return;
    SaveArsCheckpoint(trainer.checkpoint_path, {options, state});
    ++summary.checkpoints_written;
  };
  for (;;) {
    if (trainer.max_iterations > 0 && state.iteration >= trainer.max_iterations) {
      summary.termination = TrainingTermination::kIterationBudget;
      summary.message = fmt::format("reached {} iterations", trainer.max_iterations);
      break;
    }
    if (trainer.max_env_steps > 0 && state.env_steps >= trainer.max_env_steps) {
      summary.termination = TrainingTermination::kEnvStepBudget;
      summary.message = fmt::format("reached {} env steps", trainer.max_env_steps);
      break;
    }
    summary.iterations.push_back(RunArsIteration(options, problem, executor, &state));
    const bool go_on = !on_iteration || on_iteration(summary.iterations.back(), state);
    if (trainer.checkpoint_every > 0 && state.iteration % trainer.checkpoint_every == 0)
      checkpoint();
    if (!go_on) {
      summary.termination = TrainingTermination::kStoppedByCallback;
      summary.message = fmt::format("after iteration {}", state.iteration);
      break;
    }
  }
  if (trainer.checkpoint_at_end) checkpoint();
  summary.state = std::move(state);
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace hrlq
