#include "learn/executor.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <numeric>

#include "core/error.h"

namespace hrlq {

std::vector<int64_t> LongestFirstOrder(const std::vector<EpisodeJob>& jobs) {
  // A job without a hint counts as the mean of the others (so a batch with a
  // few unknown jobs does not run them all last); none: job order.
  double known = 0;
  int64_t num_known = 0;
  for (const EpisodeJob& j : jobs)
    if (j.cost_hint > 0) {
      known += j.cost_hint;
      ++num_known;
    }
  const double unknown = num_known > 0 ? known / static_cast<double>(num_known) : 0.0;
  std::vector<double> cost(jobs.size());
  for (size_t i = 0; i < jobs.size(); ++i) cost[i] = jobs[i].cost_hint > 0 ? jobs[i].cost_hint : unknown;
  std::vector<int64_t> order(jobs.size());
  std::iota(order.begin(), order.end(), int64_t{0});
  std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return cost[a] > cost[b]; });
  return order;
}

ThreadExecutor::ThreadExecutor(int num_threads) : num_threads_(num_threads > 0 ? num_threads : omp_get_max_threads()) {}

std::vector<ThreadExecutor::Done> ThreadExecutor::RunQueue(const Problem& problem, const ObsNormalisation& norm,
                                                           const std::vector<EpisodeJob>& jobs,
                                                           const std::vector<int64_t>& order,
                                                           const std::function<int64_t()>& take) {
  const int64_t n = static_cast<int64_t>(order.size());
  // Each thread keeps what it ran; an exception must not leave the OpenMP
  // region, so it is kept with its job.
  std::vector<std::vector<Done>> per_thread(static_cast<size_t>(num_threads_));
#pragma omp parallel num_threads(num_threads_)
  {
    std::vector<Done>& mine = per_thread[static_cast<size_t>(omp_get_thread_num())];
    for (int64_t p = take(); p < n; p = take()) {
      Done d;
      d.job = order[p];
      try {
        const EpisodeJob& job = jobs[d.job];
        d.outcome = job.evaluation ? problem.EvaluateJudged(job.params, norm, job.episode_seed)
                                   : problem.Evaluate(job.params, norm, job.episode_seed, job.collect_obs_stats);
      } catch (...) {
        d.error = std::current_exception();
      }
      mine.push_back(std::move(d));
    }
  }
  std::vector<Done> done;
  for (auto& v : per_thread)
    for (Done& d : v) done.push_back(std::move(d));
  return done;
}

std::vector<EpisodeOutcome> ThreadExecutor::Run(const Problem& problem, const ObsNormalisation& norm,
                                                const std::vector<EpisodeJob>& jobs) {
  std::atomic<int64_t> next{0};
  std::vector<Done> done =
      RunQueue(problem, norm, jobs, LongestFirstOrder(jobs), [&next] { return next.fetch_add(1); });
  std::vector<EpisodeOutcome> out(jobs.size());
  // Rethrow the first failing job by index, so the error reported does not
  // depend on timing.
  std::vector<std::exception_ptr> errors(jobs.size());
  for (Done& d : done) {
    errors[d.job] = d.error;
    out[d.job] = std::move(d.outcome);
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
std::unique_ptr<Executor> MakeExecutor(int num_threads) { return std::make_unique<ThreadExecutor>(num_threads); }
#endif

}  // namespace hrlq
