// TrainArs runs the evaluation of iteration i in one executor batch with the
// perturbed episodes of iteration i + 1. These tests hold it to the serial
// semantics (RunArsIteration, one iteration after the other, as the trainer
// did before): the same reports, callbacks, states, checkpoints, budget
// stops, divergence iterations and errors, bit for bit, on 1 to 3 threads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "bit_equality.h"
#include "core/error.h"
#include "learn/ars_checkpoint.h"
#include "learn/trainer.h"
#include "temp_dir_test.h"
#include "test_problems.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;

using hrlq::testing::ExpectSameReport;
using hrlq::testing::SameBits;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What a callback saw: the report (without the wall clock) and the state.
struct Seen {
  IterationReport report;
  ArsState state;
  std::string checkpoint_on_disk;  // the checkpoint file when the callback ran
};

void ExpectSameState(const ArsState& a, const ArsState& b) {
  EXPECT_EQ(a.iteration, b.iteration);
  EXPECT_TRUE(SameBits(a.params, b.params)) << a.iteration;
  EXPECT_EQ(a.obs_stats.count(), b.obs_stats.count());
  if (a.obs_stats.dim() > 0 && a.obs_stats.count() > 0) {
    EXPECT_TRUE(SameBits(a.obs_stats.mean(), b.obs_stats.mean())) << a.iteration;
    EXPECT_TRUE(SameBits(a.obs_stats.m2(), b.obs_stats.m2())) << a.iteration;
  }
  EXPECT_EQ(a.env_steps, b.env_steps);
  EXPECT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.eval_env_steps, b.eval_env_steps);
  EXPECT_EQ(a.eval_episodes, b.eval_episodes);
}

// The trainer's loop as it was before the overlap: one RunArsIteration
// (perturbed batch, update, evaluation batch) after the other.
TrainingSummary SerialTrainArs(const ArsOptions& options, const TrainerOptions& trainer, const Problem& problem,
                               Executor& executor, ArsState state, const IterationCallback& on_iteration) {
  TrainingSummary summary;
  auto checkpoint = [&] {
    SaveArsCheckpoint(trainer.checkpoint_path, {options, state});
    ++summary.checkpoints_written;
  };
  for (;;) {
    if (trainer.max_iterations > 0 && state.iteration >= trainer.max_iterations) {
      summary.termination = TrainingTermination::kIterationBudget;
      break;
    }
    if (trainer.max_env_steps > 0 && state.env_steps >= trainer.max_env_steps) {
      summary.termination = TrainingTermination::kEnvStepBudget;
      break;
    }
    summary.iterations.push_back(RunArsIteration(options, problem, executor, &state));
    const bool go_on = on_iteration(summary.iterations.back(), state);
    if (trainer.checkpoint_every > 0 && state.iteration % trainer.checkpoint_every == 0) checkpoint();
    if (!go_on) {
      summary.termination = TrainingTermination::kStoppedByCallback;
      break;
    }
  }
  if (trainer.checkpoint_at_end) checkpoint();
  summary.state = std::move(state);
  return summary;
}

// Counts the batches an executor is given, and what they hold.
class RecordingExecutor : public Executor {
 public:
  explicit RecordingExecutor(int threads) : inner_(threads) {}
  std::vector<EpisodeOutcome> Run(const Problem& problem, const ObsNormalisation& norm,
                                  const std::vector<EpisodeJob>& jobs) override {
    batches.push_back(jobs);
    std::vector<EpisodeOutcome> out = inner_.Run(problem, norm, jobs);
    outcomes.push_back(out);
    return out;
  }
  bool IsRoot() const override { return true; }
  std::string Describe() const override { return "recording " + inner_.Describe(); }
  std::vector<std::vector<EpisodeJob>> batches;
  std::vector<std::vector<EpisodeOutcome>> outcomes;

 private:
  ThreadExecutor inner_;
};

class TrainerOverlap : public testing::TempDirTest {
 protected:
  TrainerOverlap() : problem_(LqrSystem::DoubleIntegrator(2, 0.1, 0.1, 60), /*with_bias=*/true, /*bound=*/1.6) {
    options_.num_directions = 5;
    options_.top_directions = 3;
    options_.step_size = 0.05;
    options_.eval_episodes = 2;
    options_.pair_shares_episode_seed = false;
    options_.seed = 31;
  }

  // Trains with `train` (TrainArs or SerialTrainArs) into its own folder;
  // returns what the callbacks saw, and the summary.
  template <typename Train>
  std::vector<Seen> Record(Train train, const std::string& name, Executor& exec, TrainerOptions t,
                           TrainingSummary* summary, int64_t stop_after = -1) {
    t.checkpoint_path = dir_ / name / "checkpoint.json";
    fs::create_directories(t.checkpoint_path.parent_path());
    std::vector<Seen> seen;
    *summary =
        train(options_, t, problem_, exec, InitialArsState(problem_), [&](const IterationReport& r, const ArsState& s) {
          seen.push_back({r, s, Read(t.checkpoint_path)});
          return r.iteration != stop_after;
        });
    return seen;
  }

  // The overlapped trainer on 1, 2 and 3 threads against the serial one.
  void ExpectSameAsSerial(const TrainerOptions& t, int64_t stop_after = -1) {
    ThreadExecutor serial_exec(1);
    TrainingSummary serial;
    const std::vector<Seen> want = Record(SerialTrainArs, "serial", serial_exec, t, &serial, stop_after);
    ASSERT_GE(want.size(), 2u);
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(::testing::Message() << threads << " threads");
      ThreadExecutor exec(threads);
      TrainingSummary s;
      const std::vector<Seen> got = Record(TrainArs, "overlap" + std::to_string(threads), exec, t, &s, stop_after);
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) {
        ExpectSameReport(got[i].report, want[i].report);
        ExpectSameState(got[i].state, want[i].state);
        EXPECT_EQ(got[i].checkpoint_on_disk, want[i].checkpoint_on_disk) << i;
      }
      EXPECT_EQ(s.termination, serial.termination);
      EXPECT_EQ(s.checkpoints_written, serial.checkpoints_written);
      ExpectSameState(s.state, serial.state);
      EXPECT_EQ(Read(dir_ / ("overlap" + std::to_string(threads)) / "checkpoint.json"),
                Read(dir_ / "serial" / "checkpoint.json"));
    }
  }

  UnevenLqrProblem problem_;
  ArsOptions options_;
};

TEST_F(TrainerOverlap, TheProblemHasUnevenEpisodes) {
  // Else the scheduling under test would have nothing to balance.
  ArsState s = InitialArsState(problem_);
  RecordingExecutor rec(1);
  RunArsIteration(options_, problem_, rec, &s);
  int64_t lo = 1 << 30, hi = 0;
  for (const EpisodeOutcome& o : rec.outcomes[0]) {
    lo = std::min(lo, o.env_steps);
    hi = std::max(hi, o.env_steps);
  }
  EXPECT_LT(2 * lo, hi) << lo << " " << hi;
}

TEST_F(TrainerOverlap, IterationBudgetGivesTheSerialRun) {
  TrainerOptions t;
  t.max_iterations = 9;
  t.checkpoint_every = 2;
  t.checkpoint_at_end = true;
  ExpectSameAsSerial(t);
}

TEST_F(TrainerOverlap, EnvStepBudgetStopsInTheSameIterationAfterItsEvaluation) {
  TrainerOptions t;
  t.max_iterations = 0;
  t.max_env_steps = 2500;
  t.checkpoint_every = 3;
  t.checkpoint_at_end = true;
  ExpectSameAsSerial(t);
  t.checkpoint_every = 0;
  t.checkpoint_at_end = false;
  ThreadExecutor exec(2);
  const TrainingSummary s = TrainArs(options_, t, problem_, exec, InitialArsState(problem_));
  EXPECT_EQ(s.termination, TrainingTermination::kEnvStepBudget);
  ASSERT_FALSE(s.iterations.empty());
  // The last iteration was evaluated, and its steps counted.
  EXPECT_TRUE(std::isfinite(s.iterations.back().eval_return));
  EXPECT_EQ(s.state.eval_episodes, 2 * s.state.iteration);
  EXPECT_EQ(s.iterations.back().eval_env_steps, s.state.eval_env_steps);
  EXPECT_GE(s.state.env_steps, t.max_env_steps);
  EXPECT_LT(s.iterations[s.iterations.size() - 2].env_steps, t.max_env_steps);
}

TEST_F(TrainerOverlap, V1AndNoEvaluationGiveTheSerialRun) {
  options_.version = ArsVersion::kV1;
  options_.pair_shares_episode_seed = true;
  TrainerOptions t;
  t.max_iterations = 6;
  t.checkpoint_every = 1;
  ExpectSameAsSerial(t);
  options_.eval_episodes = 0;
  ExpectSameAsSerial(t);
  options_.eval_episodes = 3;
  options_.use_top_directions = false;
  ExpectSameAsSerial(t);
}

TEST_F(TrainerOverlap, ACallbackStopGivesTheSerialRun) {
  // The next iteration's episodes have run when the callback says stop:
  // they must leave no trace.
  TrainerOptions t;
  t.max_iterations = 10;
  t.checkpoint_every = 2;
  t.checkpoint_at_end = true;
  ExpectSameAsSerial(t, /*stop_after=*/3);
}

TEST_F(TrainerOverlap, OneBatchPerIterationWithTheEvaluationFirstAndLengthHints) {
  TrainerOptions t;
  t.max_iterations = 4;
  RecordingExecutor rec(2);
  TrainArs(options_, t, problem_, rec, InitialArsState(problem_));
  // Iteration 1's perturbed; then evaluation i with perturbed i + 1; the
  // last evaluation alone.
  ASSERT_EQ(rec.batches.size(), 5u);
  EXPECT_EQ(rec.batches[0].size(), 10u);
  for (int b = 1; b < 4; ++b) EXPECT_EQ(rec.batches[b].size(), 12u) << b;
  EXPECT_EQ(rec.batches[4].size(), 2u);
  for (int b = 1; b < 5; ++b) {
    // The evaluation of iteration b (seeds of iteration index b - 1) first.
    EXPECT_EQ(rec.batches[b][0].episode_seed, ArsEvalEpisodeSeed(options_, b - 1, 0)) << b;
    EXPECT_EQ(rec.batches[b][1].episode_seed, ArsEvalEpisodeSeed(options_, b - 1, 1)) << b;
    EXPECT_FALSE(rec.batches[b][0].collect_obs_stats);
    if (b < 4) {
      EXPECT_EQ(rec.batches[b][2].episode_seed, ArsPairEpisodeSeed(options_, b, 0, +1));
    }
  }
  // Hints: no history for the first batch; then each slot's last length.
  for (const EpisodeJob& j : rec.batches[0]) EXPECT_EQ(j.cost_hint, 0.0);
  for (size_t j = 0; j < 2; ++j) EXPECT_EQ(rec.batches[1][j].cost_hint, 0.0);  // no evaluation yet
  for (size_t j = 2; j < 12; ++j)
    EXPECT_EQ(rec.batches[1][j].cost_hint, static_cast<double>(rec.outcomes[0][j - 2].env_steps));
  for (size_t j = 0; j < 12; ++j)
    EXPECT_EQ(rec.batches[2][j].cost_hint, static_cast<double>(rec.outcomes[1][j].env_steps)) << j;
}

// ---------------------------------------------------------------------------
// Divergence and failing episodes surface where the serial trainer has them
// ---------------------------------------------------------------------------

// Trains (overlapped or serial) until something throws; returns the
// iterations the callback saw and the exception's text and, for
// ArsDiverged, its iteration and field.
struct Failure {
  std::vector<int64_t> reported;
  std::string what;
  int64_t diverged_at = -1;
  std::string field;
  std::string checkpoint;
};

template <typename Train>
Failure TrainUntilFailure(Train train, const ArsOptions& o, const Problem& p, Executor& exec,
                          const fs::path& checkpoint) {
  TrainerOptions t;
  t.max_iterations = 8;
  t.checkpoint_every = 1;
  t.checkpoint_path = checkpoint;
  Failure f;
  try {
    train(o, t, p, exec, InitialArsState(p), [&](const IterationReport& r, const ArsState&) {
      f.reported.push_back(r.iteration);
      return true;
    });
  } catch (const ArsDiverged& d) {
    f.what = d.what();
    f.diverged_at = d.iteration;
    f.field = d.likely_field;
  } catch (const std::exception& e) {
    f.what = e.what();
  }
  f.checkpoint = Read(checkpoint);
  return f;
}

TEST_F(TrainerOverlap, FailuresSurfaceInTheSameIterationAsSerially) {
  struct Case {
    const char* what;
    bool nan;   // NaN return (divergence) or a thrown error
    bool eval;  // in the evaluation of iteration 3, or its perturbed episodes
  };
  for (const Case& c : {Case{"nan eval", true, true}, Case{"nan perturbed", true, false},
                        Case{"throw eval", false, true}, Case{"throw perturbed", false, false}}) {
    SCOPED_TRACE(c.what);
    // Iteration 3 is index 2.
    const uint64_t seed = c.eval ? ArsEvalEpisodeSeed(options_, 2, 1) : ArsPairEpisodeSeed(options_, 2, 3, -1);
    UnevenLqrProblem p = problem_;
    (c.nan ? p.nan_seed : p.throw_seed) = seed;
    ThreadExecutor one(1);
    const Failure want = TrainUntilFailure(SerialTrainArs, options_, p, one, dir_ / "serial.json");
    EXPECT_EQ(want.reported, (std::vector<int64_t>{1, 2}));
    if (c.nan) {
      EXPECT_EQ(want.diverged_at, 3);
    }
    EXPECT_FALSE(want.what.empty());
    for (int threads : {1, 2}) {
      ThreadExecutor exec(threads);
      const fs::path cp = dir_ / ("overlap" + std::to_string(threads) + ".json");
      const Failure got = TrainUntilFailure(TrainArs, options_, p, exec, cp);
      EXPECT_EQ(got.reported, want.reported) << threads;
      EXPECT_EQ(got.what, want.what) << threads;
      EXPECT_EQ(got.diverged_at, want.diverged_at) << threads;
      EXPECT_EQ(got.field, want.field) << threads;
      EXPECT_EQ(got.checkpoint, want.checkpoint) << threads;
    }
  }
}

// ---------------------------------------------------------------------------
// Resume
// ---------------------------------------------------------------------------

TEST_F(TrainerOverlap, ARunStoppedMidwayAndResumedIsTheUninterruptedOne) {
  TrainerOptions whole;
  whole.max_iterations = 11;
  whole.checkpoint_every = 3;
  whole.checkpoint_path = dir_ / "whole.json";
  whole.checkpoint_at_end = true;
  ThreadExecutor two(2);
  std::vector<IterationReport> uninterrupted;
  const TrainingSummary a = TrainArs(options_, whole, problem_, two, InitialArsState(problem_),
                                     [&](const IterationReport& r, const ArsState&) {
                                       uninterrupted.push_back(r);
                                       return true;
                                     });
  ASSERT_EQ(uninterrupted.size(), 11u);

  // A crash in iteration 8: the checkpoint of iteration 6 is on disk (the
  // next iteration's episodes were in flight when it was written).
  TrainerOptions crashing = whole;
  crashing.checkpoint_path = dir_ / "crashed.json";
  crashing.checkpoint_at_end = false;
  EXPECT_THROW(TrainArs(options_, crashing, problem_, two, InitialArsState(problem_),
                        [](const IterationReport& r, const ArsState&) {
                          if (r.iteration == 8) throw std::runtime_error("killed");
                          return true;
                        }),
               std::runtime_error);
  const ArsCheckpoint c = LoadArsCheckpoint(crashing.checkpoint_path);
  ASSERT_EQ(c.state.iteration, 6);

  ThreadExecutor one(1);
  std::vector<IterationReport> resumed;
  const TrainingSummary b =
      TrainArs(c.options, crashing, problem_, one, c.state, [&](const IterationReport& r, const ArsState&) {
        resumed.push_back(r);
        return true;
      });
  ASSERT_EQ(resumed.size(), 5u);
  for (size_t i = 0; i < resumed.size(); ++i) ExpectSameReport(resumed[i], uninterrupted[6 + i]);
  ExpectSameState(b.state, a.state);
  SaveArsCheckpoint(crashing.checkpoint_path, {c.options, b.state});
  EXPECT_EQ(Read(crashing.checkpoint_path), Read(whole.checkpoint_path));
  // And training moved the parameters, so equal states are not trivially equal.
  EXPECT_FALSE(SameBits(a.state.params, c.state.params));
}

}  // namespace
}  // namespace hrlq
