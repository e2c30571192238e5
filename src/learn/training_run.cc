#include "learn/training_run.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/folder_lock.h"
#include "core/random.h"
#include "hrlq/version.h"
#include "learn/ars_checkpoint.h"
#include "learn/learning_curve.h"
#include "learn/locomotion_problem.h"
#include "task/path_io.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {

// DeriveSeed tag of the high level's random initial weights ("HLINIT").
constexpr uint64_t kTagHighLevelInit = 0x484c494e4954ULL;
constexpr uint64_t kTagLowLevelCommandInit = 0x4c4c434d44ULL;

HierarchicalPolicy BasePolicy(const TrainingConfig& c) {
  HierarchicalPolicy policy = c.init_policy.empty() ? StartingPolicy(c, nullptr) : [&] {
    const TransferableLowLevel low = LoadLowLevel(c.init_policy);
    return StartingPolicy(c, &low);
  }();
  if (c.high_level_init_std > 0 && policy.HasHighLevel()) {
    const ParameterBlock* block = policy.layout().Find("high_level.weights");
    HRLQ_CHECK(block != nullptr, "a policy with a high level has high_level.weights");
    Eigen::VectorXd theta = policy.GetParameters();
    Rng rng(DeriveSeed(c.ars.seed, {kTagHighLevelInit}));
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
    Rng rng(DeriveSeed(c.ars.seed, {kTagLowLevelCommandInit}));
    // Row-major (linear_policy.h): W(r, col) at r * inputs + col; the command
    // is the last k inputs.
    for (int r = 0; r < outputs; ++r)
      for (int j = 0; j < k; ++j)
        theta[block->offset + r * inputs + (inputs - k + j)] = c.low_level_command_init_std * rng.Normal();
    policy.SetParameters(theta);
  }
  return policy;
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
  std::string err;
  if (!config.IsValid(&err)) throw InputError(config.name, 0, "", err);
  const bool root = executor.IsRoot();
  auto print = [&](const std::string& line) {
    if (!root || options.quiet) return;
    if (options.print)
      options.print(line);
    else
      fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  const std::string hash = TrainingConfigHash(config);
  const std::string label = options.label.empty() ? config.name : options.label;
  RunOutcome outcome;
  outcome.policy_file = run_dir / "policy.json";
  const fs::path progress_csv = run_dir / "progress.csv", checkpoint = run_dir / "checkpoint.json",
                 manifest_path = run_dir / "manifest.json";

  // The problem first: errors in the config's own files (path, initial
  // policy) come before any about the folder.
  LocomotionProblemOptions po;
  po.task = config.task;
  po.sim = config.sim;
  if (po.task == LearningTask::kPath) po.path = LoadPathFile(config.path);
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
  const LocomotionProblem problem(BasePolicy(config), po);

  // One writer per run folder (core/folder_lock.h): the root holds it from
  // before it reads the folder's state until the run's last write.
  // Under MPI every rank learns whether the root has it.
  std::unique_ptr<FolderLock> lock;
  std::exception_ptr lock_error;
  if (root) try {
      lock = std::make_unique<FolderLock>(run_dir);
    } catch (...) {
      lock_error = std::current_exception();
    }
  if (executor.ShareFromRoot(lock_error ? 1 : 0)) {
    if (lock_error) std::rethrow_exception(lock_error);
    throw InputError(run_dir.string(), 0, "", "stopped: the root process could not lock the folder");
  }
  RunFolderInfo info = ReadRunFolder(run_dir);
  std::string why;
  const FolderMatch match = options.restart ? FolderMatch::kEmpty : MatchRunFolder(config, info, &why);
  if (match == FolderMatch::kOther)
    throw InputError(manifest_path.string(), 0, "config_hash", why + "; use another folder or restart");
  if (match == FolderMatch::kSame && info.status == "finished") {
    outcome.status = RunStatus::kAlreadyFinished;
    outcome.iterations = info.iterations;
    FinalFromProgress(progress_csv, &outcome);
    print(fmt::format("[{}] already finished ({} iterations)", label, info.iterations));
    return outcome;
  }

  // Start or resume.
  ArsState state;
  bool resumed = false;
  if ((match == FolderMatch::kSame || match == FolderMatch::kLongerBudget) && fs::exists(checkpoint)) {
    ArsCheckpoint cp = LoadArsCheckpoint(checkpoint);
    if (ArsOptionsToJson(cp.options) != ArsOptionsToJson(config.ars))
      throw InputError(checkpoint.string(), 0, "options", "ARS options differ from the config's");
    CheckArsStateFits(cp.state, problem, checkpoint.string());
    state = std::move(cp.state);
    resumed = true;
    outcome.resumed_from_iteration = state.iteration;
  } else {
    state = InitialArsState(problem, problem.base().GetParameters());
  }

  nlohmann::json manifest = {{"project", "hrlq"},
                             {"version", kVersion},
                             {"git", kGitDescribe},
                             {"config_hash", hash},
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
  if (!config.init_policy.empty()) manifest["init_policy_hash"] = FileHash(config.init_policy);
  if (!config.path.empty()) manifest["path_hash"] = PathGeometryHash(config.path);
  if (match == FolderMatch::kLongerBudget) manifest["extended_from_config_hash"] = info.config_hash;
  std::unique_ptr<std::ofstream> csv_out;
  std::unique_ptr<CsvWriter> csv;
  const std::vector<std::string> header = IterationReport::CsvHeader();
  if (root) {
    // progress.csv: keep the rows up to the resume point (checked before
    // anything is written), rewritten atomically.
    // Checked before anything is written.
    const std::string kept = KeptProgressRows(progress_csv, header, resumed, state.iteration);
    CreateOutputFolder(run_dir);
    WriteFileAtomic(run_dir / "config.yaml", TrainingConfigText(config));
    WriteFileAtomic(manifest_path, manifest.dump(2) + "\n");
    WriteFileAtomic(progress_csv, kept);
    csv_out = std::make_unique<std::ofstream>(progress_csv, std::ios::app);
    csv = std::make_unique<CsvWriter>(*csv_out, header, CsvWriter::Text::kPlain, /*header_written=*/true);
  }

  TrainerOptions to;
  to.max_iterations = config.max_iterations;
  to.max_env_steps = config.max_env_steps;
  to.checkpoint_every = config.checkpoint_every;
  to.checkpoint_at_end = true;
  to.checkpoint_path = checkpoint;
  const int dim = problem.ObsStatsDim();
  auto save_policy = [&](const ArsState& s) {
    if (!root) return;
    const ObsNormalisation norm = NormalisationFor(config.ars.version, s.obs_stats, dim);
    SavePolicy(problem.MakePolicy(s.params, norm, s.obs_stats.count()), outcome.policy_file);
  };
  if (resumed && match == FolderMatch::kLongerBudget)
    print(fmt::format("[{}] longer budget: continuing at iteration {} ({} env steps)", label, state.iteration,
                      state.env_steps));
  else if (resumed)
    print(fmt::format("[{}] resuming at iteration {} ({} env steps)", label, state.iteration, state.env_steps));
  else
    print(fmt::format("[{}] {} on {}, {} parameters ({} free), {}", label, MethodName(config.method),
                      config.task == LearningTask::kPath ? config.path : std::string("expert pre-training"),
                      problem.Dim(), static_cast<int>(problem.FreeMask().sum()), executor.Describe()));
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t start_iteration = state.iteration, start_steps = state.env_steps;
  double best_eval = -std::numeric_limits<double>::infinity();
  if (root && resumed) {  // the best so far includes the rows kept from before the resume point
    for (double v : ReadLearningCurve(progress_csv).eval_return)
      if (std::isfinite(v)) best_eval = std::max(best_eval, v);
  }
  // From here on the manifest says "running": any failure must say "failed"
  // instead, with the error, so that no folder is left looking alive.
  auto mark_failed = [&](const std::string& error, int64_t iterations) {
    if (!root) return;
    manifest["status"] = "failed";
    manifest["failed_at"] = NowIso();
    manifest["error"] = error;
    if (iterations >= 0) manifest["iterations"] = iterations;
    try {
      WriteFileAtomic(manifest_path, manifest.dump(2) + "\n");
    } catch (const std::exception&) {
      // The original error is the one to report.
    }
  };
  TrainingSummary summary;
  try {
    summary =
        TrainArs(config.ars, to, problem, executor, std::move(state), [&](const IterationReport& r, const ArsState& s) {
          if (root) {
            csv->Row(r.CsvRow());
            csv_out->flush();
            if (config.checkpoint_every > 0 && s.iteration % config.checkpoint_every == 0) save_policy(s);
          }
          best_eval = std::max(best_eval, r.eval_return);
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double done_iter = static_cast<double>(r.iteration - start_iteration);
          const double done_steps = static_cast<double>(r.env_steps - start_steps);
          double left = std::numeric_limits<double>::quiet_NaN();
          if (config.max_iterations > 0) left = wall / done_iter * (config.max_iterations - r.iteration);
          if (config.max_env_steps > 0) {
            const double by_steps = wall / std::max(1.0, done_steps) * (config.max_env_steps - r.env_steps);
            left = std::isfinite(left) ? std::min(left, by_steps) : by_steps;
          }
          print(fmt::format(
              "[{}] iter {}{} | steps {} | eval {:.3f} (best {:.3f}, progress {:.2f}) | perturbed "
              "mean {:.3f} max {:.3f} | {:.0f} steps/s | left {}",
              label, r.iteration, config.max_iterations > 0 ? fmt::format("/{}", config.max_iterations) : std::string(),
              r.env_steps, r.eval_return, best_eval, r.eval_progress, r.perturbed_return_mean, r.perturbed_return_max,
              done_steps / std::max(wall, 1e-9), FormatDuration(left)));
          if (config.stop_at_goal && EvalReachedGoal(r.eval_success)) {
            print(fmt::format("[{}] reached the goal at iteration {} ({} env steps): stopping (stop_at_goal)", label,
                              r.iteration, r.env_steps));
            return false;
          }
          return true;
        });
    if (root) csv_out->close();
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
      FinalFromProgress(progress_csv, &outcome);
      outcome.env_steps = summary.state.env_steps;
    }
    outcome.wall_s = summary.wall_s;
    if (root && po.task == LearningTask::kPath) {
      const HierarchicalPolicy final_policy = LoadPolicy(outcome.policy_file);
      const RolloutResult r =
          problem.RecordPathEpisode(final_policy, ArsEvalEpisodeSeed(config.ars, outcome.iterations, 0));
      AtomicOutputFile out(run_dir / "eval_trajectory.csv");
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
    manifest["status"] = "finished";
    manifest["finished_at"] = NowIso();
    manifest["iterations"] = outcome.iterations;
    manifest["env_steps"] = outcome.env_steps;
    manifest["eval_env_steps"] = outcome.eval_env_steps;
    // The only callback stop is stop_at_goal's.
    manifest["termination"] = summary.termination == TrainingTermination::kStoppedByCallback
                                  ? std::string("reached the goal (stop_at_goal)")
                                  : std::string(ToString(summary.termination));
    manifest["wall_s_this_call"] = outcome.wall_s;
    manifest["final_eval_return"] =
        std::isfinite(outcome.final_eval_return) ? nlohmann::json(outcome.final_eval_return) : nlohmann::json();
    WriteFileAtomic(manifest_path, manifest.dump(2) + "\n");
  }
  print(fmt::format("[{}] finished: {} iterations, {} env steps, final eval return {:.3f}, {}", label,
                    outcome.iterations, outcome.env_steps, outcome.final_eval_return, FormatDuration(outcome.wall_s)));
  return outcome;
}

}  // namespace hrlq
