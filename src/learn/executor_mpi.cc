// MPI parts of executor.h; compiled only when MPI is found (HRLQ_HAVE_MPI).
#include <fmt/format.h>
#include <mpi.h>

#include <atomic>
#include <stdexcept>

#include "core/error.h"
#include "learn/executor.h"

namespace hrlq {

MpiSession::MpiSession(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    HRLQ_CHECK(provided >= MPI_THREAD_FUNNELED, "MPI lacks MPI_THREAD_FUNNELED support");
    finalize_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (finalize_ && !finalised) MPI_Finalize();
}

bool MpiSession::Available() { return true; }

std::unique_ptr<Executor> MakeExecutor(int num_threads) {
  int initialised = 0, finalised = 0, size = 1;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size > 1) return std::make_unique<MpiExecutor>(num_threads, MpiSchedule::kBalanced);
  return std::make_unique<ThreadExecutor>(num_threads);
}

// The queue shared by ranks on one machine is one int64 in rank 0's part of
// a shared-memory window; every thread of every rank takes positions from it
// with an atomic fetch-and-add on the memory itself (no MPI call, so the
// OpenMP threads may do it under MPI_THREAD_FUNNELED).
static_assert(std::atomic_ref<int64_t>::is_always_lock_free, "the shared queue needs lock-free 64-bit atomics");

struct MpiExecutor::Mpi {
  MPI_Comm comm = MPI_COMM_NULL;  // a duplicate of MPI_COMM_WORLD: our messages only
  MPI_Comm node = MPI_COMM_NULL;  // the ranks sharing this machine
  MPI_Win window = MPI_WIN_NULL;  // the shared queue (kBalanced on one machine)
  int64_t* queue = nullptr;
};

MpiExecutor::MpiExecutor(int num_threads, MpiSchedule schedule)
    : local_(num_threads), schedule_(schedule), mpi_(std::make_unique<Mpi>()) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  HRLQ_CHECK(initialised, "MpiExecutor needs MPI to be initialised (create an MpiSession first)");
  MPI_Comm_dup(MPI_COMM_WORLD, &mpi_->comm);
  MPI_Comm_rank(mpi_->comm, &rank_);
  MPI_Comm_size(mpi_->comm, &size_);
  if (schedule_ != MpiSchedule::kBalanced) return;
  MPI_Comm_split_type(mpi_->comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &mpi_->node);
  int node_size = 0;
  MPI_Comm_size(mpi_->node, &node_size);
  // Every rank takes the same branch: node_size == size_ holds on all or none.
  int all_on_one = node_size == size_ ? 1 : 0, agreed = 0;
  MPI_Allreduce(&all_on_one, &agreed, 1, MPI_INT, MPI_MIN, mpi_->comm);
  if (!agreed) return;
  void* base = nullptr;
  MPI_Win_allocate_shared(rank_ == 0 ? static_cast<MPI_Aint>(sizeof(int64_t)) : 0, sizeof(int64_t), MPI_INFO_NULL,
                          mpi_->node, &base, &mpi_->window);
  MPI_Aint bytes = 0;
  int unit = 0;
  void* root_part = nullptr;
  MPI_Win_shared_query(mpi_->window, 0, &bytes, &unit, &root_part);
  HRLQ_CHECK(bytes >= static_cast<MPI_Aint>(sizeof(int64_t)) && root_part != nullptr,
             "MPI shared window without the queue");
  mpi_->queue = static_cast<int64_t*>(root_part);
  HRLQ_CHECK(reinterpret_cast<uintptr_t>(mpi_->queue) % alignof(int64_t) == 0, "MPI shared window misaligned");
  MPI_Win_lock_all(MPI_MODE_NOCHECK, mpi_->window);
  if (rank_ == 0) std::atomic_ref<int64_t>(*mpi_->queue).store(0);
  MPI_Win_sync(mpi_->window);
  MPI_Barrier(mpi_->comm);
}

MpiExecutor::~MpiExecutor() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (finalised) return;  // too late to free; MPI has released everything
  if (mpi_->window != MPI_WIN_NULL) {
    MPI_Win_unlock_all(mpi_->window);
    MPI_Win_free(&mpi_->window);
  }
  if (mpi_->node != MPI_COMM_NULL) MPI_Comm_free(&mpi_->node);
  if (mpi_->comm != MPI_COMM_NULL) MPI_Comm_free(&mpi_->comm);
}

bool MpiExecutor::SharesOneQueue() const { return mpi_->queue != nullptr; }

std::string MpiExecutor::Describe() const {
  return fmt::format("{} MPI rank{} x {}", size_, size_ == 1 ? "" : "s", local_.Describe());
}

int64_t MpiExecutor::ShareFromRoot(int64_t value) {
  MPI_Bcast(&value, 1, MPI_INT64_T, 0, mpi_->comm);
  return value;
}

int64_t MpiExecutor::BlockBegin(int64_t num_jobs, int rank, int size) { return num_jobs * rank / size; }

std::vector<int> MpiExecutor::AssignRanks(const std::vector<EpisodeJob>& jobs, int size) {
  HRLQ_CHECK(size >= 1, "AssignRanks: size must be >= 1");
  const int64_t n = static_cast<int64_t>(jobs.size());
  std::vector<int> rank_of(jobs.size());
  bool hinted = false;
  double known = 0;
  int64_t num_known = 0;
  for (const EpisodeJob& j : jobs)
    if (j.cost_hint > 0) {
      hinted = true;
      known += j.cost_hint;
      ++num_known;
    }
  if (!hinted) {
    for (int r = 0; r < size; ++r)
      for (int64_t i = BlockBegin(n, r, size); i < BlockBegin(n, r + 1, size); ++i) rank_of[i] = r;
    return rank_of;
  }
  const double unknown = known / static_cast<double>(num_known);
  std::vector<double> load(static_cast<size_t>(size), 0.0);
  for (int64_t i : LongestFirstOrder(jobs)) {
    const int r = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    rank_of[i] = r;
    load[r] += jobs[i].cost_hint > 0 ? jobs[i].cost_hint : unknown;
  }
  return rank_of;
}

namespace {
// An outcome travels as doubles: job index, return, steps, progress, success,
// obs stats dimension (0 if not collected), obs count, mean (d), m2 (d).
// Indices and counts are integers below 2^53, so the conversion is exact.
int64_t RecordSize(int obs_dim) { return 7 + 2 * static_cast<int64_t>(obs_dim); }

void Pack(int64_t job, const EpisodeOutcome& o, int obs_dim, double* slot) {
  const int d = o.obs_stats.dim();
  HRLQ_CHECK(d == 0 || d == obs_dim, "episode returned observation statistics of wrong size");
  HRLQ_CHECK(o.env_steps >= 0 && o.env_steps < (int64_t{1} << 53), "env_steps out of range");
  slot[0] = static_cast<double>(job);
  slot[1] = o.episode_return;
  slot[2] = static_cast<double>(o.env_steps);
  slot[3] = o.progress;
  slot[4] = o.success ? 1.0 : 0.0;
  slot[5] = static_cast<double>(d);
  slot[6] = static_cast<double>(o.obs_stats.count());
  for (int j = 0; j < obs_dim; ++j) {
    slot[7 + j] = d ? o.obs_stats.mean()[j] : 0.0;
    slot[7 + obs_dim + j] = d ? o.obs_stats.m2()[j] : 0.0;
  }
}

EpisodeOutcome Unpack(const double* slot, int obs_dim) {
  EpisodeOutcome o;
  o.episode_return = slot[1];
  o.env_steps = static_cast<int64_t>(slot[2]);
  o.progress = slot[3];
  o.success = slot[4] != 0.0;
  if (slot[5] != 0.0) {
    o.obs_stats.Set(static_cast<int64_t>(slot[6]), Eigen::Map<const Eigen::VectorXd>(slot + 7, obs_dim),
                    Eigen::Map<const Eigen::VectorXd>(slot + 7 + obs_dim, obs_dim));
  }
  return o;
}
}  // namespace

std::vector<EpisodeOutcome> MpiExecutor::Run(const Problem& problem, const ObsNormalisation& norm,
                                             const std::vector<EpisodeJob>& jobs) {
  const int64_t n = static_cast<int64_t>(jobs.size());
  const int obs_dim = problem.ObsStatsDim();
  const int64_t record = RecordSize(obs_dim);
  const MPI_Comm comm = mpi_->comm;

  // Which jobs this rank runs, in the order it starts them.
  std::vector<ThreadExecutor::Done> done;
  if (SharesOneQueue()) {
    // One queue for all: the counter restarts at 0 for this batch. Rank 0
    // may reset it because every rank has finished taking from the previous
    // batch (they all reached its gather), and nobody takes before the
    // barrier.
    std::atomic_ref<int64_t> queue(*mpi_->queue);
    if (rank_ == 0) queue.store(0);
    MPI_Win_sync(mpi_->window);
    MPI_Barrier(comm);
    done = local_.RunQueue(problem, norm, jobs, LongestFirstOrder(jobs), [&queue] { return queue.fetch_add(1); });
  } else {
    std::vector<int> rank_of;
    if (schedule_ == MpiSchedule::kBalanced) {
      rank_of = AssignRanks(jobs, size_);
    } else {
      rank_of.resize(jobs.size());
      for (int r = 0; r < size_; ++r)
        for (int64_t i = BlockBegin(n, r, size_); i < BlockBegin(n, r + 1, size_); ++i) rank_of[i] = r;
    }
    std::vector<int64_t> mine;
    for (int64_t i : LongestFirstOrder(jobs))
      if (rank_of[i] == rank_) mine.push_back(i);
    std::atomic<int64_t> next{0};
    done = local_.RunQueue(problem, norm, jobs, mine, [&next] { return next.fetch_add(1); });
  }

  // Agree on failure before the gather, so that an error leaves no rank
  // waiting; this rank reports its first failing job by index.
  std::exception_ptr first;
  int64_t first_job = n;
  for (const auto& d : done)
    if (d.error && d.job < first_job) {
      first = d.error;
      first_job = d.job;
    }
  std::string error;
  if (first) {
    try {
      std::rethrow_exception(first);
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
    }
    if (error.empty()) error = "unknown error";
  }
  int failed = error.empty() ? 0 : 1, any_failed = 0;
  MPI_Allreduce(&failed, &any_failed, 1, MPI_INT, MPI_MAX, comm);
  if (any_failed) {
    if (failed) throw std::runtime_error(fmt::format("MPI rank {}: {}", rank_, error));
    throw std::runtime_error(fmt::format("MPI rank {}: an episode failed on another rank", rank_));
  }

  // Everyone's (job, outcome) records, then placed by job index.
  std::vector<double> mine(done.size() * static_cast<size_t>(record));
  for (size_t i = 0; i < done.size(); ++i) Pack(done[i].job, done[i].outcome, obs_dim, mine.data() + i * record);
  HRLQ_CHECK(static_cast<int64_t>(mine.size()) <= INT32_MAX && n * record <= INT32_MAX,
             "batch too large for one MPI_Allgatherv");
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(size_), displs(size_);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int64_t total = 0;
  for (int r = 0; r < size_; ++r) {
    displs[r] = static_cast<int>(total);
    total += counts[r];
  }
  HRLQ_CHECK(total == n * record, "MPI executor: the ranks did not run every job once");
  std::vector<double> all(static_cast<size_t>(total));
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm);
  std::vector<EpisodeOutcome> out(jobs.size());
  std::vector<char> seen(jobs.size(), 0);
  for (int64_t i = 0; i < n; ++i) {
    const double* slot = all.data() + i * record;
    const auto job = static_cast<int64_t>(slot[0]);
    HRLQ_CHECK(job >= 0 && job < n && !seen[job], "MPI executor: a job was run twice or not at all");
    seen[job] = 1;
    out[job] = Unpack(slot, obs_dim);
  }
  return out;
}

}  // namespace hrlq
