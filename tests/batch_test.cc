// RunBatch with an injected trainer: run order, selection, reuse of sweep
// runs, skip and resume, dry runs, --only, malformed files, aggregation and
// the MPI protocol (a non-root rank follows the root's decisions).
#include "study/batch.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "temp_dir_test.h"

namespace hrlq {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kPath1 = std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml";
const std::string kPath2 = std::string(HRLQ_SOURCE_DIR) + "/paths/path2.yaml";

// Stands in for RunTraining: writes progress.csv, policy.json and a manifest
// (the fields ReadRunFolder reads), skips finished runs of the same config
// and resumes "running" ones. Eval return after iteration i:
// 100 * step_size + i + seed / 100, so the larger step size wins.
struct FakeTrainer {
  std::vector<std::string> calls;    // run folders, relative to `root`
  std::vector<std::string> resumed;  // folders found "running"
  std::vector<bool> init_existed;    // per call with init_policy: was the file there?
  fs::path root;
  std::string crash_in;  // a folder (relative) whose first call leaves a "running" manifest and throws
  bool write = true;     // false: a non-root rank (writes nothing, as RunTraining)
  bool nan_every_other = false;

  RunOutcome operator()(const TrainingConfig& c, const fs::path& dir) {
    const std::string rel = fs::relative(dir, root).string();
    calls.push_back(rel);
    if (!c.init_policy.empty()) init_existed.push_back(fs::exists(c.init_policy));
    RunOutcome out;
    out.policy_file = dir / "policy.json";
    const RunFolderInfo info = ReadRunFolder(dir);
    const std::string hash = TrainingConfigHash(c);
    if (info.status == "finished" && info.config_hash == hash) {
      out.status = RunStatus::kAlreadyFinished;
      out.iterations = info.iterations;
      return out;
    }
    if (info.status == "running") resumed.push_back(rel);
    if (!write) return out;
    if (rel == crash_in) {
      // As RunTraining killed in iteration 3: the manifest says where it
      // started (1, a resume point), progress.csv how far it got.
      crash_in.clear();
      WriteFileAtomic(dir / "manifest.json",
                      nlohmann::json{{"status", "running"}, {"config_hash", hash}, {"iterations", 1}}.dump());
      WriteFileAtomic(dir / "progress.csv",
                      "iteration,env_steps,eval_return,eval_progress,eval_success\n"
                      "1,100,1,1,0\n2,200,1,1,0\n");
      throw std::runtime_error("simulated crash");
    }
    std::string csv = "iteration,env_steps,eval_return,eval_progress,eval_success\n";
    const int64_t n = c.max_iterations;
    for (int64_t i = 1; i <= n; ++i) {
      const double r = 100 * c.ars.step_size + static_cast<double>(i) + static_cast<double>(c.ars.seed) / 100;
      const bool nan = nan_every_other && i % 2 == 0;
      csv +=
          fmt::format("{},{},{},{},{}\n", i, 100 * i * c.ars.num_directions + c.ars.seed, nan ? "nan" : FormatDouble(r),
                      nan ? "nan" : FormatDouble(r / 10), nan ? "nan" : (i >= 2 ? "1" : "0"));
    }
    WriteFileAtomic(dir / "progress.csv", csv);
    WriteFileAtomic(dir / "policy.json", "{}");
    WriteFileAtomic(dir / "manifest.json",
                    nlohmann::json{{"status", "finished"}, {"config_hash", hash}, {"iterations", n}}.dump());
    out.iterations = n;
    out.env_steps = 100 * n * c.ars.num_directions;
    out.final_eval_return = 1;
    out.wall_s = 0.5;
    return out;
  }
};

class Batch : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    fake_.root = dir_ / "results";
  }

  // Latent on path 1 over two step sizes (sweep seeds 1, 2), then path 2
  // from its policies (listed first: the order comes from init_from).
  std::string Experiment() const {
    std::string text = R"(experiment: exp
results_dir: RESULTS
seeds: [1, 2, 3]
sweep_seeds: [1, 2]
defaults: {max_iterations: 3, ars: {num_directions: 2, top_directions: 1}, latent_dim: 2}
stages:
  - name: p2
    method: latent
    path: PATH2
    init_from: p1
    freeze: [low_level]
  - name: p1
    method: latent
    path: PATH1
    grid: {ars.step_size: [0.01, 0.05]}
)";
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"RESULTS", (dir_ / "results").string()},
                                   {"PATH1", kPath1},
                                   {"PATH2", kPath2}})
      text.replace(text.find(from), from.size(), to);
    return text;
  }
  BatchResult Run(BatchOptions o = {}, const std::string& text = "") {
    if (!o.print) o.print = [this](const std::string& l) { printed_.push_back(l); };
    return RunBatchFile(Write("exp.yaml", text.empty() ? Experiment() : text), o,
                        [this](const TrainingConfig& c, const fs::path& d) { return fake_(c, d); });
  }
  std::string Read(const std::string& rel) const { return ReadFileOrThrow(dir_ / "results" / rel); }

  FakeTrainer fake_;
  std::vector<std::string> printed_;
};

const std::string kLo = "N2_b1_lr0.01_nu0.03_k2", kHi = "N2_b1_lr0.05_nu0.03_k2";
const std::string kP2 = "N2_b1_lr0.02_nu0.03_k2";  // path 2 inherits latent_dim, not the step size

TEST_F(Batch, RunsSweepThenWinnerThenDependentStage) {
  const BatchResult r = Run();
  EXPECT_THAT(
      fake_.calls,
      ElementsAre("p1/" + kLo + "/seed1", "p1/" + kLo + "/seed2", "p1/" + kHi + "/seed1", "p1/" + kHi + "/seed2",
                  // the winner on the final seed that was not swept; 1, 2 are reused
                  "p1/" + kHi + "/seed3", "p2/" + kP2 + "/seed1", "p2/" + kP2 + "/seed2", "p2/" + kP2 + "/seed3"));
  EXPECT_EQ(r.trained, 8);
  EXPECT_EQ(r.winners.at("p1"), kHi);
  // Every path-2 run started from the existing final policy of its seed.
  EXPECT_THAT(fake_.init_existed, ElementsAre(true, true, true));
  const auto sel = nlohmann::json::parse(Read("p1/selection.json"));
  EXPECT_EQ(sel["winner"], kHi);
  EXPECT_DOUBLE_EQ(sel["settings"][1]["mean"].get<double>(),
                   8.015);  // 100 * 0.05 + 3 + (0.01 + 0.02) / 2
  EXPECT_THAT(Read("p1/selection.md"), HasSubstr("**Winner: `" + kHi + "`**"));
  // Curves: the winner's seeds 1-3, on the common range of env steps.
  const std::string curves = Read("curves_path1.csv");
  EXPECT_THAT(
      curves,
      HasSubstr("method,stage,env_steps,mean_eval_return,se_eval_return,mean_eval_progress,n_seeds,n_held_at_goal\n"
                "latent,p1,203,6.02,"));  // first step with all seeds: 200 + seed 3
  // The last point: seed 1's last step (the smallest); seeds 2, 3 hold their
  // second evaluation: 2 + {3.01, 2.02, 2.03}.
  EXPECT_THAT(Read("curves_path2.csv"), HasSubstr("latent,p2,601,4.353333333333333,"));
  const std::string summary = Read("summary.csv");
  EXPECT_THAT(summary, HasSubstr("path1,latent,p1," + kHi + ",3,3,0,402,"));  // success from iteration 2: 400 + seed
  EXPECT_THAT(summary, HasSubstr("path2,latent,p2," + kP2 + ",3,3,0,"));
  EXPECT_THAT(printed_, ::testing::Contains(HasSubstr("[batch 8/8] done p2/" + kP2 + "/seed3")));
  EXPECT_THAT(printed_,
              ::testing::Contains(HasSubstr("[batch] selection p1: " + kHi + " is best by final_eval_return")));
}

TEST_F(Batch, SecondRunTrainsNothingAndWritesTheSameFiles) {
  Run();
  const std::string curves = Read("curves_path1.csv"), summary = Read("summary.csv"), sel = Read("p1/selection.json");
  fake_.calls.clear();
  const BatchResult r = Run();
  EXPECT_EQ(r.trained, 0);
  EXPECT_EQ(r.already_finished, 8);
  EXPECT_EQ(fake_.calls.size(), 8u);  // each asked once, each skipped
  EXPECT_EQ(Read("curves_path1.csv"), curves);
  EXPECT_EQ(Read("summary.csv"), summary);
  EXPECT_EQ(Read("p1/selection.json"), sel);
}

TEST_F(Batch, InterruptedRunIsResumedAndFinishedOnesAreNot) {
  fake_.crash_in = "p1/" + kHi + "/seed1";
  EXPECT_THROW(Run(), std::runtime_error);
  EXPECT_EQ(fake_.calls.size(), 3u);
  // The plan shows what happened.
  BatchOptions dry;
  dry.dry_run = true;
  const BatchResult plan = Run(dry);
  EXPECT_THAT(plan.plan, ::testing::Contains(HasSubstr("p1/" + kLo + "/seed2  done (3 iterations)")));
  EXPECT_THAT(plan.plan, ::testing::Contains(HasSubstr("p1/" + kHi + "/seed1  partial (2 iterations logged)")));
  EXPECT_THAT(plan.plan, ::testing::Contains(HasSubstr("p1/" + kHi + "/seed2  to do")));
  EXPECT_THAT(plan.plan, ::testing::Contains("total: 8 runs: 2 done, 1 partial, 5 to do"));
  fake_.calls.clear();
  const BatchResult r = Run();
  EXPECT_THAT(fake_.resumed, ElementsAre("p1/" + kHi + "/seed1"));
  EXPECT_EQ(r.already_finished, 2);
  EXPECT_EQ(r.trained, 6);
  EXPECT_EQ(r.runs[2].before, RunState::kPartial);
  EXPECT_THAT(printed_, ::testing::Contains(HasSubstr("start p1/" + kHi + "/seed1 (partial: 2 iterations logged)")));
}

TEST_F(Batch, DryRunPrintsThePlanAndTouchesNothing) {
  BatchOptions o;
  o.dry_run = true;
  const BatchResult r = Run(o);
  EXPECT_TRUE(fake_.calls.empty());
  EXPECT_FALSE(fs::exists(dir_ / "results"));
  EXPECT_EQ(printed_, r.plan);
  EXPECT_THAT(r.plan, ::testing::Contains(HasSubstr("stage p1: latent on path " + kPath1 +
                                                    "; 2 settings compared on sweep seeds 1 2 by final_eval_return, "
                                                    "the winner run on seeds 1 2 3")));
  EXPECT_THAT(r.plan,
              ::testing::Contains(HasSubstr("sweep " + (dir_ / "results/p1" / kLo / "seed1").string() + "  to do")));
  EXPECT_THAT(r.plan, ::testing::Contains(HasSubstr("final the winner on seeds 3: 1 run to do")));
  EXPECT_THAT(r.plan, ::testing::Contains(HasSubstr("3 runs to do (it depends on the winner of p1, not known yet)")));
  EXPECT_EQ(r.plan.back(), "total: 8 runs: 0 done, 0 partial, 8 to do");
  // Once the sweep is done the plan names the winner and its runs.
  Run();
  printed_.clear();
  const BatchResult after = Run(o);
  EXPECT_THAT(after.plan, ::testing::Contains("  winner " + kHi));
  EXPECT_EQ(after.plan.back(), "total: 8 runs: 8 done, 0 partial, 0 to do");
}

TEST_F(Batch, FolderOfAnotherConfigStopsBeforeAnyRun) {
  const fs::path d = dir_ / "results/p1" / kHi / "seed2";
  fs::create_directories(d);
  WriteFileAtomic(d / "manifest.json", R"({"status": "finished", "config_hash": "0123456789abcdef", "iterations": 3})");
  try {
    Run();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()),
                HasSubstr((d / "manifest.json").string() + ": config_hash: this folder holds a "
                                                           "run of another config (0123456789abcdef there"));
  }
  EXPECT_TRUE(fake_.calls.empty());
}

TEST_F(Batch, OnlyRunsTheListedStagesAndNeedsTheirDependenciesFinished) {
  BatchOptions only_p2;
  only_p2.only = {"p2"};
  try {
    Run(only_p2);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()),
                HasSubstr("--only: stage p2 depends on p1, which is not selected and not finished"));
  }
  BatchOptions unknown;
  unknown.only = {"p3"};
  EXPECT_THROW(Run(unknown), InputError);
  EXPECT_TRUE(fake_.calls.empty());
  BatchOptions only_p1;
  only_p1.only = {"p1"};
  Run(only_p1);
  EXPECT_EQ(fake_.calls.size(), 5u);
  EXPECT_TRUE(fs::exists(dir_ / "results/curves_path1.csv"));
  EXPECT_THAT(Read("summary.md"),
              HasSubstr("Not included (final runs not all finished): p2 (final runs not all finished)"));
  fake_.calls.clear();
  const BatchResult r = Run(only_p2);
  EXPECT_THAT(fake_.calls, ElementsAre("p2/" + kP2 + "/seed1", "p2/" + kP2 + "/seed2", "p2/" + kP2 + "/seed3"));
  EXPECT_EQ(r.trained, 3);
}

TEST_F(Batch, MalformedFilesRunNothing) {
  const std::string head = "experiment: bad\nresults_dir: " + (dir_ / "results").string() + "\nseeds: [1]\nstages:\n";
  const std::string stage = "  - name: s\n    method: flat\n    path: " + kPath1 + "\n";
  const std::string cases[] = {
      head + stage + "    unknown_field: 1\n",
      head + stage + "    max_iterations: [1]\n",
      head + stage + "    init_from: nope\n",
      head + "  - name: a\n    method: latent\n    path: " + kPath1 + "\n    init_from: b\n" +
          "  - name: b\n    method: latent\n    path: " + kPath1 + "\n    init_from: a\n",
      head + "  - name: s\n    method: flat\n    path: " + (dir_ / "missing.yaml").string() + "\n",
      head + stage + "    grid: {ars.top_directions: [4, 32]}\n",
      head + stage + "    seeds: []\n",
      head + stage + stage,
  };
  for (const auto& text : cases) {
    EXPECT_THROW(Run({}, text), InputError) << text;
    EXPECT_TRUE(fake_.calls.empty()) << text;
    EXPECT_FALSE(fs::exists(dir_ / "results")) << text;
  }
}

TEST_F(Batch, AggregateOnlyRewritesTheSameFilesWithoutRunning) {
  Run();
  const std::string curves = Read("curves_path2.csv"), summary = Read("summary.md");
  fs::remove(dir_ / "results/curves_path2.csv");
  fs::remove(dir_ / "results/summary.md");
  fake_.calls.clear();
  BatchOptions o;
  o.aggregate_only = true;
  Run(o);
  EXPECT_TRUE(fake_.calls.empty());
  EXPECT_EQ(Read("curves_path2.csv"), curves);
  EXPECT_EQ(Read("summary.md"), summary);
}

TEST_F(Batch, ResultsDirOverride) {
  BatchOptions o;
  o.results_dir = dir_ / "elsewhere";
  fake_.root = dir_ / "elsewhere";
  Run(o);
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere/p1/selection.json"));
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere" / "p2" / kP2 / "seed3" / "policy.json"));
  EXPECT_FALSE(fs::exists(dir_ / "results"));
}

TEST_F(Batch, NanEvaluationsAreHeldOver) {
  fake_.nan_every_other = true;
  Run();
  // Iteration 2 has no evaluation: its steps are no grid points, and at 601
  // seeds 2 and 3 still hold iteration 1: 5 + {3.01, 1.02, 1.03}.
  const std::string curves = Read("curves_path1.csv");
  EXPECT_THAT(curves, Not(HasSubstr("NaN")));
  EXPECT_THAT(curves, HasSubstr("\nlatent,p1,203,6.02,"));
  EXPECT_THAT(curves, HasSubstr("\nlatent,p1,601,6.6866666666666665,"));
  // Every seed's last evaluation reached the goal, so the range runs to the
  // last seed's last step (603) with the others holding theirs: header and
  // points 203, 601, 602, 603; at 603 all three hold iteration 3,
  // 5 + {3.01, 3.02, 3.03}, seeds 1 and 2 past their last step.
  EXPECT_THAT(curves, HasSubstr("\nlatent,p1,603,8.020000000000001,0.005773502691896135,0.8019999999999999,3,2\n"));
  EXPECT_EQ(std::count(curves.begin(), curves.end(), '\n'), 5);
}

TEST_F(Batch, NonRootRankFollowsTheRootsDecisions) {
  // The root's run, recording what it shares.
  std::vector<int64_t> shared;
  BatchOptions root;
  root.share_from_root = [&](int64_t v) {
    shared.push_back(v);
    return v;
  };
  Run(root);
  const std::vector<std::string> root_calls = fake_.calls;
  // A non-root rank whose file system shows nothing: it gets every decision
  // from the root, makes the same calls, and prints and writes nothing.
  size_t next = 0;
  BatchOptions other;
  other.is_root = false;
  other.results_dir = dir_ / "rank1";
  other.share_from_root = [&](int64_t v) {
    EXPECT_LT(next, shared.size());
    return next < shared.size() ? shared[next++] : v;
  };
  bool printed = false;
  other.print = [&](const std::string&) { printed = true; };
  FakeTrainer rank1;
  rank1.root = dir_ / "rank1";
  rank1.write = false;
  RunBatchFile(Write("exp.yaml", Experiment()), other,
               [&](const TrainingConfig& c, const fs::path& d) { return rank1(c, d); });
  EXPECT_EQ(next, shared.size());  // the same collective calls
  EXPECT_EQ(rank1.calls, root_calls);
  EXPECT_FALSE(printed);
  EXPECT_FALSE(fs::exists(dir_ / "rank1"));
}

}  // namespace
}  // namespace hrlq
