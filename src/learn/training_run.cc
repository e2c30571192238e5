#include "learn/training_run.h"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <sstream>
#include <thread>

#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"
#include "hrlq/version.h"
#include "io/sim_config.h"
#include "learn/ars_checkpoint.h"
#include "learn/learning_curve.h"
#include "learn/locomotion_problem.h"
#include "task/path_io.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {

bool Fail(std::string* e, const std::string& m) {
  if (e) *e = m;
  return false;
}

void VisitArs(YamlFields& f, ArsOptions* a) {
  f.Enum("version", &a->version, {{"V1", ArsVersion::kV1}, {"V2", ArsVersion::kV2}});
  f.Field("use_top_directions", &a->use_top_directions);
  f.Field("step_size", &a->step_size);
  f.Field("noise_std", &a->noise_std);
  f.Field("num_directions", &a->num_directions);
  f.Field("top_directions", &a->top_directions);
  f.Field("seed", &a->seed);
  f.Field("eval_episodes", &a->eval_episodes);
  f.Field("pair_shares_episode_seed", &a->pair_shares_episode_seed);
}

void VisitExpert(YamlFields& f, ExpertRewardOptions* e) {
  f.Field("alpha", &e->alpha);
  f.Field("forward_cap_m", &e->forward_cap_m);
  f.Field("window_steps", &e->window_steps);
  f.Field("max_turn_rate_radps", &e->max_turn_rate_radps);
  f.Field("episode_steps", &e->episode_steps);
}

std::string NowIso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json Machine() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  std::string cpu;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return {{"hostname", host}, {"cpu", cpu}, {"hardware_threads", std::thread::hardware_concurrency()}};
}

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 90) return fmt::format("{:.0f}s", s);
  if (s < 5400) return fmt::format("{:.0f}m", s / 60);
  return fmt::format("{:.1f}h", s / 3600);
}

HierarchicalPolicy BasePolicy(const TrainingConfig& c) {
  PolicySpec spec;
  spec.method = *ParseMethod(c.method);
  if (spec.method == PolicyMethod::kLatent) spec.latent_dim = c.latent_dim;
  spec.high_level_bias = c.high_level_bias && spec.HasHighLevel();
  spec.low_level_bias = c.low_level_bias;
  spec.pmtg.control_period_s = c.sim.control_period_s;
  if (c.init_policy.empty()) return HierarchicalPolicy(spec, "config");
  return TransferLowLevel(LoadLowLevel(c.init_policy), spec);
}

}  // namespace

bool TrainingConfig::IsValid(std::string* e) const {
  if (name.empty()) return Fail(e, "name: must not be empty");
  const auto m = ParseMethod(method);
  if (!m) return Fail(e, fmt::format("method: unknown '{}' (flat, expert, latent)", method));
  if (*m == PolicyMethod::kLatent && (latent_dim < 1 || latent_dim > kMaxLatentDim))
    return Fail(e, fmt::format("latent_dim: must be in [1, {}], got {}", kMaxLatentDim, latent_dim));
  if (task != "path" && task != "expert_pretrain")
    return Fail(e, fmt::format("task: unknown '{}' (path, expert_pretrain)", task));
  if (task == "path" && path.empty()) return Fail(e, "path: required for task path");
  if (task == "expert_pretrain" && *m != PolicyMethod::kExpert)
    return Fail(e, "task expert_pretrain: needs method expert");
  if (!(std::isfinite(episode_time_limit_s) && episode_time_limit_s >= 0))
    return Fail(e, "episode_time_limit_s: must be >= 0 (0: the path file's)");
  if (!(std::isfinite(no_progress_s) && no_progress_s >= 0 && no_progress_s <= 3600))
    return Fail(e, "no_progress_s: must be in [0, 3600] (0: off)");
  if (!(std::isfinite(no_progress_m) && no_progress_m > 0 && no_progress_m <= 1000))
    return Fail(e, "no_progress_m: must be in (0, 1000]");
  for (const auto& b : freeze) {
    if (b != "low_level" && b != "high_level")
      return Fail(e, fmt::format("freeze: unknown block '{}' (low_level, high_level)", b));
    if (b == "high_level" && *m == PolicyMethod::kFlat) return Fail(e, "freeze: a flat policy has no high level");
    if (b == "low_level" && init_policy.empty())
      return Fail(e, "freeze: [low_level] needs init_policy (a frozen zero low level cannot walk)");
  }
  if (!init_policy.empty() && *m == PolicyMethod::kFlat)
    return Fail(e, "init_policy: a flat policy has no low level to transfer");
  std::string sub;
  if (!ars.IsValid(&sub)) return Fail(e, "ars." + sub);
  if (max_iterations < 0 || max_env_steps < 0) return Fail(e, "max_iterations / max_env_steps: must be >= 0");
  if (max_iterations == 0 && max_env_steps == 0) return Fail(e, "max_iterations, max_env_steps: give at least one budget");
  if (checkpoint_every < 0) return Fail(e, "checkpoint_every: must be >= 0");
  if (!sim.IsValid(&sub)) return Fail(e, "sim." + sub);
  ExpertRewardOptions ex = expert;
  ex.control_period_s = sim.control_period_s;
  if (!ex.IsValid(&sub)) return Fail(e, "expert." + sub);
  return true;
}

void VisitTrainingConfig(YamlFields& f, TrainingConfig* c) {
  f.Field("name", &c->name);
  f.Field("method", &c->method);
  f.Field("latent_dim", &c->latent_dim);
  f.Field("high_level_bias", &c->high_level_bias);
  f.Field("low_level_bias", &c->low_level_bias);
  f.Field("task", &c->task);
  f.Field("path", &c->path);
  f.Field("episode_time_limit_s", &c->episode_time_limit_s);
  f.Field("no_progress_s", &c->no_progress_s);
  f.Field("no_progress_m", &c->no_progress_m);
  f.Field("init_policy", &c->init_policy);
  f.Field("freeze", &c->freeze);
  f.Section("ars", [&](YamlFields& a) { VisitArs(a, &c->ars); });
  f.Field("max_iterations", &c->max_iterations);
  f.Field("max_env_steps", &c->max_env_steps);
  f.Field("checkpoint_every", &c->checkpoint_every);
  if (f.reading()) {
    const YAML::Node s = f.Raw("sim");
    if (s) {
      // A sim section starts from the defaults (or its preset) and overrides fields.
      c->sim = SimOptionsFromYaml(s, f.source());
    }
  } else {
    f.Put("sim", SimOptionsToYaml(c->sim));
  }
  f.Section("expert", [&](YamlFields& x) { VisitExpert(x, &c->expert); });
}

TrainingConfig TrainingConfigFromYaml(const YAML::Node& node, const std::string& source) {
  TrainingConfig c;
  YamlFields f(node, source, "");
  VisitTrainingConfig(f, &c);
  f.Finish();
  c.expert.control_period_s = c.sim.control_period_s;
  std::string err;
  if (!c.IsValid(&err)) {
    const std::string field = err.substr(0, err.find(':'));
    const std::string top = field.substr(0, field.find('.'));
    throw InputError(source, f.LineOf(top.c_str()), field, err.substr(err.find(':') + 2));
  }
  return c;
}

TrainingConfig LoadTrainingConfig(const std::string& path) { return TrainingConfigFromYaml(LoadYamlFile(path), path); }

TrainingConfig LoadStandaloneTrainingConfig(const std::string& path) {
  const YAML::Node node = LoadYamlFile(path);
  TrainingConfig c = TrainingConfigFromYaml(node, path);
  std::string why;
  if (!IsFolderName(c.name, &why)) {
    YamlFields f(node, path, "");
    throw InputError(path, f.LineOf("name"), "name", why);
  }
  return c;
}

YAML::Node TrainingConfigToYaml(const TrainingConfig& c) {
  YAML::Node out(YAML::NodeType::Map);
  YamlFields f(&out);
  TrainingConfig copy = c;
  VisitTrainingConfig(f, &copy);
  return out;
}

std::string TrainingConfigText(const TrainingConfig& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << TrainingConfigToYaml(c);
  return std::string(e.c_str()) + "\n";
}

namespace {
std::string Fnv1a64(const std::string& bytes) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : bytes) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}
}  // namespace

std::string TrainingConfigHash(const TrainingConfig& c) { return Fnv1a64(TrainingConfigText(c)); }

std::string TrainingConfigBudgetFreeHash(const TrainingConfig& c) {
  TrainingConfig free = c;
  free.max_iterations = 0;
  free.max_env_steps = 0;
  return Fnv1a64(TrainingConfigText(free));
}

std::string FileHash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  std::ostringstream ss;
  ss << in.rdbuf();
  return Fnv1a64(ss.str());
}

RunFolderInfo ReadRunFolder(const fs::path& run_dir) {
  RunFolderInfo info;
  const fs::path m = run_dir / "manifest.json";
  if (!fs::exists(m)) return info;
  try {
    const auto j = nlohmann::json::parse(ReadFileOrThrow(m));
    info.status = j.value("status", "");
    info.config_hash = j.value("config_hash", "");
    info.iterations = j.value("iterations", int64_t{0});
    info.init_policy_hash = j.value("init_policy_hash", "");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(m.string(), 0, "", std::string("corrupt manifest: ") + e.what());
  }
  // The folder's resolved config, for a comparison without budgets (a
  // folder whose config no longer reads is simply not extensible).
  try {
    if (fs::exists(run_dir / "config.yaml"))
      info.budget_free_hash = TrainingConfigBudgetFreeHash(LoadTrainingConfig((run_dir / "config.yaml").string()));
  } catch (const std::exception& e) {
    // Not an error here: only a budget extension needs it, and that is then
    // refused. Said, so that the refusal has its cause.
    spdlog::warn("{}: the run's config no longer reads, so the run cannot be extended: {}",
                 (run_dir / "config.yaml").string(), e.what());
    info.budget_free_hash.clear();
  }
  try {
    if (fs::exists(run_dir / "checkpoint.json")) {
      const ArsCheckpoint cp = LoadArsCheckpoint(run_dir / "checkpoint.json");
      info.checkpoint_iteration = cp.state.iteration;
      info.checkpoint_env_steps = cp.state.env_steps;
    }
  } catch (const std::exception& e) {
    spdlog::warn("{}: unreadable checkpoint, treated as none when matching the folder: {}", (run_dir / "checkpoint.json").string(),
                 e.what());
    info.checkpoint_iteration = info.checkpoint_env_steps = -1;
  }
  return info;
}

FolderMatch MatchRunFolder(const TrainingConfig& config, const RunFolderInfo& info, std::string* why) {
  auto other = [&](const std::string& m) {
    if (why) *why = m;
    return FolderMatch::kOther;
  };
  if (info.config_hash.empty()) return FolderMatch::kEmpty;
  if (!config.init_policy.empty() && !info.init_policy_hash.empty() &&
      FileHash(config.init_policy) != info.init_policy_hash)
    return other(fmt::format("its initial policy {} has changed since the run was trained", config.init_policy));
  const std::string hash = TrainingConfigHash(config);
  if (info.config_hash == hash) return FolderMatch::kSame;
  if (info.budget_free_hash.empty() || info.budget_free_hash != TrainingConfigBudgetFreeHash(config))
    return other(fmt::format("this folder holds a run of another config ({} there, {} now)", info.config_hash, hash));
  if (info.checkpoint_iteration < 0)
    return other("this folder holds a run of the same config with another budget, and no checkpoint to continue from");
  const bool past = (config.max_iterations > 0 && info.checkpoint_iteration >= config.max_iterations) ||
                    (config.max_env_steps > 0 && info.checkpoint_env_steps >= config.max_env_steps);
  if (past)
    return other(fmt::format(
        "this folder holds a run of the same config that already went to {} iterations and {} env steps, past the "
        "budget now asked for (max_iterations {}, max_env_steps {}); a shorter run needs another folder",
        info.checkpoint_iteration, info.checkpoint_env_steps, config.max_iterations, config.max_env_steps));
  return FolderMatch::kLongerBudget;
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
  po.task = config.task == "path" ? LearningTask::kPath : LearningTask::kExpertPretrain;
  po.sim = config.sim;
  if (po.task == LearningTask::kPath) po.path = LoadPathFile(config.path);
  if (config.episode_time_limit_s > 0) po.path_task.time_limit_s = config.episode_time_limit_s;
  po.path_task.no_progress_s = config.no_progress_s;
  po.path_task.no_progress_m = config.no_progress_m;
  po.expert = config.expert;
  po.expert.control_period_s = config.sim.control_period_s;
  po.frozen_blocks = config.freeze;
  const LocomotionProblem problem(BasePolicy(config), po);

  RunFolderInfo info = ReadRunFolder(run_dir);
  std::string why;
  const FolderMatch match = options.restart ? FolderMatch::kEmpty : MatchRunFolder(config, info, &why);
  if (match == FolderMatch::kOther)
    throw InputError(manifest_path.string(), 0, "config_hash", why + "; use another folder or restart");
  if (match == FolderMatch::kSame && info.status == "finished") {
    outcome.status = RunStatus::kAlreadyFinished;
    outcome.iterations = info.iterations;
    if (fs::exists(progress_csv)) {
      const LearningCurve c = ReadLearningCurve(progress_csv);  // accepts NaN evaluations
      if (!c.empty()) {
        outcome.env_steps = static_cast<int64_t>(c.env_steps.back());
        outcome.final_eval_return = c.eval_return.back();
        outcome.final_eval_progress = c.eval_progress.back();
      }
    }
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
                             {"machine", Machine()},
                             {"executor", executor.Describe()},
                             {"max_iterations", config.max_iterations},
                             {"max_env_steps", config.max_env_steps},
                             {"iterations", state.iteration},
                             {"resumed_from_iteration", resumed ? nlohmann::json(state.iteration) : nlohmann::json()}};
  if (!config.init_policy.empty()) manifest["init_policy_hash"] = FileHash(config.init_policy);
  if (match == FolderMatch::kLongerBudget) manifest["extended_from_config_hash"] = info.config_hash;
  std::unique_ptr<std::ofstream> csv_out;
  std::unique_ptr<CsvWriter> csv;
  const std::vector<std::string> header = IterationReport::CsvHeader();
  if (root) {
    // progress.csv: keep the rows up to the resume point (checked before
    // anything is written), rewritten atomically.
    std::string kept;
    {
      std::ostringstream ss;
      CsvWriter w(ss, header);
      if (resumed && !fs::exists(progress_csv))
        throw InputError(progress_csv.string(), 0, "",
                         fmt::format("missing, but the checkpoint is at iteration {}: its rows would be lost "
                                     "(restore the file, or start over with --restart)",
                                     state.iteration));
      int64_t kept_rows = 0;
      if (resumed) {
        // Rows are kept as text (evaluation cells may be "nan"): those whose
        // iteration (first cell) is within the checkpoint.
        std::istringstream in(ReadFileOrThrow(progress_csv));
        std::string line;
        std::getline(in, line);  // header
        while (std::getline(in, line)) {
          const std::string first = line.substr(0, line.find(','));
          int64_t it = 0;
          const auto [ptr, ec] = std::from_chars(first.data(), first.data() + first.size(), it);
          if (ec == std::errc() && ptr == first.data() + first.size() && it <= state.iteration) {
            ss << line << '\n';
            ++kept_rows;
          }
        }
        if (kept_rows != state.iteration)
          throw InputError(progress_csv.string(), 0, "",
                           fmt::format("has {} rows for iterations 1 to {}, the checkpoint's iterations: rows "
                                       "are missing (restore the file, or start over with --restart)",
                                       kept_rows, state.iteration));
      }
      kept = ss.str();
    }
    CreateOutputFolder(run_dir);
    WriteFileAtomic(run_dir / "config.yaml", TrainingConfigText(config));
    WriteFileAtomic(manifest_path, manifest.dump(2) + "\n");
    WriteFileAtomic(progress_csv, kept);
    csv_out = std::make_unique<std::ofstream>(progress_csv, std::ios::app);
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
    print(fmt::format("[{}] {} on {}, {} parameters ({} free), {}", label, config.method,
                      config.task == "path" ? config.path : std::string("expert pre-training"), problem.Dim(),
                      static_cast<int>(problem.FreeMask().sum()), executor.Describe()));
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
    summary = TrainArs(
        config.ars, to, problem, executor, std::move(state), [&](const IterationReport& r, const ArsState& s) {
          if (root) {
            const std::vector<double> row = r.CsvRow();
            std::string line;
            for (size_t i = 0; i < row.size(); ++i) line += (i ? "," : "") + FormatDouble(row[i]);
            *csv_out << line << '\n';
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
          print(fmt::format("[{}] iter {}{} | steps {} | eval {:.3f} (best {:.3f}, progress {:.2f}) | perturbed "
                            "mean {:.3f} max {:.3f} | {:.0f} steps/s | left {}",
                            label, r.iteration,
                            config.max_iterations > 0 ? fmt::format("/{}", config.max_iterations) : std::string(),
                            r.env_steps, r.eval_return, best_eval, r.eval_progress, r.perturbed_return_mean,
                            r.perturbed_return_max, done_steps / std::max(wall, 1e-9), FormatDuration(left)));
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
    }
    outcome.wall_s = summary.wall_s;
    if (root && po.task == LearningTask::kPath) {
      const HierarchicalPolicy final_policy = LoadPolicy(outcome.policy_file);
      const RolloutResult r = problem.RecordPathEpisode(final_policy, ArsEvalEpisodeSeed(config.ars, outcome.iterations, 0));
      AtomicOutputFile out(run_dir / "eval_trajectory.csv");
      WriteTrajectoryCsv(r.trajectory, final_policy.spec().CommandDim(), out.stream());
      out.Commit();
    }
  } catch (const ArsDiverged& d) {
    const std::string msg =
        fmt::format("training diverged in iteration {}: {}; {} is likely too large", d.iteration, d.what(),
                    d.likely_field);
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
    manifest["termination"] = std::string(ToString(summary.termination));
    manifest["wall_s_this_call"] = outcome.wall_s;
    manifest["final_eval_return"] = std::isfinite(outcome.final_eval_return) ? nlohmann::json(outcome.final_eval_return)
                                                                             : nlohmann::json();
    WriteFileAtomic(manifest_path, manifest.dump(2) + "\n");
  }
  print(fmt::format("[{}] finished: {} iterations, {} env steps, final eval return {:.3f}, {}", label,
                    outcome.iterations, outcome.env_steps, outcome.final_eval_return, FormatDuration(outcome.wall_s)));
  return outcome;
}

}  // namespace hrlq
