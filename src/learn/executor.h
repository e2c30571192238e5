#pragma once
// Parallel evaluation of independent episodes: the machinery around ARS.
//
// ARS builds a batch of episode jobs (perturbed parameters and an episode
// seed each), hands it to an Executor and gets the outcomes back in job
// order. How the batch is spread (threads of one process, MPI ranks times
// threads) is the executor's business and never changes the numbers: every
// episode is a deterministic function of its job, and outcomes are placed by
// job index, so results are bit-identical for any thread or rank count.
//
//   ThreadExecutor exec(/*num_threads=*/4);
//   std::vector<EpisodeOutcome> out = exec.Run(problem, norm, jobs);
//
// Under mpirun, every rank builds the same batch (same parameters, same
// deterministic noise), evaluates its share and receives everyone's outcomes:
//
//   int main(int argc, char** argv) {
//     hrlq::MpiSession mpi(&argc, &argv);
//     auto exec = hrlq::MakeExecutor(num_threads);  // MPI if size > 1
//     ... train ...; if (exec->IsRoot()) write files and print;
//   }
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "learn/problem.h"

#if defined(HRLQ_HAVE_MPI)
#include <mpi.h>
#endif

namespace hrlq {

// One episode to run: Problem::Evaluate(params, norm, episode_seed, collect_obs_stats).
struct EpisodeJob {
  Eigen::VectorXd params;  // Problem::Dim()
  uint64_t episode_seed = 0;
  bool collect_obs_stats = false;  // ask for the visited observations (ARS V2)
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Runs every job on `problem` and returns the outcomes in job order.
  // All jobs of a batch share one observation normalisation (ARS freezes it
  // during an iteration); a batch with several normalisations is several
  // calls. If an episode throws, Run throws (on every MPI rank) after the
  // batch has finished; the first failing job by index wins.
  virtual std::vector<EpisodeOutcome> Run(const Problem& problem, const ObsNormalisation& norm,
                                          const std::vector<EpisodeJob>& jobs) = 0;
  // Whether this process should write files and print (rank 0; always true
  // without MPI). Every process runs the same training loop.
  virtual bool IsRoot() const = 0;
  // E.g. "2 threads" or "4 MPI ranks x 2 threads", for logs and manifests.
  virtual std::string Describe() const = 0;
};

// OpenMP threads of this process, dynamic scheduling (episodes differ in
// length: early termination), one job at a time.
class ThreadExecutor : public Executor {
 public:
  // num_threads <= 0: OpenMP's default (OMP_NUM_THREADS or the core count).
  explicit ThreadExecutor(int num_threads = 0);
  std::vector<EpisodeOutcome> Run(const Problem& problem, const ObsNormalisation& norm,
                                  const std::vector<EpisodeJob>& jobs) override;
  bool IsRoot() const override { return true; }
  std::string Describe() const override;
  int num_threads() const { return num_threads_; }

 private:
  int num_threads_;
};

// Initialises MPI for the lifetime of the object (MPI_THREAD_FUNNELED: only
// the main thread calls MPI, OpenMP threads run episodes) and finalises it on
// destruction, unless MPI was already initialised by someone else. Create one,
// first thing in main(). Without MPI support compiled in, it is a no-op that
// reports rank 0 of 1.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool IsRoot() const { return rank_ == 0; }
  // True if this build has MPI support (HRLQ_HAVE_MPI).
  static bool Available();

 private:
  int rank_ = 0;
  int size_ = 1;
  bool finalize_ = false;
};

// The executor a program should use: an MpiExecutor over MPI_COMM_WORLD when
// MPI is compiled in, initialised and has more than one rank; otherwise a
// ThreadExecutor. num_threads is per process.
std::unique_ptr<Executor> MakeExecutor(int num_threads);

#if defined(HRLQ_HAVE_MPI)
// Ranks of a communicator, each with its own threads. The jobs are split in
// contiguous blocks by rank: rank r of p evaluates jobs [r*n/p, (r+1)*n/p)
// (integer division), which keeps an antithetic pair (jobs 2k, 2k+1) on one
// rank when n is a multiple of 2p. The outcomes (return, steps, progress,
// success, observation count/mean/m2) are then gathered to all ranks in job
// order (MPI_Allgatherv), so every rank sees exactly what one process would
// have computed and applies the same update. Requires an initialised MPI (see
// MpiSession); Run is collective: all ranks call it with the same batch.
class MpiExecutor : public Executor {
 public:
  explicit MpiExecutor(int num_threads = 0, MPI_Comm comm = MPI_COMM_WORLD);
  std::vector<EpisodeOutcome> Run(const Problem& problem, const ObsNormalisation& norm,
                                  const std::vector<EpisodeJob>& jobs) override;
  bool IsRoot() const override { return rank_ == 0; }
  std::string Describe() const override;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // The first job of `rank`'s block for a batch of `num_jobs` (rank = size: the end).
  static int64_t BlockBegin(int64_t num_jobs, int rank, int size);

 private:
  ThreadExecutor local_;
  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
};
#endif

}  // namespace hrlq
