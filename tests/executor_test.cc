#include "learn/executor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace hrlq {
namespace {

// Return = seed + params[0]; early jobs sleep longest, so with several threads
// they finish last: the outcome order must still be the job order.
class SleepyProblem : public Problem {
 public:
  // throw_at >= 0: episodes with seeds throw_at and throw_at + 2 throw.
  explicit SleepyProblem(int64_t throw_at = -1) : throw_at_(throw_at) {}
  int Dim() const override { return 1; }
  int ObsStatsDim() const override { return 1; }
  EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t seed,
                          bool collect) const override {
    calls_.fetch_add(1);
    if (throw_at_ >= 0 && (static_cast<int64_t>(seed) == throw_at_ || static_cast<int64_t>(seed) == throw_at_ + 2))
      throw std::runtime_error("episode " + std::to_string(seed) + " failed");
    std::this_thread::sleep_for(std::chrono::milliseconds(seed < 3 ? 3 * (3 - seed) : 0));
    EpisodeOutcome o;
    o.episode_return = static_cast<double>(seed) + params[0] + norm.mean[0];
    o.env_steps = static_cast<int64_t>(seed) + 1;
    o.success = seed % 2 == 0;
    if (collect) {
      o.obs_stats = RunningStats(1);
      o.obs_stats.Push(Eigen::VectorXd::Constant(1, static_cast<double>(seed)));
    }
    return o;
  }
  mutable std::atomic<int> calls_{0};

 private:
  int64_t throw_at_;
};

std::vector<EpisodeJob> Jobs(int n) {
  std::vector<EpisodeJob> jobs;
  for (int i = 0; i < n; ++i) jobs.push_back({Eigen::VectorXd::Constant(1, 0.5), static_cast<uint64_t>(i), i % 3 == 0});
  return jobs;
}

const ObsNormalisation kNorm{Eigen::VectorXd::Constant(1, 100.0), Eigen::VectorXd::Ones(1)};

TEST(ThreadExecutor, ReturnsOutcomesInJobOrder) {
  SleepyProblem p;
  ThreadExecutor exec(3);
  EXPECT_EQ(exec.num_threads(), 3);
  const auto out = exec.Run(p, kNorm, Jobs(9));
  ASSERT_EQ(out.size(), 9u);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(out[i].episode_return, i + 100.5) << i;
    EXPECT_EQ(out[i].env_steps, i + 1);
    EXPECT_EQ(out[i].success, i % 2 == 0);
    EXPECT_EQ(out[i].obs_stats.count(), i % 3 == 0 ? 1 : 0);
  }
  EXPECT_EQ(p.calls_.load(), 9);
}

TEST(ThreadExecutor, RethrowsTheFirstFailingJobAfterRunningTheRest) {
  SleepyProblem p(/*throw_at=*/4);  // jobs 4 and 6 throw
  ThreadExecutor exec(2);
  try {
    exec.Run(p, kNorm, Jobs(8));
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "episode 4 failed");
  }
  EXPECT_EQ(p.calls_.load(), 8);
}

TEST(ThreadExecutor, HandlesAnEmptyBatchAndDescribesItself) {
  SleepyProblem p;
  ThreadExecutor exec(1);
  EXPECT_TRUE(exec.Run(p, kNorm, {}).empty());
  EXPECT_EQ(exec.Describe(), "1 thread");
  EXPECT_EQ(ThreadExecutor(2).Describe(), "2 threads");
  EXPECT_TRUE(exec.IsRoot());
  EXPECT_GE(ThreadExecutor(0).num_threads(), 1);
}

TEST(MakeExecutor, UsesThreadsOutsideMpi) {
  // This test binary never initialises MPI.
  const auto exec = MakeExecutor(2);
  EXPECT_TRUE(exec->IsRoot());
  EXPECT_EQ(exec->Describe(), "2 threads");
}

}  // namespace
}  // namespace hrlq
