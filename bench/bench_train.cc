// Training throughput: environment steps per second of a real ARS training
// run (hrl train's code path: rollouts, ARS update, evaluation rollout,
// progress rows, checkpoints) on 1 and on 2 threads, back to back in one
// process so that the ratio is measured under the same machine load.
//
// Both runs do the same work (results are bit-identical whatever the thread
// count), so the ratio of their wall times is the parallel speed-up.
//
//   bench_train [--method latent] [--path paths/path1.yaml] [--steps 100000]
//               [--directions 8] [--threads-max 2] [--repeat 1]
//
// The fraction of time outside physics is measured with perf on the same
// workload: bench/profile_train.sh.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "core/error.h"
#include "learn/executor.h"
#include "learn/training_run.h"

using namespace hrlq;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"ARS training throughput on 1..N threads"};
  std::string method = "latent", path = "paths/path1.yaml";
  int64_t steps = 100000;
  int directions = 8, threads_max = 2, repeat = 1;
  app.add_option("--method", method, "flat | expert | latent")->check(CLI::IsMember({"flat", "expert", "latent"}));
  app.add_option("--path", path, "path file")->check(CLI::ExistingFile);
  app.add_option("--steps", steps, "training environment steps per measurement")
      ->check(CLI::Range(int64_t{1000}, int64_t{1} << 40));
  app.add_option("--directions", directions, "ARS directions N (2N rollouts per iteration)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--threads-max", threads_max, "measure 1..this many threads")->check(CLI::Range(1, 256));
  app.add_option("--repeat", repeat, "measurements per thread count (the best is kept)")->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);

  try {
    TrainingConfig c;
    c.name = "bench_train";
    c.method = method;
    c.path = path;
    c.ars.num_directions = directions;
    c.ars.top_directions = std::min(4, directions);
    c.max_iterations = int64_t{1} << 30;
    c.max_env_steps = steps;
    c.checkpoint_every = 10;
    std::string why;
    if (!c.IsValid(&why)) throw std::runtime_error(why);

    const fs::path tmp = fs::temp_directory_path() / fmt::format("hrlq_bench_train_{}", ::getpid());
    fmt::print("{} on {}, N = {}, {} training env steps per measurement\n", method, path, directions, steps);
    fmt::print("{:>8} {:>12} {:>12} {:>10} {:>14} {:>14} {:>10}\n", "threads", "train steps", "eval steps",
               "wall s", "train steps/s", "all steps/s", "speed-up");
    double base = 0;
    for (int t = 1; t <= threads_max; ++t) {
      double best = 0, best_all = 0, wall = 0;
      int64_t env_steps = 0, eval_steps = 0;
      for (int r = 0; r < repeat; ++r) {
        auto exec = MakeExecutor(t);
        RunOptions ro;
        ro.quiet = true;
        ro.restart = true;
        const auto t0 = std::chrono::steady_clock::now();
        const RunOutcome o = RunTraining(c, tmp / fmt::format("t{}", t), *exec, ro);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // Training steps are the perturbed rollouts' (the budget's unit);
        // the evaluation rollout of every iteration is simulated too.
        const int64_t evals = o.eval_env_steps;
        const double rate = static_cast<double>(o.env_steps) / s;
        if (rate > best) {
          best = rate;
          best_all = static_cast<double>(o.env_steps + evals) / s;
          env_steps = o.env_steps;
          eval_steps = evals;
          wall = s;
        }
      }
      if (t == 1) base = best;
      fmt::print("{:>8} {:>12} {:>12} {:>10.2f} {:>14.0f} {:>14.0f} {:>9.2f}x\n", t, env_steps, eval_steps, wall, best,
                 best_all, best / base);
    }
    fs::remove_all(tmp);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_train: {}\n", e.what());
    return 2;
  }
  return 0;
}
