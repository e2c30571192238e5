// What a new user's first study needs of `hrl`, run as the user would: a run
// named after its config file, --seed; curves, comparisons and a batch that
// read `hrl train` run folders; a path drawn alone; unique default labels;
// what eval and policy show say.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using hrlq::testing::HrlRun;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

const std::string kPath1 = std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml";

class FirstStudy : public hrlq::testing::CliTest {
 protected:
  // A tiny config (1 s episodes, N = 1): `extra` is more YAML lines.
  std::string Config(const std::string& file, const std::string& method, const std::string& extra = "") const {
    return Write(file, "method: " + method + "\npath: " + kPath1 +
                           "\nepisode_time_limit_s: 0.5\nmax_iterations: 2\ncheckpoint_every: 1\n"
                           "ars: {num_directions: 1, top_directions: 1}\n" +
                           extra);
  }
  HrlRun Here(const std::string& args) const { return Hrl(args, dir_.string()); }
};

TEST_F(FirstStudy, ARunIsNamedAfterItsConfigFileAndSeedsGoToTheirOwnFolders) {
  Config("flat_a.yaml", "flat");
  Config("flat_b.yaml", "flat");
  const HrlRun a = Here("train flat_a.yaml --quiet");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_THAT(a.out, StartsWith("results/train/flat_a: finished"));
  // A second config in the same folder is another run, not "another config".
  const HrlRun b = Here("train flat_b.yaml --quiet");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_TRUE(fs::exists(dir_ / "results/train/flat_b/policy.json"));
  EXPECT_THAT(Read(dir_ / "results/train/flat_a/config.yaml"), HasSubstr("name: flat_a\n"));
  // --seed: the run's root seed, in a folder of its own.
  const HrlRun s = Here("train flat_a.yaml --seed 7 --quiet");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_THAT(Read(dir_ / "results/train/flat_a_seed7/config.yaml"), HasSubstr("  seed: 7\n"));
  EXPECT_NE(Read(dir_ / "results/train/flat_a_seed7/progress.csv"), Read(dir_ / "results/train/flat_a/progress.csv"));
  // A name given in the file wins; a bad seed is refused like every seed.
  Config("named.yaml", "flat", "name: mine\n");
  ASSERT_EQ(Here("train named.yaml --quiet").status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "results/train/mine/policy.json"));
  const HrlRun bad = Here("train flat_a.yaml --seed -1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("--seed"));
}

TEST_F(FirstStudy, CurvesAndCompareReadTrainRunFolders) {
  Config("flat.yaml", "flat");
  Config("latent.yaml", "latent", "latent_dim: 2\n");
  ASSERT_EQ(Here("train flat.yaml --quiet").status, 0);
  ASSERT_EQ(Here("train flat.yaml --seed 2 --quiet").status, 0);
  ASSERT_EQ(Here("train latent.yaml --quiet").status, 0);
  // One run, several, and labels that group seeds into one series.
  HrlRun r = Here("figure curves --run results/train/flat --out one.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // the path is found where the run recorded it: a goal line, no warning
  r = Here(
      "figure curves --run results/train/flat --run results/train/flat_seed2 --run results/train/latent "
      "--label flat --label flat --label latent --out labelled.png");
  ASSERT_EQ(r.status, 0) << r.err;
  r = Here("figure curves --results results/train --out all.png");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"one.png", "labelled.png", "all.png"}) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  // A label that mixes paths or repeats a seed is refused.
  r = Here("figure curves --run results/train/flat --run results/train/flat --label x --label x --out never.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("seed 1 twice"));
  r = Here("figure curves --run results/train/flat --label a --label b --out never.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("2 labels for 1 run folders"));
  EXPECT_FALSE(fs::exists(dir_ / "never.png"));
  // compare: run folders, aggregated as hrl batch would.
  r = Here("compare results/train results/train");
  EXPECT_THAT(r.out, HasSubstr("flat"));
  EXPECT_THAT(r.out, HasSubstr("latent"));
  EXPECT_NE(r.status, 2) << r.err;
}

TEST_F(FirstStudy, TheGoalLineComesFromTheRunsRecordedPathOrAWarningSaysWhyNot) {
  const std::string path = Write("my_path.yaml", Read(kPath1));
  Write("run.yaml",
        "method: flat\npath: " + path +
            "\nepisode_time_limit_s: 0.5\nmax_iterations: 1\nars: {num_directions: 1, top_directions: 1}\n");
  ASSERT_EQ(Here("train run.yaml --quiet").status, 0);
  // From another folder, with no paths/ there: the recorded path is found.
  fs::create_directories(dir_ / "elsewhere");
  HrlRun r = Hrl("figure curves --run ../results/train/run --out c.png", (dir_ / "elsewhere").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // The path file gone: still a figure, and a warning naming the file.
  fs::remove(path);
  r = Hrl("figure curves --run ../results/train/run --out d.png", (dir_ / "elsewhere").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no goal line on panel"));
  EXPECT_THAT(r.err, HasSubstr(path));
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere/d.png"));
}

TEST_F(FirstStudy, ABatchAdoptsAFinishedTrainRunOfItsConfig) {
  // The run a user trained by hand first: the stage's config (seed 1), its own name.
  Config("mine.yaml", "flat");
  ASSERT_EQ(Here("train mine.yaml --quiet").status, 0);
  Write("exp.yaml",
        "experiment: e\nseeds: [1, 2]\ndefaults: {episode_time_limit_s: 0.5, max_iterations: 2, "
        "checkpoint_every: 1, ars: {num_directions: 1, top_directions: 1}}\nstages:\n"
        "  - name: flat\n    method: flat\n    path: " +
            kPath1 + "\n");
  const HrlRun dry = Here("batch exp.yaml --dry-run --adopt results/train");
  ASSERT_EQ(dry.status, 0) << dry.err;
  EXPECT_THAT(dry.out, HasSubstr("seed1  to do (adopts the finished run results/train/mine)"));
  EXPECT_THAT(dry.out, Not(HasSubstr("seed2  to do (adopts")));
  const HrlRun run = Here("batch exp.yaml --adopt results/train");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("adopted the finished run results/train/mine"));
  EXPECT_THAT(run.out, HasSubstr("[batch] 1 runs trained, 1 already finished"));
  const fs::path adopted = dir_ / "results/e/flat/N1_b1_lr0.02_nu0.03/seed1";
  EXPECT_EQ(Read(adopted / "policy.json"), Read(dir_ / "results/train/mine/policy.json"));
  EXPECT_EQ(Read(adopted / "progress.csv"), Read(dir_ / "results/train/mine/progress.csv"));
  EXPECT_THAT(Read(adopted / "manifest.json"), HasSubstr("\"adopted_from\": \"results/train/mine\""));
  // The batch's own run of it would be the same: trained again elsewhere, equal.
  const HrlRun fresh = Here("batch exp.yaml --results fresh --quiet");
  ASSERT_EQ(fresh.status, 0) << fresh.err;
  EXPECT_EQ(Read(dir_ / "fresh/flat/N1_b1_lr0.02_nu0.03/seed1/policy.json"), Read(adopted / "policy.json"));
  // A run of another config is not adopted.
  Write("other.yaml",
        "method: flat\npath: " + kPath1 +
            "\nepisode_time_limit_s: 0.5\nmax_iterations: 3\nars: {num_directions: 1, top_directions: 1}\n");
  ASSERT_EQ(Here("train other.yaml --quiet").status, 0);
  const HrlRun dry2 = Here("batch exp.yaml --dry-run --results other_results --adopt results/train/other");
  EXPECT_THAT(dry2.out, Not(HasSubstr("adopts")));
}

TEST_F(FirstStudy, APathIsDrawnAloneAndDefaultLabelsAreUnique) {
  HrlRun r = Here("figure path --panel " + kPath1 + " --out path.png");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "path.png"));
  // Two runs' seed1 folders: labelled apart by their parents.
  Config("a.yaml", "flat");
  ASSERT_EQ(Here("train a.yaml --quiet --out runs/a/seed1").status, 0);
  ASSERT_EQ(Here("train a.yaml --quiet --out runs/b/seed1").status, 0);
  r = Here("figure path --panel " + kPath1 + "=runs/a/seed1,runs/b/seed1 --out two.png");
  ASSERT_EQ(r.status, 0) << r.err;
  r = Here("figure path --panel =x --out never.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("is not PATH_FILE[=ITEM[,ITEM...]]"));
}

TEST_F(FirstStudy, EvalSaysWhenItsEpisodesAreIdenticalAndPolicyShowPrintsEveryPmtgSetting) {
  ASSERT_EQ(Here("policy init --method latent --out p.json").status, 0);
  HrlRun r = Here("eval --policy p.json --path " + kPath1 + " --episodes 2 --time-limit 0.3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("no sensor noise in this simulation: the 2 episodes are identical, whatever --seed"));
  r = Here("eval --policy p.json --path " + kPath1 + " --episodes 1 --time-limit 0.3");
  EXPECT_THAT(r.out, Not(HasSubstr("identical")));
  Write("noisy.yaml", "sensors: {noise_rpy_rad: 0.01}\n");
  r = Here("eval --policy p.json --path " + kPath1 + " --episodes 2 --time-limit 0.3 --sim-config noisy.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("identical")));
  EXPECT_THAT(Here("eval --help").out, HasSubstr("every episode is the same whatever the seed"));
  r = Here("policy show p.json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("  pmtg: generator tg_simple, control_period_s "));
  EXPECT_THAT(r.out, HasSubstr(", filter_cutoff_hz 3,"));
  // A per-leg policy (no generator in its file) shows its per-leg settings,
  // frequency_coupling among them.
  r = Here("policy show " + std::string(HRLQ_SOURCE_DIR) +
           "/results/reference/quick/latent_path1/N8_b4_lr0.015_nu0.03_k4/seed1/policy.json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("  pmtg: generator per_leg, control_period_s "));
  EXPECT_THAT(r.out, HasSubstr("frequency_coupling 1"));
}

}  // namespace
