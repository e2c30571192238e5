#include "learn/training_run.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <nlohmann/json.hpp>

#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"
#include "core/progress_line.h"
#include "core/random.h"
#include "core/seed_tags.h"
#include "hrlq/version.h"
#include "learn/ars_checkpoint.h"
#include "learn/learning_curve.h"
#include "learn/locomotion_problem.h"
#include "learn/run_spec.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {

HierarchicalPolicy BasePolicy(const RunSpec& spec) {
  const TrainingConfig& c = spec.config;
  HierarchicalPolicy policy = StartingPolicy(c, spec.init_low_level.get());
  if (c.high_level_init_std > 0 && policy.HasHighLevel()) {
    const ParameterBlock* block = policy.layout().Find("high_level.weights");
    HRLQ_CHECK(block != nullptr, "a policy with a high level has high_level.weights");
    Eigen::VectorXd theta = policy.GetParameters();
    Rng rng(DeriveSeed(c.ars.seed, {seed_tags::kHighLevelInit}));
    for (int i = 0; i < block->size; ++i) theta[block->offset + i] = c.high_level_init_std * rng.Normal();
    policy.SetParameters(theta);
  }
  if (c.low_level_command_init_std > 0 && policy.HasHighLevel()) {
    const ParameterBlock* block = policy.layout().Find("low_level.weights");
    HRLQ_CHECK(block != nullptr, "a policy has low_level.weights");
    const int inputs = policy.spec().LowLevelInputs(), outputs = policy.spec().LowLevelOutputs();
    const int k = policy.spec().CommandDim();
    HRLQ_CHECK(block->size == inputs * outputs, "low_level.weights is outputs x inputs");
    Eigen::VectorXd theta = policy.GetParameters();
    Rng rng(DeriveSeed(c.ars.seed, {seed_tags::kLowLevelCommandInit}));
    // Row-major (linear_policy.h): W(r, col) at r * inputs + col; the command
    // is the last k inputs.
    for (int r = 0; r < outputs; ++r)
      for (int j = 0; j < k; ++j)
        theta[block->offset + r * inputs + (inputs - k + j)] = c.low_level_command_init_std * rng.Normal();
    policy.SetParameters(theta);
  }
  return policy;
}

// Stage 1, the problem: what the spec says (nothing read here).
LocomotionProblemOptions ProblemOptions(const RunSpec& spec) {
  const TrainingConfig& config = spec.config;
  LocomotionProblemOptions po;
  po.task = config.task;
  po.sim = config.sim;
  if (po.task == LearningTask::kPath) po.path = spec.path;
  if (config.episode_time_limit_s > 0) po.path_task.time_limit_s = config.episode_time_limit_s;
  po.path_task.no_progress_s = config.no_progress_s;
  po.path_task.no_progress_m = config.no_progress_m;
  if (config.eval_time_limit_s > 0) {
    po.eval_path_task = po.path_task;
    po.eval_path_task->time_limit_s = config.eval_time_limit_s;
  }
  po.expert = config.expert;
  po.expert.control_period_s = config.sim.control_period_s;
  po.frozen_blocks = config.freeze;
  return po;
}

// Stage 2, the lock: the root holds the folder's lock from before it reads
// the folder's state until the run's last write; under MPI every rank
// learns whether the root has it.
void LockFolder(RunFolder& folder, Executor& executor) {
  std::exception_ptr lock_error;
  if (executor.IsRoot()) try {
      folder.Lock();
    } catch (...) {
      lock_error = std::current_exception();
    }
  if (executor.ShareFromRoot(lock_error ? 1 : 0)) {
    if (lock_error) std::rethrow_exception(lock_error);
    throw InputError(folder.dir().string(), 0, "", "stopped: the root process could not lock the folder");
  }
}

// The last row of a run's progress.csv: its env steps and final evaluation
// (what a call that trained nothing reports).
void FinalFromProgress(const fs::path& progress_csv, RunOutcome* outcome) {
  if (!fs::exists(progress_csv)) return;
  const LearningCurve c = ReadLearningCurve(progress_csv);  // accepts NaN evaluations
  if (c.empty()) return;
  outcome->env_steps = static_cast<int64_t>(c.env_steps.back());
  outcome->final_eval_return = c.eval_return.back();
  outcome->final_eval_progress = c.eval_progress.back();
}

// Stage 3, the starting point: a checkpoint of this run (resume, or a
// longer budget), or the initial state.
struct Start {
  ArsState state;
  bool resumed = false;
};
Start StartingState(const RunFolder& folder, FolderMatch match, const TrainingConfig& config,
                    const LocomotionProblem& problem) {
  Start s;
  if ((match == FolderMatch::kSame || match == FolderMatch::kLongerBudget) && fs::exists(folder.checkpoint())) {
    const fs::path checkpoint = folder.checkpoint();
    ArsCheckpoint cp = LoadArsCheckpoint(checkpoint);
    if (ArsOptionsToJson(cp.options) != ArsOptionsToJson(config.ars))
      throw InputError(checkpoint.string(), 0, "options", "ARS options differ from the config's");
    CheckArsStateFits(cp.state, problem, checkpoint.string());
    s.state = std::move(cp.state);
    s.resumed = true;
  } else {
    s.state = InitialArsState(problem, problem.base().GetParameters());
  }
  return s;
}

// The manifest of a run as it starts (status running).
nlohmann::json StartManifest(const RunSpec& spec, const Executor& executor, const ArsState& state, bool resumed,
                             FolderMatch match, const RunFolderInfo& info) {
  const TrainingConfig& config = spec.config;
  nlohmann::json manifest = {{"project", "hrlq"},
                             {"version", kVersion},
                             {"git", kGitDescribe},
                             {"config_hash", spec.config_hash},
                             {"identity_schema", kRunIdentitySchema},
                             {"identity", spec.identity},
                             {"name", config.name},
                             {"seed", config.ars.seed},
                             {"status", "running"},
                             {"started_at", NowIso()},
                             {"machine", MachineJson()},
                             {"executor", executor.Describe()},
                             {"max_iterations", config.max_iterations},
                             {"max_env_steps", config.max_env_steps},
                             {"iterations", state.iteration},
                             {"resumed_from_iteration", resumed ? nlohmann::json(state.iteration) : nlohmann::json()}};
  if (!config.init_policy.empty()) manifest["init_policy_hash"] = spec.init_policy_hash;
  if (!config.path.empty()) manifest["path_hash"] = spec.path_hash;
  if (match == FolderMatch::kLongerBudget) manifest["extended_from_config_hash"] = info.config_hash;
  return manifest;
}

// Stage 4's progress line per iteration, with the best evaluation so far
// and the time left.
class ProgressReport {
 public:
  ProgressReport(const TrainingConfig& config, std::string label, const ArsState& start, double best_before)
      : config_(config),
        label_(std::move(label)),
        t0_(std::chrono::steady_clock::now()),
        start_iteration_(start.iteration),
        start_steps_(start.env_steps),
        best_(best_before) {}

  std::string Line(const IterationReport& r) {
    best_ = std::max(best_, r.eval_return);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const double done_iter = static_cast<double>(r.iteration - start_iteration_);
    const double done_steps = static_cast<double>(r.env_steps - start_steps_);
    double left = std::numeric_limits<double>::quiet_NaN();
    if (config_.max_iterations > 0) left = wall / done_iter * (config_.max_iterations - r.iteration);
    if (config_.max_env_steps > 0) {
      const double by_steps = wall / std::max(1.0, done_steps) * (config_.max_env_steps - r.env_steps);
      left = std::isfinite(left) ? std::min(left, by_steps) : by_steps;
    }
    return fmt::format(
        "[{}] iter {}{} | steps {} | eval {:.3f} (best {:.3f}, progress {:.2f}) | perturbed "
        "mean {:.3f} max {:.3f} | {:.0f} steps/s | left {}",
        label_, r.iteration, config_.max_iterations > 0 ? fmt::format("/{}", config_.max_iterations) : std::string(),
        r.env_steps, r.eval_return, best_, r.eval_progress, r.perturbed_return_mean, r.perturbed_return_max,
        done_steps / std::max(wall, 1e-9), FormatDuration(left));
  }

 private:
  const TrainingConfig& config_;
  std::string label_;
  std::chrono::steady_clock::time_point t0_;
  int64_t start_iteration_, start_steps_;
  double best_;
};

// The best evaluation of the rows a resume kept.
double BestKeptEvaluation(const RunFolder& folder, bool resumed) {
  double best = -std::numeric_limits<double>::infinity();
  if (!resumed) return best;
  for (double v : ReadLearningCurve(folder.progress_csv()).eval_return)
    if (std::isfinite(v)) best = std::max(best, v);
  return best;
}

}  // namespace

HierarchicalPolicy StartingPolicy(const TrainingConfig& c, const TransferableLowLevel* low) {
  PolicySpec spec;
  spec.method = c.method;
  if (spec.method == PolicyMethod::kLatent) spec.latent_dim = c.latent_dim;
  spec.high_level_bias = c.high_level_bias && spec.HasHighLevel();
  spec.low_level_bias = c.low_level_bias;
  spec.low_level_mirror = c.low_level_mirror;
  spec.high_level_input = c.high_level_input;
  if (c.pmtg) spec.pmtg = *c.pmtg;
  spec.pmtg.control_period_s = c.sim.control_period_s;
  if (!low) return HierarchicalPolicy(spec, "config");
  // Without a pmtg section the low level brings its own PMTG, but for the
  // control period, which is the sim's (TransferLowLevel names a mismatch).
  if (!c.pmtg) {
    spec.pmtg = low->spec.pmtg;
    spec.pmtg.control_period_s = c.sim.control_period_s;
  }
  return TransferLowLevel(*low, spec);
}

TransferableLowLevel PlannedLowLevel(const HierarchicalPolicy& policy, const std::string& source) {
  TransferableLowLevel low;
  low.spec = policy.spec();
  low.spec.high_level_bias = false;
  low.level = policy.low_level();
  low.source = source;
  return low;
}

RunOutcome RunTraining(const TrainingConfig& config, const fs::path& run_dir, Executor& executor,
                       const RunOptions& options) {
  return RunTraining(ResolveRun(config), run_dir, executor, options);
}

RunOutcome RunTraining(const RunSpec& spec, const fs::path& run_dir, Executor& executor, const RunOptions& options) {
  const TrainingConfig& config = spec.config;
  const bool root = executor.IsRoot();
  const RootPrinter print(root, options.quiet, options.print);
  const std::string label = options.label.empty() ? config.name : options.label;
  RunFolder folder(run_dir);
  RunOutcome outcome;
  outcome.policy_file = folder.policy();

  // The problem first: errors in the config's own files (path, initial
  // policy) came before any about the folder (ResolveRun).
  const LocomotionProblemOptions po = ProblemOptions(spec);
  const LocomotionProblem problem(BasePolicy(spec), po);

  LockFolder(folder, executor);
  const RunFolderInfo info = folder.Info();
  std::string why;
  const FolderMatch match = options.restart ? FolderMatch::kEmpty : MatchRunFolder(spec, info, &why);
  if (match == FolderMatch::kOther)
    throw InputError(folder.manifest().string(), 0, "config_hash", why + "; use another folder or restart");
  if (match == FolderMatch::kSame && info.status == "finished") {
    outcome.status = RunStatus::kAlreadyFinished;
    outcome.iterations = info.iterations;
    FinalFromProgress(folder.progress_csv(), &outcome);
    print(fmt::format("[{}] already finished ({} iterations)", label, info.iterations));
    return outcome;
  }

  Start start = StartingState(folder, match, config, problem);
  if (start.resumed) outcome.resumed_from_iteration = start.state.iteration;
  if (root)
    folder.Start(spec, StartManifest(spec, executor, start.state, start.resumed, match, info), start.resumed,
                 start.state.iteration);

  TrainerOptions to;
  to.max_iterations = config.max_iterations;
  to.max_env_steps = config.max_env_steps;
  to.checkpoint_every = config.checkpoint_every;
  to.checkpoint_at_end = true;
  to.checkpoint_path = folder.checkpoint();
  const int dim = problem.ObsStatsDim();
  auto save_policy = [&](const ArsState& s) {
    if (!root) return;
    const ObsNormalisation norm = NormalisationFor(config.ars.version, s.obs_stats, dim);
    folder.WritePolicy(problem.MakePolicy(s.params, norm, s.obs_stats.count()));
  };
  if (start.resumed && match == FolderMatch::kLongerBudget)
    print(fmt::format("[{}] longer budget: continuing at iteration {} ({} env steps)", label, start.state.iteration,
                      start.state.env_steps));
  else if (start.resumed)
    print(fmt::format("[{}] resuming at iteration {} ({} env steps)", label, start.state.iteration,
                      start.state.env_steps));
  else
    print(fmt::format("[{}] {} on {}, {} parameters ({} free), {}", label, MethodName(config.method),
                      config.task == LearningTask::kPath ? config.path : std::string("expert pre-training"),
                      problem.Dim(), static_cast<int>(problem.FreeMask().sum()), executor.Describe()));
  // The best so far includes the rows kept from before the resume point.
  ProgressReport report(config, label, start.state,
                        root ? BestKeptEvaluation(folder, start.resumed) : -std::numeric_limits<double>::infinity());
  // From here on the manifest says "running": any failure must say "failed"
  // instead, with the error, so that no folder is left looking alive.
  auto mark_failed = [&](const std::string& error, int64_t iterations) {
    if (root) folder.MarkFailed(error, iterations);
  };
  TrainingSummary summary;
  try {
    summary = TrainArs(
        config.ars, to, problem, executor, std::move(start.state), [&](const IterationReport& r, const ArsState& s) {
          if (root) {
            folder.AppendProgress(r.CsvRow());
            if (config.checkpoint_every > 0 && s.iteration % config.checkpoint_every == 0) save_policy(s);
          }
          print(report.Line(r));
          if (config.stop_at_goal && EvalReachedGoal(r.eval_success)) {
            print(fmt::format("[{}] reached the goal at iteration {} ({} env steps): stopping (stop_at_goal)", label,
                              r.iteration, r.env_steps));
            return false;
          }
          return true;
        });
    if (root) folder.CloseProgress();
    save_policy(summary.state);
    outcome.iterations = summary.state.iteration;
    outcome.env_steps = summary.state.env_steps;
    outcome.eval_env_steps = summary.state.eval_env_steps;
    if (!summary.iterations.empty()) {
      outcome.final_eval_return = summary.iterations.back().eval_return;
      outcome.final_eval_progress = summary.iterations.back().eval_progress;
    } else if (root) {
      // Nothing left to train (a run that failed after its last iteration,
      // at a final write, resumed): its last evaluation is in progress.csv.
      FinalFromProgress(folder.progress_csv(), &outcome);
      outcome.env_steps = summary.state.env_steps;
    }
    outcome.wall_s = summary.wall_s;
    if (root && po.task == LearningTask::kPath) {
      const HierarchicalPolicy final_policy = LoadPolicy(outcome.policy_file);
      const RolloutResult r =
          problem.RecordPathEpisode(final_policy, ArsEvalEpisodeSeed(config.ars, outcome.iterations, 0));
      AtomicOutputFile out(folder.eval_trajectory());
      WriteTrajectoryCsv(r.trajectory, final_policy.spec().CommandDim(), out.stream());
      out.Commit();
    }
  } catch (const ArsDiverged& d) {
    const std::string msg = fmt::format("training diverged in iteration {}: {}; {} is likely too large", d.iteration,
                                        d.what(), d.likely_field);
    mark_failed(msg, d.iteration - 1);
    throw InputError(fmt::format("run {} ({})", label, run_dir.string()), 0, "", msg);
  } catch (const std::bad_alloc&) {
    mark_failed("out of memory", -1);
    throw std::runtime_error(fmt::format("run {} ({}): out of memory", label, run_dir.string()));
  } catch (const std::exception& e) {
    mark_failed(e.what(), -1);
    throw;
  }
  if (root) {
    // The only callback stop is stop_at_goal's.
    folder.Finish(
        {{"iterations", outcome.iterations},
         {"env_steps", outcome.env_steps},
         {"eval_env_steps", outcome.eval_env_steps},
         {"termination", summary.termination == TrainingTermination::kStoppedByCallback
                             ? std::string("reached the goal (stop_at_goal)")
                             : std::string(ToString(summary.termination))},
         {"wall_s_this_call", outcome.wall_s},
         {"final_eval_return",
          std::isfinite(outcome.final_eval_return) ? nlohmann::json(outcome.final_eval_return) : nlohmann::json()}});
  }
  print(fmt::format("[{}] finished: {} iterations, {} env steps, final eval return {:.3f}, {}", label,
                    outcome.iterations, outcome.env_steps, outcome.final_eval_return, FormatDuration(outcome.wall_s)));
  return outcome;
}

}  // namespace hrlq
