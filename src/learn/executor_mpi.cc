// MPI parts of executor.h; compiled only when MPI is found (HRLQ_HAVE_MPI).
#include <fmt/format.h>
#include <mpi.h>

#include <cstring>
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
  if (size > 1) return std::make_unique<MpiExecutor>(num_threads);
  return std::make_unique<ThreadExecutor>(num_threads);
}

MpiExecutor::MpiExecutor(int num_threads, MPI_Comm comm) : local_(num_threads), comm_(comm) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  HRLQ_CHECK(initialised, "MpiExecutor needs MPI to be initialised (create an MpiSession first)");
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

std::string MpiExecutor::Describe() const {
  return fmt::format("{} MPI rank{} x {}", size_, size_ == 1 ? "" : "s", local_.Describe());
}

int64_t MpiExecutor::BlockBegin(int64_t num_jobs, int rank, int size) {
  return num_jobs * rank / size;
}

namespace {
// An outcome travels as doubles: return, steps, progress, success, obs stats
// dimension (0 if not collected), obs count, mean (d), m2 (d). Counts are
// integers below 2^53, so the conversion is exact.
int64_t SlotSize(int obs_dim) { return 6 + 2 * static_cast<int64_t>(obs_dim); }

void Pack(const EpisodeOutcome& o, int obs_dim, double* slot) {
  const int d = o.obs_stats.dim();
  HRLQ_CHECK(d == 0 || d == obs_dim, "episode returned observation statistics of wrong size");
  HRLQ_CHECK(o.env_steps >= 0 && o.env_steps < (int64_t{1} << 53), "env_steps out of range");
  slot[0] = o.episode_return;
  slot[1] = static_cast<double>(o.env_steps);
  slot[2] = o.progress;
  slot[3] = o.success ? 1.0 : 0.0;
  slot[4] = static_cast<double>(d);
  slot[5] = static_cast<double>(o.obs_stats.count());
  for (int j = 0; j < obs_dim; ++j) {
    slot[6 + j] = d ? o.obs_stats.mean()[j] : 0.0;
    slot[6 + obs_dim + j] = d ? o.obs_stats.m2()[j] : 0.0;
  }
}

EpisodeOutcome Unpack(const double* slot, int obs_dim) {
  EpisodeOutcome o;
  o.episode_return = slot[0];
  o.env_steps = static_cast<int64_t>(slot[1]);
  o.progress = slot[2];
  o.success = slot[3] != 0.0;
  if (slot[4] != 0.0) {
    o.obs_stats.Set(static_cast<int64_t>(slot[5]),
                    Eigen::Map<const Eigen::VectorXd>(slot + 6, obs_dim),
                    Eigen::Map<const Eigen::VectorXd>(slot + 6 + obs_dim, obs_dim));
  }
  return o;
}
}  // namespace

std::vector<EpisodeOutcome> MpiExecutor::Run(const Problem& problem, const ObsNormalisation& norm,
                                             const std::vector<EpisodeJob>& jobs) {
  const int64_t n = static_cast<int64_t>(jobs.size());
  const int obs_dim = problem.ObsStatsDim();
  const int64_t slot = SlotSize(obs_dim);
  const int64_t begin = BlockBegin(n, rank_, size_), end = BlockBegin(n, rank_ + 1, size_);

  // Evaluate this rank's block. An error must not leave the other ranks
  // waiting in the gather: agree on failure first, then everyone throws.
  std::vector<double> mine(static_cast<size_t>((end - begin) * slot));
  std::string error;
  try {
    const std::vector<EpisodeJob> block(jobs.begin() + begin, jobs.begin() + end);
    const std::vector<EpisodeOutcome> local = local_.Run(problem, norm, block);
    for (int64_t i = 0; i < end - begin; ++i) Pack(local[i], obs_dim, mine.data() + i * slot);
  } catch (const std::exception& e) {
    error = e.what();
    if (error.empty()) error = "unknown error";
  }
  int failed = error.empty() ? 0 : 1, any_failed = 0;
  MPI_Allreduce(&failed, &any_failed, 1, MPI_INT, MPI_MAX, comm_);
  if (any_failed) {
    if (failed) throw std::runtime_error(fmt::format("MPI rank {}: {}", rank_, error));
    throw std::runtime_error(fmt::format("MPI rank {}: an episode failed on another rank", rank_));
  }

  std::vector<int> counts(size_), displs(size_);
  for (int r = 0; r < size_; ++r) {
    const int64_t b = BlockBegin(n, r, size_) * slot, e = BlockBegin(n, r + 1, size_) * slot;
    HRLQ_CHECK(e <= INT32_MAX, "batch too large for one MPI_Allgatherv");
    counts[r] = static_cast<int>(e - b);
    displs[r] = static_cast<int>(b);
  }
  std::vector<double> all(static_cast<size_t>(n * slot));
  MPI_Allgatherv(mine.data(), counts[rank_], MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, comm_);
  std::vector<EpisodeOutcome> out;
  out.reserve(jobs.size());
  for (int64_t i = 0; i < n; ++i) out.push_back(Unpack(all.data() + i * slot, obs_dim));
  return out;
}

}  // namespace hrlq
