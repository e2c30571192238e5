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
// Scheduling. Episodes differ in length (an episode ends when the robot
// leaves the path), and a batch is done when its last episode is, so the
// work is handed out dynamically and longest first: a job may carry a cost
// hint (TrainArs gives the length its slot had in the previous batch), and
// the jobs are started in decreasing hint order (ties, and unknown hints, in
// job order), so a batch ends on short episodes and no core waits long for
// the last one.
//  - ThreadExecutor: the threads take one job at a time in that order.
//  - MpiExecutor, kBalanced (what MakeExecutor picks): ranks on one machine
//    share one queue, a counter in a shared-memory MPI window that every
//    thread of every rank takes its next job from (work stealing between
//    processes, no messages). Ranks on several machines cannot share memory:
//    each job goes, in that order, to the rank with the least hinted cost so
//    far (the same computation on every rank, so no communication).
//  - MpiExecutor, kBlocks: contiguous blocks of jobs by rank.
// The outcomes of each rank's jobs are then gathered to every rank.
//
// Under mpirun, every rank builds the same batch (same parameters, same
// deterministic noise), evaluates its share and receives everyone's outcomes:
//
//   int main(int argc, char** argv) {
//     hrlq::MpiSession mpi(&argc, &argv);
//     auto exec = hrlq::MakeExecutor(num_threads);  // MPI if size > 1
//     ... train ...; if (exec->IsRoot()) write files and print;
//   }
//
// No header of the engine includes <mpi.h>: the MPI handles live in
// executor_mpi.cc.
#include <Eigen/Core>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "learn/problem.h"

namespace hrlq {

// One episode to run: Problem::Evaluate(params, norm, episode_seed,
// collect_obs_stats), or Problem::EvaluateJudged(params, norm, episode_seed)
// for an evaluation episode.
struct EpisodeJob {
  Eigen::VectorXd params;  // Problem::Dim()
  uint64_t episode_seed = 0;
  bool collect_obs_stats = false;  // ask for the visited observations (ARS V2)
  bool evaluation = false;         // an evaluation episode (the learning curve's): run as judged
  // Expected cost, in any unit shared by the batch (e.g. the env steps of the
  // same slot in the previous batch); 0: unknown. Only when and where the job
  // runs depends on it, never its outcome.
  double cost_hint = 0;
};

// The order in which a batch's jobs are started: decreasing cost_hint, ties
// in job order (so a batch without hints runs in job order).
std::vector<int64_t> LongestFirstOrder(const std::vector<EpisodeJob>& jobs);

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
  // The root's `value`, on every process: for decisions the root takes from
  // files (which runs are finished, which setting won). Collective under MPI
  // (every rank calls it), so it is also a barrier. One process: `value`.
  virtual int64_t ShareFromRoot(int64_t value) { return value; }
};

// OpenMP threads of this process, dynamic scheduling (one job at a time,
// longest first: see the top of this file).
class ThreadExecutor : public Executor {
 public:
  // num_threads <= 0: OpenMP's default (OMP_NUM_THREADS or the core count).
  explicit ThreadExecutor(int num_threads = 0);
  std::vector<EpisodeOutcome> Run(const Problem& problem, const ObsNormalisation& norm,
                                  const std::vector<EpisodeJob>& jobs) override;
  bool IsRoot() const override { return true; }
  std::string Describe() const override;
  int num_threads() const { return num_threads_; }

  // One job run by RunQueue: its index in the batch, its outcome or error.
  struct Done {
    int64_t job = 0;
    EpisodeOutcome outcome;
    std::exception_ptr error;
  };
  // The building block of Run, for executors whose queue is shared with
  // other processes: every thread calls take() for a position p and runs
  // jobs[order[p]], until take() returns a position >= order.size().
  // take() is called concurrently and must hand out each position once.
  // Returns the jobs run here, in the order they were taken; errors are
  // kept, not thrown.
  std::vector<Done> RunQueue(const Problem& problem, const ObsNormalisation& norm, const std::vector<EpisodeJob>& jobs,
                             const std::vector<int64_t>& order, const std::function<int64_t()>& take);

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

// The executor a program should use: an MpiExecutor (kBalanced) over
// MPI_COMM_WORLD when MPI is compiled in, initialised and has more than one
// rank; otherwise a ThreadExecutor. num_threads is per process.
std::unique_ptr<Executor> MakeExecutor(int num_threads);

#if defined(HRLQ_HAVE_MPI)
// How an MpiExecutor splits a batch between ranks (see the top of this file).
enum class MpiSchedule {
  // Rank r of p evaluates jobs [r*n/p, (r+1)*n/p) (integer division): fixed,
  // whatever the episodes' lengths.
  kBlocks,
  // Shared queue on one machine, hinted greedy split across machines.
  kBalanced,
};

// Ranks of MPI_COMM_WORLD, each with its own threads. Every rank evaluates
// its share of the batch (MpiSchedule); the outcomes (return, steps,
// progress, success, observation count/mean/m2) are then gathered to all
// ranks and put in job order (MPI_Allgatherv), so every rank sees exactly
// what one process would have computed and applies the same update.
// Requires an initialised MPI (see MpiSession); the constructor, Run and
// ShareFromRoot are collective: all ranks call them, Run with the same batch.
class MpiExecutor : public Executor {
 public:
  explicit MpiExecutor(int num_threads = 0, MpiSchedule schedule = MpiSchedule::kBlocks);
  ~MpiExecutor() override;
  MpiExecutor(const MpiExecutor&) = delete;
  MpiExecutor& operator=(const MpiExecutor&) = delete;
  std::vector<EpisodeOutcome> Run(const Problem& problem, const ObsNormalisation& norm,
                                  const std::vector<EpisodeJob>& jobs) override;
  bool IsRoot() const override { return rank_ == 0; }
  std::string Describe() const override;
  int64_t ShareFromRoot(int64_t value) override;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // kBalanced on ranks that share one machine (one queue for all).
  bool SharesOneQueue() const;
  // The first job of `rank`'s block for a batch of `num_jobs` (rank = size: the end).
  static int64_t BlockBegin(int64_t num_jobs, int rank, int size);
  // The static split of kBalanced across machines: the rank of each job.
  // Jobs in LongestFirstOrder, each to the rank with the least cost_hint
  // summed so far (ties to the lower rank); without any hint, the blocks.
  static std::vector<int> AssignRanks(const std::vector<EpisodeJob>& jobs, int size);

 private:
  struct Mpi;  // the communicator and the shared window (executor_mpi.cc)
  ThreadExecutor local_;
  MpiSchedule schedule_;
  std::unique_ptr<Mpi> mpi_;
  int rank_ = 0;
  int size_ = 1;
};
#endif

}  // namespace hrlq
