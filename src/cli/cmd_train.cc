// hrl train: one ARS training run from a YAML config into a run folder.
#include <fmt/format.h>

#include <optional>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "core/error.h"
#include "io/yaml_fields.h"
#include "learn/executor.h"
#include "learn/run_spec.h"
#include "learn/training_run.h"

namespace hrlq::cli {

void RegisterTrain(CLI::App& app) {
  auto* sub = app.add_subcommand("train", "Train one policy with ARS (resumes an interrupted run in --out)");
  struct Args {
    std::string config, out;
    int threads = 0;
    bool quiet = false, restart = false;
    int64_t max_iterations = -1;
    std::optional<uint64_t> seed;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("config", a->config, "training config (YAML; see bench/EXPERIMENTS.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", a->out, "run folder (default: results/train/<name>)");
  sub->add_option("--threads", a->threads, "threads per process (default: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--max-iterations", a->max_iterations, "override the config's iteration budget")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40));
  sub->add_option("--seed", a->seed,
                  "override the config's ars.seed (the run's one root seed; the default run folder becomes "
                  "results/train/<name>_seed<S>)")
      ->check(SeedValue());
  sub->add_flag("--quiet", a->quiet, "no progress lines");
  sub->add_flag("--restart", a->restart, "discard a previous run in the folder and start over");
  AddRunner(sub, [a] {
    TrainingConfig config = LoadStandaloneTrainingConfig(a->config, /*name_is_folder=*/a->out.empty());
    if (a->max_iterations > 0) config.max_iterations = a->max_iterations;
    if (a->seed) {
      config.ars.seed = *a->seed;
      // Runs of other seeds are other runs: each its own folder by default.
      if (a->out.empty()) config.name += fmt::format("_seed{}", *a->seed);
    }
    const std::string out = a->out.empty() ? "results/train/" + config.name : a->out;
    // The run resolved once: its path file read and parsed, its initial
    // policy loaded. A path file's error names the config and its line (as
    // hrl batch's do), not only the path file.
    const std::string path_file = config.task == LearningTask::kPath ? config.path : std::string();
    RunSpec spec;
    try {
      spec = ResolveRun(std::move(config));
    } catch (const InputError& e) {
      if (path_file.empty() || e.source() != path_file) throw;
      YamlFields f(LoadYamlFile(a->config), a->config, "");
      throw InputError(a->config, f.LineOf("path"), "path", std::string("path file: ") + e.what());
    }
    const auto mpi = MpiIfLaunched();
    auto executor = MakeExecutor(a->threads);
    RunOptions ro;
    ro.quiet = a->quiet;
    ro.restart = a->restart;
    const RunOutcome r = RunTraining(spec, out, *executor, ro);
    if (executor->IsRoot())
      fmt::print("{}: {} ({} iterations, {} env steps), policy {}\n", out,
                 r.status == RunStatus::kAlreadyFinished ? "already finished" : "finished", r.iterations, r.env_steps,
                 r.policy_file.string());
    return 0;
  });
}

}  // namespace hrlq::cli
