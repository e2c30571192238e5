#pragma once
// The ARS training loop: iterations until a budget, a per-iteration callback
// (progress lines, CSV rows: the caller's), checkpoints every K iterations,
// and resume.
//
//   TrainerOptions t;  t.max_iterations = 500;
//   t.checkpoint_every = 10;  t.checkpoint_path = run_dir / "checkpoint.json";
//   ArsState start = resume ? LoadArsCheckpoint(t.checkpoint_path).state
//                           : InitialArsState(problem);
//   TrainingSummary s = TrainArs(ars, t, problem, *executor, std::move(start),
//       [&](const IterationReport& r, const ArsState&) {
//         if (executor->IsRoot()) csv.Row(r.CsvRow());
//         return true;  // false stops training after this iteration
//       });
//
// Each executor batch holds the evaluation episodes of one iteration and the
// perturbed episodes of the next (learn/ars.h, "Overlap"), with cost hints
// (the length each slot took in the previous batch) so that the executor
// starts the longest first; the reports, callbacks, checkpoints and stops
// are those of RunArsIteration called once per iteration, bit for bit.
//
// Budgets count from the start of the run (ArsState::iteration, env_steps),
// not from the start of this call, so a run resumed from a checkpoint stops
// exactly where the uninterrupted run would, with bit-identical results.
// A checkpoint is written after the callback of its iteration; after a crash,
// rows a caller logged beyond the checkpoint's iteration are to be dropped.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "learn/ars.h"
#include "learn/executor.h"
#include "learn/problem.h"

namespace hrlq {

struct TrainerOptions {
  // Stop once ArsState::iteration reaches this. 0: no iteration limit.
  int64_t max_iterations = 100;
  // Stop before an iteration once the training env steps
  // (ArsState::env_steps, evaluation excluded) reach this; the last iteration
  // may overshoot by up to one iteration's steps. 0: no step limit.
  int64_t max_env_steps = 0;
  // Write a checkpoint whenever ArsState::iteration is a multiple of this.
  // 0: never. Checkpoints are atomic: a crash leaves the previous one intact.
  int64_t checkpoint_every = 0;
  // Also write one when training ends (whatever the reason).
  bool checkpoint_at_end = false;
  // Where checkpoints go (overwritten each time); needed if either of the
  // above is on. Only the root process (Executor::IsRoot) writes.
  std::filesystem::path checkpoint_path;

  // Needs at least one budget, and a path if checkpointing.
  bool IsValid(std::string* error) const;
};

enum class TrainingTermination { kIterationBudget, kEnvStepBudget, kStoppedByCallback };
std::string_view ToString(TrainingTermination t);

struct TrainingSummary {
  TrainingTermination termination = TrainingTermination::kIterationBudget;
  std::string message;                      // why training stopped, in words
  ArsState state;                           // the final state
  std::vector<IterationReport> iterations;  // the iterations of this call
  int64_t checkpoints_written = 0;          // by this process
  double wall_s = 0;                        // of this call

  // One line: termination, iterations, env steps, last evaluation return.
  std::string BriefReport() const;
  // BriefReport and one line per iteration.
  std::string FullReport() const;
};

// Called after every iteration on every process with the same arguments; it
// must return the same value on all MPI ranks. Return false to stop.
using IterationCallback = std::function<bool(const IterationReport&, const ArsState&)>;

// Runs ARS from `state` until a budget (or the callback) stops it. Collective
// under MPI. `options` and `trainer` must be valid (checked; abort otherwise);
// a state that does not fit the problem throws InputError.
TrainingSummary TrainArs(const ArsOptions& options, const TrainerOptions& trainer, const Problem& problem,
                         Executor& executor, ArsState state, const IterationCallback& on_iteration = {});

}  // namespace hrlq
