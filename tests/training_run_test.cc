#include "learn/training_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_fixture.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/random.h"
#include "expect_warnings.h"
#include "io/yaml_fields.h"
#include "learn/learning_curve.h"
#include "learn/training_config.h"
#include "progress_csv.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using TrainingRun = hrlq::testing::CliTest;

TrainingConfig Tiny(const std::string& method) {
  TrainingConfig c;
  c.name = "tiny_" + method;
  c.method = *ParseMethod(method);
  c.latent_dim = 2;
  c.path = std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml";
  c.episode_time_limit_s = 0.3;
  c.ars.num_directions = 3;
  c.ars.top_directions = 2;
  c.ars.seed = 11;
  c.max_iterations = 3;
  c.checkpoint_every = 1;
  return c;
}

RunOptions Quiet() {
  RunOptions q;
  q.quiet = true;
  return q;
}

// A latent policy of dimension 2 with zero weights, the base of transfer tests.
HierarchicalPolicy LatentPolicy() {
  PolicySpec spec;
  spec.method = PolicyMethod::kLatent;
  spec.latent_dim = 2;
  return HierarchicalPolicy(spec);
}

// The policy after one iteration of `c` (seed `seed`) on one thread, trained
// into `dir`: the random-initialisation tests read their weights from it.
HierarchicalPolicy AfterOneIteration(TrainingConfig c, uint64_t seed, const fs::path& dir) {
  ThreadExecutor exec(1);
  c.max_iterations = 1;
  c.ars.seed = seed;
  RunTraining(c, dir, exec, Quiet());
  return LoadPolicy(dir / "policy.json");
}

using hrlq::testing::ProgressWithoutWallClock;

TEST_F(TrainingRun, OneAndTwoThreadsGiveTheSameCurveAndPolicy) {
  const TrainingConfig c = Tiny("latent");
  ThreadExecutor one(1), two(2);
  const RunOptions q = Quiet();
  RunTraining(c, dir_ / "one", one, q);
  RunTraining(c, dir_ / "two", two, q);
  EXPECT_EQ(ProgressWithoutWallClock(dir_ / "one/progress.csv"), ProgressWithoutWallClock(dir_ / "two/progress.csv"));
  EXPECT_EQ(Read(dir_ / "one/policy.json"), Read(dir_ / "two/policy.json"));
  EXPECT_EQ(Read(dir_ / "one/eval_trajectory.csv"), Read(dir_ / "two/eval_trajectory.csv"));
  // Something was learnt: the policy moved away from zero.
  EXPECT_GT(LoadPolicy(dir_ / "one/policy.json").GetParameters().norm(), 0.0);
}

TEST_F(TrainingRun, TransferLeavesTheLowLevelUntouchedBitForBit) {
  // A low level with random weights and statistics, as if trained on path 1.
  HierarchicalPolicy source = LatentPolicy();
  Eigen::VectorXd params = source.GetParameters();
  Rng rng(5);
  for (int i = 0; i < params.size(); ++i) params[i] = 0.1 * rng.Normal();
  source.SetParameters(params);
  ObsNormalisation norm = source.normalisation();
  for (int i = 0; i < norm.mean.size(); ++i) {
    norm.mean[i] = rng.Normal();
    norm.std[i] = 0.5 + rng.Uniform();
  }
  source.SetNormalisation(norm, 1234);
  SavePolicy(source, dir_ / "source.json");

  TrainingConfig c = Tiny("latent");
  c.init_policy = (dir_ / "source.json").string();
  c.freeze = {"low_level"};
  ThreadExecutor exec(2);
  const RunOptions q = Quiet();
  RunTraining(c, dir_ / "transfer", exec, q);
  const HierarchicalPolicy after = LoadPolicy(dir_ / "transfer/policy.json");
  const PolicyLevel& a = after.low_level();
  const PolicyLevel& b = source.low_level();
  ASSERT_EQ(a.linear.weights().size(), b.linear.weights().size());
  EXPECT_EQ(std::memcmp(a.linear.weights().data(), b.linear.weights().data(),
                        sizeof(double) * static_cast<size_t>(b.linear.weights().size())),
            0);
  EXPECT_EQ(std::memcmp(a.obs_mean.data(), b.obs_mean.data(), sizeof(double) * b.obs_mean.size()), 0);
  EXPECT_EQ(std::memcmp(a.obs_std.data(), b.obs_std.data(), sizeof(double) * b.obs_std.size()), 0);
  // The count of samples the frozen statistics came from stays too (the
  // high level's is this run's).
  EXPECT_EQ(a.obs_count, 1234);
  EXPECT_NE(after.high_level().obs_count, 1234);
  EXPECT_GT(after.high_level().obs_count, 0);
  // The high level did train.
  EXPECT_GT(after.high_level().linear.weights().norm(), 0.0);
}

// What ReadRunFolder cannot read of a folder it says (a later refusal to
// extend the run then has its cause) rather than swallowing it.
TEST_F(TrainingRun, AnUnreadableCheckpointOrConfigIsAWarningNotASilence) {
  fs::create_directories(dir_ / "run");
  Write("run/manifest.json", R"({"status": "finished", "config_hash": "abc", "iterations": 3})");
  Write("run/checkpoint.json", "{ not json");
  Write("run/config.yaml", "ars: [\n");
  const hrlq::testing::ExpectWarnings expect;
  const RunFolderInfo info = ReadRunFolder(dir_ / "run");
  EXPECT_EQ(info.status, "finished");
  EXPECT_EQ(info.checkpoint_iteration, -1);
  EXPECT_FALSE(info.saved.has_value());
  const std::vector<std::string> warnings = expect.messages();
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_THAT(warnings[0], HasSubstr("config.yaml: the run's config no longer reads"));
  EXPECT_THAT(warnings[1], HasSubstr("checkpoint.json: unreadable checkpoint"));
}

// hrl prints the library's warnings on stderr, keeping stdout the report.
TEST_F(TrainingRun, HrlPrintsWarningsOnStderr) {
  const std::string cfg = Write("c.yaml", "name: warned\nmethod: flat\npath: " + Source("paths/path1.yaml") +
                                              "\nepisode_time_limit_s: 0.3\nars: {num_directions: 2, "
                                              "top_directions: 1}\nmax_iterations: 1\n");
  ASSERT_EQ(Hrl("train " + cfg + " --out " + Path("run") + " --threads 1 --quiet").status, 0);
  Write("run/checkpoint.json", "{ not json");
  const hrlq::testing::HrlRun again = Hrl("train " + cfg + " --out " + Path("run") + " --threads 1");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("already finished"));
  EXPECT_THAT(again.out, Not(HasSubstr("warning")));
  EXPECT_THAT(again.err, HasSubstr("hrl: warning: " + Path("run/checkpoint.json") + ": unreadable checkpoint"));
}

TEST_F(TrainingRun, AnotherConfigInTheSameFolderIsRefused) {
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  RunTraining(Tiny("flat"), dir_ / "run", exec, q);
  TrainingConfig other = Tiny("flat");
  other.ars.step_size = 0.05;
  try {
    RunTraining(other, dir_ / "run", exec, q);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("manifest.json"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("another config"));
  }
}

// A run trained before a config field existed (its saved config.yaml and
// its manifest's hash lack it) still matches its config: the field reads as
// its default, which is the behaviour the run was trained with.
TEST_F(TrainingRun, ARunSavedBeforeAFieldExistedStillMatchesItsConfig) {
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  const TrainingConfig c = Tiny("flat");
  RunTraining(c, dir_ / "run", exec, q);
  std::string text = Read(dir_ / "run/config.yaml");
  const std::string field = "  antithetic_command: false\n";
  ASSERT_NE(text.find(field), std::string::npos);
  text.erase(text.find(field), field.size());
  Write("run/config.yaml", text);
  std::string manifest = Read(dir_ / "run/manifest.json");
  const std::string hash = TrainingConfigHash(c);
  ASSERT_NE(manifest.find(hash), std::string::npos);
  manifest.replace(manifest.find(hash), hash.size(), "0123456789abcdef");  // the older text's hash
  Write("run/manifest.json", manifest);
  EXPECT_EQ(RunTraining(c, dir_ / "run", exec, q).status, RunStatus::kAlreadyFinished);
  // Another config is still another config.
  TrainingConfig other = c;
  other.ars.step_size = 0.05;
  EXPECT_THROW(RunTraining(other, dir_ / "run", exec, q), InputError);
}

// A config's pmtg section: written only when present (configs without it
// keep their text, so their runs' hashes), strict like every section, and
// the PMTG of the policy it trains; a transfer without one takes the low
// level's PMTG, one with another PMTG is refused.
TEST_F(TrainingRun, APmtgSectionSetsThePmtgAndATransferCarriesIt) {
  EXPECT_EQ(TrainingConfigText(Tiny("latent")).find("pmtg"), std::string::npos);
  auto parse = [](const std::string& pmtg) {
    return TrainingConfigFromYaml(LoadYamlString("name: c\npath: p.yaml\npmtg: " + pmtg + "\n", "c.yaml"), "c.yaml");
  };
  auto error = [&](const std::string& pmtg) {
    try {
      parse(pmtg);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const TrainingConfig read = parse("{frequency_coupling: 1, leg_phase_offsets: [0, 0.25, 0.5, 0.75]}");
  ASSERT_TRUE(read.pmtg.has_value());
  EXPECT_EQ(read.pmtg->frequency_coupling, 1.0);
  EXPECT_EQ(read.pmtg->leg_phase_offsets, Eigen::Vector4d(0, 0.25, 0.5, 0.75));
  // A pmtg section without `generator` is the per-leg TG, from its defaults.
  EXPECT_EQ(read.pmtg->generator, TgGenerator::kPerLeg);
  EXPECT_EQ(read.pmtg->walking_height, PmtgOptions::PerLegDefaults().walking_height);
  EXPECT_EQ(read.pmtg->residual_range, PmtgOptions::PerLegDefaults().residual_range);
  const TrainingConfig simple = parse("{generator: tg_simple, walking_height_coupling: left_right}");
  EXPECT_EQ(simple.pmtg->generator, TgGenerator::kTgSimple);
  EXPECT_EQ(simple.pmtg->walking_height_coupling, LegCoupling::kLeftRight);
  EXPECT_EQ(simple.pmtg->residual_range, PmtgOptions{}.residual_range);
  EXPECT_EQ(TrainingConfigHash(TrainingConfigFromYaml(TrainingConfigToYaml(simple), "again")),
            TrainingConfigHash(simple));
  EXPECT_THAT(error("{generator: tg_simple, frequency_coupling: 1}"),
              HasSubstr("pmtg.frequency_coupling: unknown field"));
  EXPECT_EQ(TrainingConfigHash(TrainingConfigFromYaml(TrainingConfigToYaml(read), "again")), TrainingConfigHash(read));
  EXPECT_THAT(error("{frequency_couplin: 1}"),
              HasSubstr("c.yaml:3: pmtg.frequency_couplin: unknown field (did you mean 'frequency_coupling'?)"));
  EXPECT_THAT(error("{frequency_coupling: 3}"), HasSubstr("pmtg.frequency_coupling: 3 is not in [0, 1]"));
  EXPECT_THAT(error("{leg_phase_offsets: [0, 0.5, 0.5]}"),
              HasSubstr("pmtg.leg_phase_offsets: expected 4 numbers, got 3"));
  EXPECT_THAT(error("{control_period_s: 0.01}"), HasSubstr("pmtg.control_period_s: unknown field"));

  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  TrainingConfig c = Tiny("latent");
  c.pmtg = PmtgOptions::PerLegDefaults();
  c.pmtg->frequency_coupling = 1;
  RunTraining(c, dir_ / "coupled", exec, q);
  EXPECT_EQ(LoadPolicy(dir_ / "coupled/policy.json").spec().pmtg.frequency_coupling, 1.0);
  EXPECT_THAT(Read(dir_ / "coupled/config.yaml"), HasSubstr("frequency_coupling: 1"));

  TrainingConfig t = Tiny("latent");
  t.init_policy = (dir_ / "coupled/policy.json").string();
  t.freeze = {"low_level"};
  RunTraining(t, dir_ / "transfer", exec, q);
  EXPECT_EQ(LoadPolicy(dir_ / "transfer/policy.json").spec().pmtg.frequency_coupling, 1.0);
  t.pmtg = PmtgOptions::PerLegDefaults();
  try {
    RunTraining(t, dir_ / "transfer_default", exec, q);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pmtg.frequency_coupling: the new policy has 0, the transferred low level 1"));
  }
}

// high_level_init_std: the high level starts from N(0, std^2) weights of a
// stream of the seed (a frozen high level keeps them: same seed, same
// weights; another seed, others), zeros without it; absent from the config
// text at 0; range-checked, and refused for a flat policy.
TEST_F(TrainingRun, ARandomInitialHighLevelComesFromTheSeed) {
  EXPECT_THAT(TrainingConfigText(Tiny("latent")), HasSubstr("high_level_init_std: 0\n"));
  auto high_weights = [&](double std_dev, uint64_t seed, const std::string& name) {
    TrainingConfig c = Tiny("latent");
    c.high_level_init_std = std_dev;
    c.freeze = {"high_level"};
    return Eigen::VectorXd(AfterOneIteration(c, seed, dir_ / name).high_level().linear.weights().reshaped());
  };
  const Eigen::VectorXd a = high_weights(0.3, 11, "a"), b = high_weights(0.3, 11, "b"),
                        other = high_weights(0.3, 12, "c");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  const double rms = std::sqrt(a.squaredNorm() / static_cast<double>(a.size()));
  EXPECT_GT(rms, 0.15);
  EXPECT_LT(rms, 0.5);
  EXPECT_EQ(high_weights(0, 11, "zero").norm(), 0.0);

  TrainingConfig c = Tiny("latent");
  c.high_level_init_std = 0.25;
  EXPECT_THAT(TrainingConfigText(c), HasSubstr("high_level_init_std: 0.25\n"));
  std::string why;
  c.high_level_init_std = -1;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("high_level_init_std: must be in [0, 10]"));
  TrainingConfig flat = Tiny("flat");
  flat.high_level_init_std = 0.3;
  EXPECT_FALSE(flat.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("a flat policy has no high level"));
}

// low_level_command_init_std: the low level's command columns start from
// N(0, std^2) of a stream of the seed, its other weights from zero (after one
// update they hold only ARS's step); absent from the config text at 0;
// range-checked, refused for a flat policy and with a transferred low level.
TEST_F(TrainingRun, ARandomInitialCommandMapComesFromTheSeed) {
  EXPECT_THAT(TrainingConfigText(Tiny("latent")), HasSubstr("low_level_command_init_std: 0\n"));
  auto low_weights = [&](double std_dev, uint64_t seed, const std::string& name) {
    TrainingConfig c = Tiny("latent");
    c.low_level_command_init_std = std_dev;
    return Eigen::MatrixXd(AfterOneIteration(c, seed, dir_ / name).low_level().linear.weights());
  };
  const Eigen::MatrixXd a = low_weights(1, 11, "a"), b = low_weights(1, 11, "b"), other = low_weights(1, 12, "c");
  const int k = Tiny("latent").latent_dim;
  EXPECT_EQ(a, b);
  EXPECT_NE(a.rightCols(k), other.rightCols(k));
  auto rms = [](const Eigen::MatrixXd& m) { return std::sqrt(m.squaredNorm() / static_cast<double>(m.size())); };
  EXPECT_GT(rms(a.rightCols(k)), 0.6);
  EXPECT_LT(rms(a.rightCols(k)), 1.5);
  EXPECT_LT(rms(a.leftCols(a.cols() - k)), 0.1);
  EXPECT_LT(rms(low_weights(0, 11, "zero").rightCols(k)), 0.1);

  TrainingConfig c = Tiny("latent");
  c.low_level_command_init_std = 0.25;
  EXPECT_THAT(TrainingConfigText(c), HasSubstr("low_level_command_init_std: 0.25\n"));
  std::string why;
  c.low_level_command_init_std = 11;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("low_level_command_init_std: must be in [0, 10]"));
  TrainingConfig flat = Tiny("flat");
  flat.low_level_command_init_std = 0.3;
  EXPECT_FALSE(flat.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("a flat policy has no command inputs"));
  TrainingConfig transfer = Tiny("latent");
  transfer.low_level_command_init_std = 0.3;
  transfer.init_policy = "low.json";
  EXPECT_FALSE(transfer.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("the low level comes from init_policy"));
}

// high_level_input: absent from the config text for the pose, "path" reaches
// the trained policy (flat too) and its file; refused for the pre-training,
// which has no path.
TEST_F(TrainingRun, AHighLevelInputReachesThePolicy) {
  EXPECT_THAT(TrainingConfigText(Tiny("latent")), HasSubstr("high_level_input: pose\n"));
  for (const std::string method : {"latent", "flat"}) {
    TrainingConfig c = Tiny(method);
    c.high_level_input = HighLevelInput::kPathFrame;
    EXPECT_THAT(TrainingConfigText(c), HasSubstr("high_level_input: path\n"));
    EXPECT_EQ(TrainingConfigFromYaml(YAML::Load(TrainingConfigText(c)), "c.yaml").high_level_input,
              HighLevelInput::kPathFrame);
    EXPECT_EQ(AfterOneIteration(c, 11, dir_ / method).spec().high_level_input, HighLevelInput::kPathFrame) << method;
  }
  TrainingConfig pre = Tiny("expert");
  pre.task = LearningTask::kExpertPretrain;
  pre.high_level_input = HighLevelInput::kPathFrame;
  std::string why;
  EXPECT_FALSE(pre.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("high_level_input: the path frame needs task path"));
  try {
    TrainingConfigFromYaml(LoadYamlString("name: c\npath: p.yaml\nhigh_level_input: world\n", "c.yaml"), "c.yaml");
    FAIL() << "an unknown input was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.yaml:3: high_level_input"));
  }
}

TEST_F(TrainingRun, ALongerBudgetContinuesAFinishedRunAsIfItHadHadThatBudget) {
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  TrainingConfig shorter = Tiny("flat"), longer = Tiny("flat");
  shorter.max_iterations = 2;
  longer.max_iterations = 4;
  shorter.checkpoint_every = longer.checkpoint_every = 3;  // the end checkpoint is the resume point
  RunTraining(longer, dir_ / "long", exec, q);
  RunTraining(shorter, dir_ / "extended", exec, q);
  const RunOutcome r = RunTraining(longer, dir_ / "extended", exec, q);
  EXPECT_EQ(r.status, RunStatus::kFinished);
  EXPECT_EQ(r.resumed_from_iteration, 2);
  EXPECT_EQ(r.iterations, 4);
  EXPECT_EQ(ProgressWithoutWallClock(dir_ / "long/progress.csv"),
            ProgressWithoutWallClock(dir_ / "extended/progress.csv"));
  EXPECT_EQ(Read(dir_ / "long/policy.json"), Read(dir_ / "extended/policy.json"));
  EXPECT_EQ(Read(dir_ / "long/checkpoint.json"), Read(dir_ / "extended/checkpoint.json"));
  EXPECT_EQ(Read(dir_ / "long/config.yaml"), Read(dir_ / "extended/config.yaml"));
  EXPECT_THAT(Read(dir_ / "extended/manifest.json"), HasSubstr("extended_from_config_hash"));
  // Again with the same budget: nothing to do.
  EXPECT_EQ(RunTraining(longer, dir_ / "extended", exec, q).status, RunStatus::kAlreadyFinished);
  // A budget the run already went past is refused, and the folder is kept.
  const std::string before = Read(dir_ / "extended/progress.csv");
  try {
    RunTraining(shorter, dir_ / "extended", exec, q);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("already went to 4 iterations"));
  }
  EXPECT_EQ(Read(dir_ / "extended/progress.csv"), before);
  // The folder's own config.yaml edited to ask for more continues the run
  // too (its budgets are the manifest's, not the edited file's).
  RunTraining(shorter, dir_ / "edited", exec, q);
  TrainingConfig edited = LoadTrainingConfig((dir_ / "edited/config.yaml").string());
  edited.max_iterations = 4;
  WriteFileAtomic(dir_ / "edited/config.yaml", TrainingConfigText(edited));
  const RunOutcome e =
      RunTraining(LoadTrainingConfig((dir_ / "edited/config.yaml").string()), dir_ / "edited", exec, q);
  EXPECT_EQ(e.status, RunStatus::kFinished);
  EXPECT_EQ(e.iterations, 4);
  EXPECT_EQ(Read(dir_ / "long/policy.json"), Read(dir_ / "edited/policy.json"));
}

// stop_at_goal: a run on a path short enough for the first evaluation to
// reach the goal stops there, as a prefix of the run without it, and can be
// continued without it as if it had never stopped.
TEST_F(TrainingRun, StopAtGoalEndsAtTheFirstEvaluationThatReachesTheGoal) {
  const std::string path = Write("short.yaml",
                                 "name: short\nwidth_m: 0.55\ncentreline: {points: [[-0.3, 0], [0.8, 0]]}\n"
                                 "start: {x: 0, y: 0, yaw_deg: 0}\n");
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  TrainingConfig c = Tiny("flat");
  c.path = path;
  c.episode_time_limit_s = 2.5;
  c.max_iterations = 3;
  EXPECT_THAT(TrainingConfigText(c), HasSubstr("stop_at_goal: false\n"));
  RunTraining(c, dir_ / "full", exec, q);
  const LearningCurve full = ReadLearningCurve(dir_ / "full/progress.csv");
  ASSERT_EQ(full.env_steps.size(), 3u);
  size_t first = 0;
  while (first < 3 && !EvalReachedGoal(full.eval_success[first])) ++first;
  ASSERT_LT(first, 2u) << "the short path should be reached before the last iteration";

  TrainingConfig stop = c;
  stop.stop_at_goal = true;
  EXPECT_NE(TrainingConfigText(stop).find("stop_at_goal: true"), std::string::npos);
  EXPECT_EQ(ResolveRun(stop).budget_free_identity, ResolveRun(c).budget_free_identity);
  const RunOutcome r = RunTraining(stop, dir_ / "stop", exec, q);
  EXPECT_EQ(r.iterations, static_cast<int64_t>(first + 1));
  EXPECT_THAT(Read(dir_ / "stop/manifest.json"), HasSubstr("reached the goal (stop_at_goal)"));
  // The same rows as the full run up to there, and the policy it evaluated.
  const std::string full_rows = ProgressWithoutWallClock(dir_ / "full/progress.csv");
  const std::string stop_rows = ProgressWithoutWallClock(dir_ / "stop/progress.csv");
  EXPECT_EQ(full_rows.substr(0, stop_rows.size()), stop_rows);
  TrainingConfig same_length = c;
  same_length.max_iterations = r.iterations;
  RunTraining(same_length, dir_ / "same_length", exec, q);
  EXPECT_EQ(Read(dir_ / "stop/policy.json"), Read(dir_ / "same_length/policy.json"));
  // Again: finished. Without the stop: continued to the budget, as the full run.
  EXPECT_EQ(RunTraining(stop, dir_ / "stop", exec, q).status, RunStatus::kAlreadyFinished);
  const RunOutcome cont = RunTraining(c, dir_ / "stop", exec, q);
  EXPECT_EQ(cont.status, RunStatus::kFinished);
  EXPECT_EQ(cont.iterations, 3);
  EXPECT_EQ(ProgressWithoutWallClock(dir_ / "stop/progress.csv"), full_rows);
  EXPECT_EQ(Read(dir_ / "stop/policy.json"), Read(dir_ / "full/policy.json"));

  TrainingConfig pre = Tiny("expert");
  pre.task = LearningTask::kExpertPretrain;
  pre.stop_at_goal = true;
  std::string error;
  EXPECT_FALSE(pre.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("stop_at_goal: only a path task has a goal"));
}

// eval_time_limit_s: evaluation episodes (the learning curve and the
// recorded final episode) run to their own limit, training episodes to
// episode_time_limit_s; the perturbed episodes, hence the update and the
// policy, are those of the run without it.
TEST_F(TrainingRun, EvalTimeLimitLengthensOnlyTheEvaluationEpisodes) {
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  TrainingConfig c = Tiny("flat");  // training episodes of 0.3 s: 50 steps
  c.max_iterations = 2;
  c.ars.step_size = c.ars.noise_std = 1e-4;  // near the zero policy: the robot walks on for 0.9 s
  EXPECT_THAT(TrainingConfigText(c), HasSubstr("eval_time_limit_s: 0\n"));
  RunTraining(c, dir_ / "plain", exec, q);
  TrainingConfig longer = c;
  longer.eval_time_limit_s = 0.9;  // 150 steps
  EXPECT_NE(TrainingConfigText(longer).find("eval_time_limit_s: 0.9"), std::string::npos);
  EXPECT_NE(TrainingConfigHash(longer), TrainingConfigHash(c));
  RunTraining(longer, dir_ / "longer", exec, q);

  const auto column = [](const fs::path& csv, const std::string& name) {
    const CsvTable t = ReadNumericCsv(csv, {name});
    std::vector<double> out;
    for (const auto& row : t.rows) out.push_back(row[t.Column(name)]);
    return out;
  };
  // Training steps: 2 iterations x 6 episodes x 50 steps in both (the robot
  // neither falls nor leaves path 1 in 0.3 s); evaluation: 50 steps, then 150.
  EXPECT_EQ(column(dir_ / "plain/progress.csv", "env_steps"), (std::vector<double>{300, 600}));
  EXPECT_EQ(column(dir_ / "longer/progress.csv", "env_steps"), (std::vector<double>{300, 600}));
  EXPECT_EQ(column(dir_ / "plain/progress.csv", "eval_env_steps"), (std::vector<double>{50, 100}));
  EXPECT_EQ(column(dir_ / "longer/progress.csv", "eval_env_steps"), (std::vector<double>{150, 300}));
  EXPECT_NE(column(dir_ / "plain/progress.csv", "eval_return"), column(dir_ / "longer/progress.csv", "eval_return"));
  EXPECT_EQ(Read(dir_ / "plain/policy.json"), Read(dir_ / "longer/policy.json"));
  // The recorded final episode is an evaluation episode: a header, the
  // start and one row per step.
  const auto lines = [this](const std::string& file) {
    const std::string t = Read(dir_ / file);
    return std::count(t.begin(), t.end(), '\n');
  };
  EXPECT_EQ(lines("plain/eval_trajectory.csv"), 52);
  EXPECT_EQ(lines("longer/eval_trajectory.csv"), 152);

  TrainingConfig pre = Tiny("expert");
  pre.task = LearningTask::kExpertPretrain;
  pre.eval_time_limit_s = 1;
  std::string error;
  EXPECT_FALSE(pre.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("eval_time_limit_s: only a path task"));
  TrainingConfig negative = c;
  negative.eval_time_limit_s = -1;
  EXPECT_FALSE(negative.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("eval_time_limit_s: must be in [0, 3600]"));
}

TEST_F(TrainingRun, ARunWhoseInitialPolicyChangedIsRefused) {
  HierarchicalPolicy source = LatentPolicy();
  SavePolicy(source, dir_ / "source.json");
  TrainingConfig c = Tiny("latent");
  c.max_iterations = 1;
  c.init_policy = (dir_ / "source.json").string();
  c.freeze = {"low_level"};
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  RunTraining(c, dir_ / "run", exec, q);
  EXPECT_EQ(RunTraining(c, dir_ / "run", exec, q).status, RunStatus::kAlreadyFinished);
  // The upstream run was trained further: same file name, other weights.
  Eigen::VectorXd p = source.GetParameters();
  p.setConstant(0.01);
  source.SetParameters(p);
  SavePolicy(source, dir_ / "source.json");
  try {
    RunTraining(c, dir_ / "run", exec, q);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("source.json has changed since the run was trained"));
  }
}

// The config names the path file, not its contents: the manifest's path
// hash refuses a run whose path's geometry changed, and ignores comments.
TEST_F(TrainingRun, ARunWhosePathGeometryChangedIsRefused) {
  const std::string original = Read(fs::path(HRLQ_SOURCE_DIR) / "paths/path1.yaml");
  Write("p.yaml", original);
  TrainingConfig c = Tiny("latent");
  c.max_iterations = 1;
  c.path = (dir_ / "p.yaml").string();
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  RunTraining(c, dir_ / "run", exec, q);
  EXPECT_EQ(ResolveRun(c).path_hash.size(), 16u);
  EXPECT_THAT(Read(dir_ / "run/manifest.json"), HasSubstr(ResolveRun(c).path_hash));
  // A comment and blank lines: the same path.
  Write("p.yaml", "# edited\n\n" + original);
  EXPECT_EQ(RunTraining(c, dir_ / "run", exec, q).status, RunStatus::kAlreadyFinished);
  // Another width: another path, under the same file name.
  std::string wider = original;
  const auto at = wider.find("width_m: 0.55");
  ASSERT_NE(at, std::string::npos);
  wider.replace(at, 13, "width_m: 0.56");
  Write("p.yaml", wider);
  const std::string before = Read(dir_ / "run/manifest.json");
  try {
    RunTraining(c, dir_ / "run", exec, q);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("p.yaml describes another path"));
  }
  EXPECT_EQ(Read(dir_ / "run/manifest.json"), before);
}

// Kill `hrl train` (SIGKILL) after it has checkpointed, run it again, and
// compare with an uninterrupted run.
TEST_F(TrainingRun, ResumeAfterAKillGivesTheSameResult) {
  const std::string cfg =
      Write("c.yaml", "name: killed\nmethod: latent\nlatent_dim: 2\npath: " + Source("paths/path1.yaml") +
                          "\nepisode_time_limit_s: 0.5\nars: {num_directions: 3, "
                          "top_directions: 2, seed: 4}\nmax_iterations: 8\ncheckpoint_every: 2\n");
  ASSERT_EQ(Hrl("train " + cfg + " --out " + Path("full") + " --threads 1 --quiet").status, 0);
  const std::string cmd = "sh -c 'echo $$ > " + Path("pid") + "; exec \"" + HRLQ_HRL_BINARY + "\" train " + cfg +
                          " --out " + Path("killed") + " --threads 1 --quiet' &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  // Wait for a checkpoint past the first iterations, then kill.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool checkpointed = false;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(Path("killed/checkpoint.json")) && fs::exists(Path("killed/progress.csv")) &&
        Lines(Read(Path("killed/progress.csv"))) >= 4) {
      checkpointed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(checkpointed);
  const int pid = std::stoi(Read(Path("pid")));
  ::kill(pid, SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_THAT(Read(Path("killed/manifest.json")), HasSubstr("\"status\": \"running\""));
  const auto r = Hrl("train " + cfg + " --out " + Path("killed") + " --threads 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("resuming at iteration"));
  EXPECT_EQ(ProgressWithoutWallClock(Path("full/progress.csv")), ProgressWithoutWallClock(Path("killed/progress.csv")));
  EXPECT_EQ(Read(Path("full/policy.json")), Read(Path("killed/policy.json")));
  EXPECT_EQ(Read(Path("full/checkpoint.json")), Read(Path("killed/checkpoint.json")));
}

TEST_F(TrainingRun, ExpertPretrainingRuns) {
  TrainingConfig c = Tiny("expert");
  c.task = LearningTask::kExpertPretrain;
  c.path.clear();
  c.expert.episode_steps = 60;
  ThreadExecutor exec(2);
  const RunOptions q = Quiet();
  const RunOutcome o = RunTraining(c, dir_ / "pre", exec, q);
  EXPECT_EQ(o.iterations, 3);
  EXPECT_EQ(o.env_steps, 3 * 6 * 60);  // 2N episodes of 60 steps per iteration (no falls)
  EXPECT_FALSE(fs::exists(dir_ / "pre/eval_trajectory.csv"));
  const HierarchicalPolicy p = LoadPolicy(dir_ / "pre/policy.json");
  EXPECT_EQ(p.method(), PolicyMethod::kExpert);
}

// low_level_mirror: absent from the config text unless set, refused for
// flat and latent, in the pre-trained policy file, and carried by the
// transfer to a high-level run whose config does not mention it.
TEST_F(TrainingRun, AMirroredExpertLowLevelIsPreTrainedAndTransferred) {
  EXPECT_THAT(TrainingConfigText(Tiny("expert")), HasSubstr("low_level_mirror: false\n"));
  auto error = [](const std::string& text) {
    try {
      TrainingConfigFromYaml(LoadYamlString(text, "c.yaml"), "c.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("name: c\npath: p.yaml\nmethod: latent\nlow_level_mirror: true\n"),
              HasSubstr("low_level_mirror: only the expert's low level can be mirrored"));
  EXPECT_THAT(error("name: c\npath: p.yaml\nmethod: expert\nlow_level_mirror: 1\n"), HasSubstr("low_level_mirror"));

  TrainingConfig c = Tiny("expert");
  c.task = LearningTask::kExpertPretrain;
  c.path.clear();
  c.expert.episode_steps = 60;
  c.low_level_mirror = true;
  EXPECT_THAT(TrainingConfigText(c), HasSubstr("low_level_mirror: true"));
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  RunTraining(c, dir_ / "pre", exec, q);
  EXPECT_TRUE(LoadPolicy(dir_ / "pre/policy.json").spec().low_level_mirror);

  TrainingConfig t = Tiny("expert");
  t.init_policy = (dir_ / "pre/policy.json").string();
  t.freeze = {"low_level"};
  RunTraining(t, dir_ / "high", exec, q);
  EXPECT_TRUE(LoadPolicy(dir_ / "high/policy.json").spec().low_level_mirror);
}

// A run's identity (RunIdentity, schema 2) is its config without its name,
// its path by geometry and its initial policy by its bytes: a run under
// another name, or on a copy of its path file under another name, is the
// same run; another geometry is not. A manifest of a later schema is
// another config; one written before the schema (config_hash of a config
// text that lacks the fields added since) still matches its config.
TEST_F(TrainingRun, ARunIsTheSameRunWhateverItAndItsFilesAreCalled) {
  ThreadExecutor exec(1);
  const RunOptions q = Quiet();
  TrainingConfig c = Tiny("flat");
  c.max_iterations = 2;
  RunTraining(c, dir_ / "run", exec, q);
  const std::string manifest = Read(dir_ / "run/manifest.json");
  EXPECT_THAT(manifest, HasSubstr("\"identity_schema\": 2"));
  EXPECT_THAT(manifest, HasSubstr("\"identity\": \"" + ResolveRun(c).identity + "\""));

  TrainingConfig renamed = c;
  renamed.name = "another_name";
  fs::copy_file(c.path, dir_ / "copy_of_path1.yaml");
  renamed.path = (dir_ / "copy_of_path1.yaml").string();
  EXPECT_EQ(ResolveRun(renamed).identity, ResolveRun(c).identity);
  EXPECT_EQ(RunTraining(renamed, dir_ / "run", exec, q).status, RunStatus::kAlreadyFinished);

  TrainingConfig moved = c;
  moved.path = std::string(HRLQ_SOURCE_DIR) + "/paths/path2.yaml";
  EXPECT_NE(ResolveRun(moved).identity, ResolveRun(c).identity);
  EXPECT_THROW(RunTraining(moved, dir_ / "run", exec, q), InputError);

  // Before the schema: a manifest with config_hash only, of a text without
  // the fields written since (every field is written now).
  std::string old_text;
  {
    std::istringstream in(Read(dir_ / "run/config.yaml"));
    for (std::string line; std::getline(in, line);)
      if (line != "stop_at_goal: false" && line != "eval_time_limit_s: 0" && line != "low_level_mirror: false" &&
          line != "high_level_input: pose")
        old_text += line + "\n";
  }
  ASSERT_NE(old_text, Read(dir_ / "run/config.yaml"));
  nlohmann::json m = nlohmann::json::parse(manifest);
  m.erase("identity_schema");
  m.erase("identity");
  m["config_hash"] = FileHashOfText(old_text);
  Write("run/config.yaml", old_text);
  Write("run/manifest.json", m.dump(2));
  EXPECT_EQ(RunTraining(c, dir_ / "run", exec, q).status, RunStatus::kAlreadyFinished);

  m["identity_schema"] = kRunIdentitySchema + 1;
  Write("run/manifest.json", m.dump(2));
  try {
    RunTraining(c, dir_ / "run", exec, q);
    FAIL() << "a manifest of a later identity schema was taken as this run";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("identity schema 3"));
  }
}

}  // namespace
}  // namespace hrlq
