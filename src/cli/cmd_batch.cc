// hrl batch: run an experiment file (bench/EXPERIMENTS.md): every training
// run, the hyper-parameter selection of each stage, and the aggregated
// learning curves and summary.
#include <fmt/format.h>

#include <exception>
#include <filesystem>

#include "cli/commands.h"
#include "core/error.h"
#include "learn/executor.h"
#include "learn/run_folder.h"
#include "study/batch.h"

namespace hrlq::cli {

void RegisterBatch(CLI::App& app) {
  auto* sub = app.add_subcommand("batch",
                                 "Run an experiment: its training runs (resuming interrupted ones, "
                                 "skipping finished ones), the selection "
                                 "of each stage's hyper-parameters and the aggregated learning "
                                 "curves (see bench/EXPERIMENTS.md)");
  struct Args {
    std::string file, results;
    std::vector<std::string> only, adopt;
    int threads = 0;
    bool quiet = false, dry_run = false, aggregate_only = false;
  };
  auto a = std::make_shared<Args>();
  // No CLI11 file check: a missing file is reported like every other input
  // error, one line, exit status 2.
  sub->add_option("file", a->file, "experiment file (YAML)")->required();
  auto* dry =
      sub->add_flag("--dry-run", a->dry_run, "print the plan (runs, settings, seeds, done / partial / to do) and stop");
  sub->add_flag("--aggregate-only", a->aggregate_only, "no runs: only the curves and summary of finished stages")
      ->excludes(dry);
  sub->add_option("--only", a->only, "run only this stage (repeatable); its dependencies must be finished")
      ->allow_extra_args(false);
  sub->add_option("--adopt", a->adopt,
                  "a finished run folder (hrl train's), or a folder of them: a run of the batch with the same "
                  "config but for its name is copied from it instead of trained (repeatable)");
  sub->add_option("--threads", a->threads, "threads per process (default: all cores)")->check(CLI::Range(0, 1024));
  sub->add_flag("--quiet", a->quiet, "no per-iteration lines");
  sub->add_option("--results", a->results, "the experiment's results folder (default: the file's results_dir)");
  AddRunner(sub, [a] {
    const auto mpi = MpiIfLaunched();
    try {
      auto executor = MakeExecutor(a->threads);
      BatchOptions o;
      o.only = a->only;
      o.dry_run = a->dry_run;
      o.aggregate_only = a->aggregate_only;
      o.results_dir = a->results;
      if (executor->IsRoot()) {
        std::vector<std::filesystem::path> dirs;
        for (const std::string& d : a->adopt) {
          const auto found = RunFoldersIn(d);
          dirs.insert(dirs.end(), found.begin(), found.end());
        }
        o.adopt = AdoptableRuns(dirs);
      }
      const BatchResult r = RunBatchFile(a->file, o, *executor, a->quiet);
      if (executor->IsRoot() && !o.dry_run && !o.aggregate_only)
        fmt::print("[batch] {} runs trained, {} already finished\n", r.trained, r.already_finished);
    } catch (const InputError&) {
      // Every rank stops; only the root reports (main prints the error).
      if (!mpi || mpi->IsRoot()) throw;
      return kExitInputError;
    } catch (const std::exception&) {
      if (!mpi || mpi->IsRoot()) throw;
      return 1;
    }
    return 0;
  });
}

}  // namespace hrlq::cli
