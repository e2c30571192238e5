// ARS over MPI ranks: run with `mpirun -n 2`. Every test computes the
// single-process answer in-process and compares the MPI result to it bit for
// bit, on every rank.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "bit_equality.h"
#include "learn/ars.h"
#include "learn/executor.h"
#include "learn/trainer.h"
#include "test_problems.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;

int Rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int Size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

using hrlq::testing::SameBits;

// Whether every rank holds bitwise the same vector.
bool SameOnAllRanks(const Eigen::VectorXd& v) {
  std::vector<double> all(v.size() * Size());
  MPI_Allgather(v.data(), static_cast<int>(v.size()), MPI_DOUBLE, all.data(), static_cast<int>(v.size()), MPI_DOUBLE,
                MPI_COMM_WORLD);
  for (int r = 0; r < Size(); ++r)
    if (std::memcmp(all.data() + r * v.size(), v.data(), sizeof(double) * v.size()) != 0) return false;
  return true;
}

// Counts its evaluations in this process; the outcome depends on every job field.
class CountingProblem : public Problem {
 public:
  int Dim() const override { return 2; }
  int ObsStatsDim() const override { return 3; }
  EpisodeOutcome Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t seed,
                          bool collect) const override {
    calls.fetch_add(1);
    if (seed == throw_on) throw std::runtime_error("episode " + std::to_string(seed) + " failed");
    EpisodeOutcome o;
    o.episode_return = params[0] / 3.0 + params[1] * static_cast<double>(seed) + norm.mean[1];
    o.env_steps = static_cast<int64_t>(seed % 7) + 1;
    o.progress = 1.0 / (1.0 + static_cast<double>(seed));
    o.success = seed % 3 == 1;
    if (collect) {
      o.obs_stats = RunningStats(3);
      for (uint64_t k = 0; k <= seed % 4; ++k)
        o.obs_stats.Push(Eigen::Vector3d(0.1 * k, params[0] * k, 1.0 / (seed + 1.0)));
    }
    return o;
  }
  mutable std::atomic<int> calls{0};
  uint64_t throw_on = ~uint64_t{0};
};

std::vector<EpisodeJob> Jobs(int n) {
  std::vector<EpisodeJob> jobs;
  for (int i = 0; i < n; ++i)
    jobs.push_back({Eigen::Vector2d(1.0 + i, -0.5 * i), static_cast<uint64_t>(i), i % 2 == 0});
  return jobs;
}

TEST(MpiExecutor, AssignsContiguousBlocksByRank) {
  EXPECT_EQ(MpiExecutor::BlockBegin(10, 0, 2), 0);
  EXPECT_EQ(MpiExecutor::BlockBegin(10, 1, 2), 5);
  EXPECT_EQ(MpiExecutor::BlockBegin(10, 2, 2), 10);
  EXPECT_EQ(MpiExecutor::BlockBegin(7, 1, 3), 2);
  EXPECT_EQ(MpiExecutor::BlockBegin(7, 2, 3), 4);
  EXPECT_EQ(MpiExecutor::BlockBegin(1, 1, 2), 0);  // one job: rank 0 idles, rank 1 runs it
}

TEST(MpiExecutor, GathersEveryRanksOutcomesInJobOrder) {
  ASSERT_EQ(Size(), 2) << "run with mpirun -n 2";
  const ObsNormalisation norm{Eigen::Vector3d(0, 0.25, 0), Eigen::Vector3d::Ones()};
  MpiExecutor mpi(1);
  ThreadExecutor local(1);
  for (int n : {0, 1, 3, 8}) {
    CountingProblem p, reference;
    const auto jobs = Jobs(n);
    const auto got = mpi.Run(p, norm, jobs);
    const auto want = local.Run(reference, norm, jobs);
    ASSERT_EQ(got.size(), want.size());
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(SameBits(got[i].episode_return, want[i].episode_return)) << n << " " << i;
      EXPECT_EQ(got[i].env_steps, want[i].env_steps);
      EXPECT_TRUE(SameBits(got[i].progress, want[i].progress));
      EXPECT_EQ(got[i].success, want[i].success);
      EXPECT_EQ(got[i].obs_stats.dim(), want[i].obs_stats.dim());
      EXPECT_EQ(got[i].obs_stats.count(), want[i].obs_stats.count());
      if (want[i].obs_stats.dim()) {
        EXPECT_TRUE(SameBits(got[i].obs_stats.mean(), want[i].obs_stats.mean()));
        EXPECT_TRUE(SameBits(got[i].obs_stats.m2(), want[i].obs_stats.m2()));
      }
    }
    // This rank ran its block only.
    const int64_t share = MpiExecutor::BlockBegin(n, Rank() + 1, 2) - MpiExecutor::BlockBegin(n, Rank(), 2);
    EXPECT_EQ(p.calls.load(), share) << "batch of " << n;
  }
}

TEST(MpiExecutor, AFailureOnOneRankThrowsOnEveryRank) {
  CountingProblem p;
  p.throw_on = 6;  // in rank 1's block of 8
  MpiExecutor mpi(1);
  const ObsNormalisation norm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()};
  try {
    mpi.Run(p, norm, Jobs(8));
    ADD_FAILURE() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 Rank() == 1 ? "MPI rank 1: episode 6 failed" : "MPI rank 0: an episode failed on another rank");
  }
  // And the communicator is still usable afterwards.
  CountingProblem ok;
  EXPECT_EQ(mpi.Run(ok, norm, Jobs(4)).size(), 4u);
}

TEST(MpiExecutor, IsWhatMakeExecutorPicksUnderMpirun) {
  const auto exec = MakeExecutor(1);
  EXPECT_EQ(exec->Describe(), "2 MPI ranks x 1 thread");
  EXPECT_EQ(exec->IsRoot(), Rank() == 0);
}

TEST(MpiArs, TrainingOnTwoRanksIsBitIdenticalToOneProcess) {
  const LqrProblem p(LqrSystem::DoubleIntegrator(2, 0.1, 0.1, 50), /*with_bias=*/true);
  ArsOptions o;
  o.num_directions = 5;  // 10 jobs: 5 per rank, pairs split across ranks
  o.top_directions = 3;
  o.step_size = 0.1;
  o.eval_episodes = 3;  // uneven: 1 + 2
  o.pair_shares_episode_seed = false;
  o.seed = 2024;
  TrainerOptions t;
  t.max_iterations = 12;
  t.checkpoint_every = 4;
  t.checkpoint_at_end = true;
  t.checkpoint_path = fs::temp_directory_path() /
                      ("hrlq_ars_mpi_test_" + std::to_string(::getpid()) + "_rank" + std::to_string(Rank()) + ".json");

  ThreadExecutor one(1);
  TrainerOptions no_checkpoints = t;
  no_checkpoints.checkpoint_every = 0;
  no_checkpoints.checkpoint_at_end = false;
  const TrainingSummary single = TrainArs(o, no_checkpoints, p, one, InitialArsState(p));

  MpiExecutor mpi(2);  // and two threads per rank
  const TrainingSummary multi = TrainArs(o, t, p, mpi, InitialArsState(p));

  ASSERT_EQ(multi.iterations.size(), single.iterations.size());
  for (size_t i = 0; i < single.iterations.size(); ++i) {
    const IterationReport& a = single.iterations[i];
    const IterationReport& b = multi.iterations[i];
    EXPECT_EQ(a.env_steps, b.env_steps);
    EXPECT_EQ(a.eval_env_steps, b.eval_env_steps);
    EXPECT_TRUE(SameBits(a.eval_return, b.eval_return)) << i;
    EXPECT_TRUE(SameBits(a.perturbed_return_mean, b.perturbed_return_mean)) << i;
    EXPECT_TRUE(SameBits(a.perturbed_return_max, b.perturbed_return_max)) << i;
    EXPECT_TRUE(SameBits(a.sigma_r, b.sigma_r)) << i;
    EXPECT_TRUE(SameBits(a.step_norm, b.step_norm)) << i;
  }
  EXPECT_TRUE(SameBits(multi.state.params, single.state.params));
  EXPECT_TRUE(SameBits(multi.state.obs_stats.mean(), single.state.obs_stats.mean()));
  EXPECT_TRUE(SameBits(multi.state.obs_stats.m2(), single.state.obs_stats.m2()));
  EXPECT_EQ(multi.state.obs_stats.count(), single.state.obs_stats.count());
  EXPECT_TRUE(SameOnAllRanks(multi.state.params));
  // Only the root writes: 12 / 4 checkpoints plus one at the end.
  EXPECT_EQ(multi.checkpoints_written, Rank() == 0 ? 4 : 0);
  EXPECT_EQ(fs::exists(t.checkpoint_path), Rank() == 0);
  fs::remove(t.checkpoint_path);
}

// ---------------------------------------------------------------------------
// kBalanced: one shared queue on this machine, longest first
// ---------------------------------------------------------------------------

int SumOverRanks(int v) {
  int sum = 0;
  MPI_Allreduce(&v, &sum, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  return sum;
}

TEST(MpiExecutor, BalancedSplitWithoutHintsIsTheBlocksAndWithHintsGreedy) {
  std::vector<EpisodeJob> jobs = Jobs(6);
  EXPECT_EQ(MpiExecutor::AssignRanks(jobs, 2), (std::vector<int>{0, 0, 0, 1, 1, 1}));
  // Longest first, each to the least loaded rank: 9 -> 0; 5 -> 1; 4 -> 1;
  // 3 -> 0 (9 against 9: the lower rank); 2 -> 1 (12 against 9); 1 -> 1.
  const double hints[] = {3, 9, 1, 5, 4, 2};
  for (int i = 0; i < 6; ++i) jobs[i].cost_hint = hints[i];
  EXPECT_EQ(MpiExecutor::AssignRanks(jobs, 2), (std::vector<int>{0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(MpiExecutor::AssignRanks(jobs, 1), (std::vector<int>(6, 0)));
}

TEST(MpiExecutor, BalancedSharesOneQueueAndGathersInJobOrder) {
  ASSERT_EQ(Size(), 2) << "run with mpirun -n 2";
  const ObsNormalisation norm{Eigen::Vector3d(0, 0.25, 0), Eigen::Vector3d::Ones()};
  MpiExecutor mpi(2, MpiSchedule::kBalanced);
  EXPECT_TRUE(mpi.SharesOneQueue());  // ctest runs both ranks on this machine
  ThreadExecutor local(1);
  for (int n : {0, 1, 3, 8, 17}) {
    for (bool hinted : {false, true}) {
      CountingProblem p, reference;
      std::vector<EpisodeJob> jobs = Jobs(n);
      if (hinted)
        for (int i = 0; i < n; ++i) jobs[i].cost_hint = (i * 7) % 5;  // some unknown (0)
      const auto got = mpi.Run(p, norm, jobs);
      const auto want = local.Run(reference, norm, jobs);
      ASSERT_EQ(got.size(), want.size());
      for (int i = 0; i < n; ++i) {
        EXPECT_TRUE(SameBits(got[i].episode_return, want[i].episode_return)) << n << " " << i;
        EXPECT_EQ(got[i].env_steps, want[i].env_steps);
        EXPECT_TRUE(SameBits(got[i].progress, want[i].progress));
        EXPECT_EQ(got[i].success, want[i].success);
        EXPECT_EQ(got[i].obs_stats.count(), want[i].obs_stats.count());
        if (want[i].obs_stats.dim()) {
          EXPECT_TRUE(SameBits(got[i].obs_stats.mean(), want[i].obs_stats.mean()));
          EXPECT_TRUE(SameBits(got[i].obs_stats.m2(), want[i].obs_stats.m2()));
        }
      }
      // Every job ran exactly once, on some rank.
      EXPECT_EQ(SumOverRanks(p.calls.load()), n) << n;
    }
  }
}

TEST(MpiExecutor, BalancedFailureThrowsOnEveryRankAndTheQueueRecovers) {
  CountingProblem p;
  p.throw_on = 6;
  MpiExecutor mpi(1, MpiSchedule::kBalanced);
  const ObsNormalisation norm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()};
  std::string what;
  try {
    mpi.Run(p, norm, Jobs(8));
    ADD_FAILURE() << "expected an exception";
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  // The rank that ran job 6 names it; the other says another rank failed.
  const std::string prefix = "MPI rank " + std::to_string(Rank()) + ": ";
  const bool named = what == prefix + "episode 6 failed";
  EXPECT_TRUE(named || what == prefix + "an episode failed on another rank") << what;
  EXPECT_EQ(SumOverRanks(named ? 1 : 0), 1);
  CountingProblem ok;
  EXPECT_EQ(mpi.Run(ok, norm, Jobs(5)).size(), 5u);
  EXPECT_EQ(SumOverRanks(ok.calls.load()), 5);
}

TEST(MpiExecutor, SharesTheRootsValue) {
  MpiExecutor mpi(1);
  EXPECT_EQ(mpi.ShareFromRoot(Rank() == 0 ? 42 : 7), 42);
  MpiExecutor balanced(1, MpiSchedule::kBalanced);
  EXPECT_EQ(balanced.ShareFromRoot(Rank() == 0 ? -3 : 9), -3);
}

TEST(MpiArs, OverlappedBalancedTrainingOnTwoRanksIsBitIdenticalToOneThread) {
  // Uneven episodes, so the queue hands out different shares each batch.
  const UnevenLqrProblem p(LqrSystem::DoubleIntegrator(2, 0.1, 0.1, 60), /*with_bias=*/true, 1.6);
  ArsOptions o;
  o.num_directions = 6;
  o.top_directions = 3;
  o.step_size = 0.05;
  o.eval_episodes = 3;
  o.seed = 99;
  TrainerOptions t;
  t.max_iterations = 0;
  t.max_env_steps = 4000;
  ThreadExecutor one(1);
  std::vector<IterationReport> serial;
  ArsState s = InitialArsState(p);
  while (s.env_steps < t.max_env_steps) serial.push_back(RunArsIteration(o, p, one, &s));

  for (int threads : {1, 2}) {
    const auto exec = MakeExecutor(threads);  // kBalanced
    const TrainingSummary multi = TrainArs(o, t, p, *exec, InitialArsState(p));
    ASSERT_EQ(multi.iterations.size(), serial.size());
    for (size_t i = 0; i < serial.size(); ++i) {
      const IterationReport& a = serial[i];
      const IterationReport& b = multi.iterations[i];
      EXPECT_EQ(a.env_steps, b.env_steps);
      EXPECT_EQ(a.eval_env_steps, b.eval_env_steps);
      EXPECT_TRUE(SameBits(a.eval_return, b.eval_return)) << i;
      EXPECT_TRUE(SameBits(a.perturbed_return_mean, b.perturbed_return_mean)) << i;
      EXPECT_TRUE(SameBits(a.sigma_r, b.sigma_r)) << i;
      EXPECT_TRUE(SameBits(a.step_norm, b.step_norm)) << i;
    }
    EXPECT_TRUE(SameBits(multi.state.params, s.params));
    EXPECT_TRUE(SameBits(multi.state.obs_stats.mean(), s.obs_stats.mean()));
    EXPECT_TRUE(SameBits(multi.state.obs_stats.m2(), s.obs_stats.m2()));
    EXPECT_EQ(multi.state.eval_env_steps, s.eval_env_steps);
    EXPECT_TRUE(SameOnAllRanks(multi.state.params));
  }
}

// Non-root ranks report only failures, prefixed with their rank.
class RankFailurePrinter : public ::testing::EmptyTestEventListener {
 public:
  explicit RankFailurePrinter(int rank) : rank_(rank) {}
  void OnTestPartResult(const ::testing::TestPartResult& r) override {
    if (r.failed())
      std::fprintf(stderr, "[rank %d] %s:%d: failure\n%s\n", rank_, r.file_name() ? r.file_name() : "?",
                   r.line_number(), r.summary());
  }

 private:
  int rank_;
};

}  // namespace
}  // namespace hrlq

int main(int argc, char** argv) {
  hrlq::MpiSession mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (!mpi.IsRoot()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
    listeners.Append(new hrlq::RankFailurePrinter(mpi.rank()));
  }
  const int rc = RUN_ALL_TESTS();
  // A failure on any rank fails the run on every rank.
  int worst = 0;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (mpi.IsRoot() && worst != rc) std::fprintf(stderr, "a test failed on another rank\n");
  return worst;
}
