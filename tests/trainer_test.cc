#include "learn/trainer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "bit_equality.h"
#include "core/error.h"
#include "learn/ars_checkpoint.h"
#include "test_problems.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;

using hrlq::testing::SameBits;

class TrainerTest : public ::testing::Test {
 protected:
  TrainerTest() : problem_(LqrSystem::DoubleIntegrator(1, 0.1, 0.1, 50), /*with_bias=*/true) {
    options_.num_directions = 4;
    options_.top_directions = 2;
    options_.step_size = 0.1;
    options_.eval_episodes = 2;
    options_.seed = 5;
  }
  void SetUp() override {
    dir_ = fs::temp_directory_path() / (std::string("hrlq_trainer_test_") + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  LqrProblem problem_;
  ArsOptions options_;
  ThreadExecutor exec_{1};
  fs::path dir_;
};

TEST(TrainerOptions, DefaultsAreValidAndErrorsNameTheField) {
  std::string error;
  EXPECT_TRUE(TrainerOptions{}.IsValid(&error)) << error;
  TrainerOptions t;
  t.max_iterations = 0;
  EXPECT_FALSE(t.IsValid(&error));
  EXPECT_EQ(error, "max_iterations: no budget: set max_iterations or max_env_steps > 0");
  t.max_env_steps = -3;
  EXPECT_FALSE(t.IsValid(&error));
  EXPECT_EQ(error, "max_env_steps: must be >= 0, got -3");
  t = TrainerOptions{};
  t.checkpoint_every = 10;
  EXPECT_FALSE(t.IsValid(&error));
  EXPECT_EQ(error, "checkpoint_path: must be set when checkpoint_every > 0 or checkpoint_at_end");
  t.checkpoint_every = -1;
  EXPECT_FALSE(t.IsValid(&error));
  EXPECT_EQ(error, "checkpoint_every: must be >= 0, got -1");
}

TEST_F(TrainerTest, StopsAtTheIterationBudgetAndCallsBackEachIteration) {
  TrainerOptions t;
  t.max_iterations = 4;
  std::vector<int64_t> seen;
  const TrainingSummary s = TrainArs(options_, t, problem_, exec_, InitialArsState(problem_),
                                     [&](const IterationReport& r, const ArsState& state) {
                                       EXPECT_EQ(r.iteration, state.iteration);
                                       seen.push_back(r.iteration);
                                       return true;
                                     });
  EXPECT_EQ(s.termination, TrainingTermination::kIterationBudget);
  EXPECT_EQ(seen, (std::vector<int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(s.iterations.size(), 4u);
  EXPECT_EQ(s.state.iteration, 4);
  EXPECT_EQ(s.state.env_steps, 4 * 8 * 50);
  EXPECT_EQ(s.checkpoints_written, 0);
  EXPECT_NE(s.BriefReport().find("iteration budget"), std::string::npos) << s.BriefReport();
  EXPECT_NE(s.FullReport().find("\n4 1600 "), std::string::npos) << s.FullReport();
}

TEST_F(TrainerTest, StopsAtTheEnvStepBudget) {
  TrainerOptions t;
  t.max_iterations = 0;
  t.max_env_steps = 1000;  // 400 steps per iteration: 3 iterations reach 1200
  const TrainingSummary s = TrainArs(options_, t, problem_, exec_, InitialArsState(problem_));
  EXPECT_EQ(s.termination, TrainingTermination::kEnvStepBudget);
  EXPECT_EQ(s.state.iteration, 3);
  EXPECT_EQ(s.state.env_steps, 1200);
  EXPECT_EQ(s.state.eval_env_steps, 3 * 2 * 50);
}

TEST_F(TrainerTest, TheCallbackCanStopTraining) {
  TrainerOptions t;
  t.max_iterations = 10;
  t.checkpoint_at_end = true;
  t.checkpoint_path = dir_ / "c.json";
  const TrainingSummary s = TrainArs(options_, t, problem_, exec_, InitialArsState(problem_),
                                     [](const IterationReport& r, const ArsState&) { return r.iteration < 2; });
  EXPECT_EQ(s.termination, TrainingTermination::kStoppedByCallback);
  EXPECT_EQ(s.state.iteration, 2);
  EXPECT_EQ(s.checkpoints_written, 1);
  EXPECT_EQ(LoadArsCheckpoint(t.checkpoint_path).state.iteration, 2);
}

TEST_F(TrainerTest, ResumingFromACheckpointIsBitIdenticalToAnUninterruptedRun) {
  TrainerOptions whole;
  whole.max_iterations = 12;
  const TrainingSummary a = TrainArs(options_, whole, problem_, exec_, InitialArsState(problem_));

  TrainerOptions first = whole;
  first.max_iterations = 5;
  first.checkpoint_every = 5;
  first.checkpoint_path = dir_ / "run" / "checkpoint.json";
  const TrainingSummary b = TrainArs(options_, first, problem_, exec_, InitialArsState(problem_));
  EXPECT_EQ(b.checkpoints_written, 1);

  const ArsCheckpoint c = LoadArsCheckpoint(first.checkpoint_path);
  EXPECT_EQ(c.state.iteration, 5);
  const TrainingSummary resumed = TrainArs(c.options, whole, problem_, exec_, c.state);
  ASSERT_EQ(resumed.iterations.size(), 7u);
  for (size_t i = 0; i < 7; ++i) {
    const IterationReport& x = a.iterations[5 + i];
    const IterationReport& y = resumed.iterations[i];
    EXPECT_EQ(x.iteration, y.iteration);
    EXPECT_EQ(x.env_steps, y.env_steps);
    EXPECT_TRUE(SameBits(x.eval_return, y.eval_return)) << x.iteration;
    EXPECT_TRUE(SameBits(x.perturbed_return_mean, y.perturbed_return_mean)) << x.iteration;
    EXPECT_TRUE(SameBits(x.sigma_r, y.sigma_r)) << x.iteration;
    EXPECT_TRUE(SameBits(x.step_norm, y.step_norm)) << x.iteration;
  }
  EXPECT_TRUE(SameBits(resumed.state.params, a.state.params));
  EXPECT_TRUE(SameBits(resumed.state.obs_stats.mean(), a.state.obs_stats.mean()));
  EXPECT_TRUE(SameBits(resumed.state.obs_stats.m2(), a.state.obs_stats.m2()));
  EXPECT_EQ(resumed.state.obs_stats.count(), a.state.obs_stats.count());
  EXPECT_EQ(resumed.state.env_steps, a.state.env_steps);
  EXPECT_EQ(resumed.state.eval_env_steps, a.state.eval_env_steps);
  // And the run did learn something, so the comparison is not between two
  // frozen states.
  EXPECT_FALSE(SameBits(a.state.params, b.state.params));
}

TEST_F(TrainerTest, CheckpointsEveryKIterations) {
  TrainerOptions t;
  t.max_iterations = 7;
  t.checkpoint_every = 3;
  t.checkpoint_path = dir_ / "c.json";
  std::vector<int64_t> on_disk;
  const TrainingSummary s =
      TrainArs(options_, t, problem_, exec_, InitialArsState(problem_), [&](const IterationReport&, const ArsState&) {
        if (fs::exists(t.checkpoint_path)) on_disk.push_back(LoadArsCheckpoint(t.checkpoint_path).state.iteration);
        return true;
      });
  EXPECT_EQ(s.checkpoints_written, 2);  // after iterations 3 and 6
  // The callback runs before the checkpoint of its own iteration.
  EXPECT_EQ(on_disk, (std::vector<int64_t>{3, 3, 3, 6}));
}

TEST_F(TrainerTest, RejectsAStateOfAnotherProblem) {
  const LqrProblem other(LqrSystem::DoubleIntegrator(2));
  TrainerOptions t;
  try {
    TrainArs(options_, t, problem_, exec_, InitialArsState(other));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "initial ARS state: params: expected 3 entries (the problem's dimension), got 8");
  }
}

}  // namespace
}  // namespace hrlq
