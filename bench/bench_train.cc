// Training throughput: environment steps per second of a real ARS training
// run (hrl train's code path: rollouts, ARS update, evaluation rollouts,
// progress rows, checkpoints) on 1 and on 2 threads of one process, and on
// 2 MPI ranks of 1 thread each, back to back in one run so that the ratios
// are measured under the same machine load.
//
// Every configuration does the same work (results are bit-identical
// whatever the thread or rank count), so the ratio of their rates is the
// parallel speed-up. With --repeat R the configurations take turns R times
// (1 thread, 2 threads, 2 ranks, 1 thread, ...) and the best of each is kept.
//
//   bench_train [--method latent] [--path paths/path1.yaml] [--steps 100000]
//               [--directions 8] [--threads-max 2] [--mpi-ranks 2] [--repeat 1]
//
// The MPI measurement re-launches this program under the mpirun CMake found
// (`mpirun -n R --bind-to none --oversubscribe --allow-run-as-root
// bench_train --mpi-child ...`, printed with the results); --mpi-ranks 0
// skips it. The fraction of time outside physics is measured with perf on
// the same workload: bench/profile_train.sh.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <stdio.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "learn/executor.h"
#include "learn/training_run.h"

using namespace hrlq;
namespace fs = std::filesystem;

namespace {

struct Measurement {
  int64_t env_steps = 0, eval_steps = 0;
  double wall_s = 0;
  double Rate() const { return static_cast<double>(env_steps) / wall_s; }
  double AllRate() const { return static_cast<double>(env_steps + eval_steps) / wall_s; }
};

Measurement Measure(const TrainingConfig& c, const fs::path& dir, Executor& exec) {
  RunOptions ro;
  ro.quiet = true;
  ro.restart = true;
  const auto t0 = std::chrono::steady_clock::now();
  const RunOutcome o = RunTraining(c, dir, exec, ro);
  Measurement m;
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Training steps are the perturbed rollouts' (the budget's unit); the
  // evaluation rollouts of every iteration are simulated too.
  m.env_steps = o.env_steps;
  m.eval_steps = o.eval_env_steps;
  return m;
}

std::string LoadAverage() {
  double l[3] = {0, 0, 0};
  if (getloadavg(l, 3) != 3) return "?";
  return fmt::format("{:.2f} {:.2f} {:.2f}", l[0], l[1], l[2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ARS training throughput on 1..N threads and on MPI ranks"};
  std::string method = "latent", path = "paths/path1.yaml", child_dir;
  int64_t steps = 100000;
  int directions = 8, threads_max = 2, ranks = 2, repeat = 1;
  app.add_option("--method", method, "flat | expert | latent")->check(CLI::IsMember({"flat", "expert", "latent"}));
  app.add_option("--path", path, "path file")->check(CLI::ExistingFile);
  app.add_option("--steps", steps, "training environment steps per measurement")
      ->check(CLI::Range(int64_t{1000}, int64_t{1} << 40));
  app.add_option("--directions", directions, "ARS directions N (2N rollouts per iteration)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--threads-max", threads_max, "measure 1..this many threads")->check(CLI::Range(1, 256));
  app.add_option("--mpi-ranks", ranks, "also measure this many MPI ranks of 1 thread (0: no)")
      ->check(CLI::Range(0, 256));
  app.add_option("--repeat", repeat, "measurements per configuration (the best is kept)")->check(CLI::Range(1, 100));
  app.add_option("--mpi-child", child_dir, "(internal) one measurement under mpirun, into this folder");
  CLI11_PARSE(app, argc, argv);

  try {
    TrainingConfig c;
    c.name = "bench_train";
    c.method = *ParseMethod(method);
    c.path = path;
    c.ars.num_directions = directions;
    c.ars.top_directions = std::min(4, directions);
    c.max_iterations = int64_t{1} << 30;
    c.max_env_steps = steps;
    c.checkpoint_every = 10;
    std::string why;
    if (!c.IsValid(&why)) throw std::runtime_error(why);

    if (!child_dir.empty()) {
      // Under mpirun: every rank trains; rank 0 prints the measurement.
      MpiSession mpi(&argc, &argv);
      auto exec = MakeExecutor(1);
      const Measurement m = Measure(c, child_dir, *exec);
      if (exec->IsRoot())
        fmt::print("bench_train_mpi {} {} {:.17g} {}\n", m.env_steps, m.eval_steps, m.wall_s, exec->Describe());
      return 0;
    }

    const fs::path tmp = fs::temp_directory_path() / fmt::format("hrlq_bench_train_{}", ::getpid());
    std::string mpi_command;
#if defined(HRLQ_HAVE_MPI) && defined(HRLQ_MPIEXEC)
    if (ranks > 0) {
      const fs::path self = fs::canonical("/proc/self/exe");
      mpi_command = fmt::format(
          "{} -n {} --bind-to none --oversubscribe --allow-run-as-root {} --mpi-child {} --method {} --path {} "
          "--steps {} --directions {}",
          HRLQ_MPIEXEC, ranks, self.string(), (tmp / "mpi").string(), method, path, steps, directions);
    }
#else
    if (ranks > 0) fmt::print("(built without MPI: no MPI measurement)\n");
#endif
    // Configurations: 1..threads_max threads, then the ranks.
    const int configs = threads_max + (mpi_command.empty() ? 0 : 1);
    std::vector<std::optional<Measurement>> best(configs);
    std::vector<std::string> load(configs);
    fmt::print("{} on {}, N = {}, {} training env steps per measurement, best of {}\n", method, path, directions, steps,
               repeat);
    for (int r = 0; r < repeat; ++r) {
      for (int k = 0; k < configs; ++k) {
        const std::string before = LoadAverage();
        Measurement m;
        if (k < threads_max) {
          ThreadExecutor exec(k + 1);
          m = Measure(c, tmp / fmt::format("t{}", k + 1), exec);
        } else {
          FILE* p = ::popen(mpi_command.c_str(), "r");
          if (!p) throw std::runtime_error("cannot run " + mpi_command);
          std::string out;
          char buf[4096];
          while (std::fgets(buf, sizeof buf, p)) out += buf;
          const int status = ::pclose(p);
          const size_t at = out.find("bench_train_mpi ");
          if (status != 0 || at == std::string::npos)
            throw std::runtime_error(fmt::format("{} failed (status {}): {}", mpi_command, status, out));
          std::istringstream in(out.substr(at + 16));
          in >> m.env_steps >> m.eval_steps >> m.wall_s;
        }
        if (!best[k] || m.Rate() > best[k]->Rate()) {
          best[k] = m;
          load[k] = before;
        }
      }
    }
    fmt::print("{:>16} {:>12} {:>12} {:>10} {:>14} {:>14} {:>10}  {}\n", "executor", "train steps", "eval steps",
               "wall s", "train steps/s", "all steps/s", "speed-up", "load average before (1, 5, 15 min)");
    for (int k = 0; k < configs; ++k) {
      const Measurement& m = *best[k];
      const std::string name =
          k < threads_max ? fmt::format("{} thread{}", k + 1, k ? "s" : "") : fmt::format("{} ranks x 1", ranks);
      fmt::print("{:>16} {:>12} {:>12} {:>10.2f} {:>14.0f} {:>14.0f} {:>9.2f}x  {}\n", name, m.env_steps, m.eval_steps,
                 m.wall_s, m.Rate(), m.AllRate(), m.Rate() / best[0]->Rate(), load[k]);
    }
    if (!mpi_command.empty()) fmt::print("MPI measurement: {}\n", mpi_command);
    fs::remove_all(tmp);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_train: {}\n", e.what());
    return 2;
  }
  return 0;
}
