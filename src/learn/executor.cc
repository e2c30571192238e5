#include "learn/executor.h"

#include <fmt/format.h>
#include <omp.h>

#include <exception>

namespace hrlq {

ThreadExecutor::ThreadExecutor(int num_threads)
    : num_threads_(num_threads > 0 ? num_threads : omp_get_max_threads()) {}

std::vector<EpisodeOutcome> ThreadExecutor::Run(const Problem& problem,
                                                const ObsNormalisation& norm,
                                                const std::vector<EpisodeJob>& jobs) {
  const int64_t n = static_cast<int64_t>(jobs.size());
  std::vector<EpisodeOutcome> out(jobs.size());
  // An exception must not leave an OpenMP region; keep each job's and rethrow
  // the first by index, so the error reported does not depend on timing.
  std::vector<std::exception_ptr> errors(jobs.size());
#pragma omp parallel for num_threads(num_threads_) schedule(dynamic, 1)
  for (int64_t i = 0; i < n; ++i) {
    try {
      const EpisodeJob& job = jobs[i];
      out[i] = problem.Evaluate(job.params, norm, job.episode_seed, job.collect_obs_stats);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

std::string ThreadExecutor::Describe() const {
  return fmt::format("{} thread{}", num_threads_, num_threads_ == 1 ? "" : "s");
}

#if !defined(HRLQ_HAVE_MPI)
// Without MPI: one process. The MPI versions live in executor_mpi.cc.
MpiSession::MpiSession(int*, char***) {}
MpiSession::~MpiSession() = default;
bool MpiSession::Available() { return false; }
std::unique_ptr<Executor> MakeExecutor(int num_threads) {
  return std::make_unique<ThreadExecutor>(num_threads);
}
#endif

}  // namespace hrlq
