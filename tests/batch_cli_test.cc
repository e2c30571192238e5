// Runs the real `hrl batch`: input errors (exit status 2, one line, nothing
// run or written), the dry run of the shipped smoke experiment, and a tiny
// experiment end to end, twice: the second run trains nothing and writes the
// same curves.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using hrlq::testing::HrlRun;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class BatchCli : public hrlq::testing::CliTest {
 protected:
  // Runs hrl from the repository root: the shipped experiments' paths are
  // relative to it.
  HrlRun HrlAtRoot(const std::string& args) const { return Hrl(args, HRLQ_SOURCE_DIR); }
  std::string Results() const { return Path("results"); }
};

const std::string kPath1 = std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml";
const std::string kPath2 = std::string(HRLQ_SOURCE_DIR) + "/paths/path2.yaml";

TEST_F(BatchCli, MalformedFilesExitWith2AndOneLineAndRunNothing) {
  const std::string head = "experiment: bad\nseeds: [1, 2]\nstages:\n";
  const std::string stage = "  - name: s\n    method: flat\n    path: " + kPath1 + "\n";
  struct Case {
    std::string name, text, expect;
  } cases[] = {
      {"unknown.yaml", head + stage + "    ars: {num_directionz: 4}\n",
       ":7: stages[0].ars.num_directionz: unknown field"},
      {"bN.yaml", head + stage + "    grid:\n      ars.num_directions: [4, 8]\n      ars.top_directions: [8]\n",
       ":7: stages[0].grid: setting ars.num_directions=4, ars.top_directions=8: "
       "ars.top_directions: must be in"},
      {"path.yaml", head + "  - name: s\n    method: flat\n    path: " + (dir_ / "nope.yaml").string() + "\n",
       ":6: stages[0].path: path file: "},
  };
  for (const auto& c : cases) {
    const std::string file = Write(c.name, c.text);
    const HrlRun r = Hrl("batch '" + file + "' --results '" + Results() + "'");
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << c.name << ": " << r.err;
    EXPECT_THAT(r.err, StartsWith("hrl: error: " + file + c.expect)) << c.name;
    EXPECT_EQ(r.out, "") << c.name;
    EXPECT_FALSE(fs::exists(Results())) << c.name;
  }
  const HrlRun missing = Hrl("batch '" + (dir_ / "absent.yaml").string() + "'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(Lines(missing.err), 1) << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("absent.yaml: cannot open file"));
  const HrlRun only = HrlAtRoot("batch bench/experiments/smoke.yaml --only nosuchstage --results '" + Results() + "'");
  EXPECT_EQ(only.status, 2);
  EXPECT_EQ(Lines(only.err), 1) << only.err;
  EXPECT_THAT(only.err, StartsWith("hrl: error: --only: unknown stage 'nosuchstage'"));
  const HrlRun both = HrlAtRoot("batch bench/experiments/smoke.yaml --dry-run --aggregate-only");
  EXPECT_EQ(both.status, 2);
  EXPECT_EQ(Lines(both.err), 1) << both.err;
}

TEST_F(BatchCli, DryRunOfTheSmokeExperiment) {
  const HrlRun r = HrlAtRoot("batch bench/experiments/smoke.yaml --dry-run --results '" + Results() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, StartsWith("experiment smoke (bench/experiments/smoke.yaml) -> " + Results() + "\n"));
  EXPECT_THAT(r.out, HasSubstr("stage latent_path1: latent on path paths/path1.yaml; 2 settings compared"));
  EXPECT_THAT(r.out, HasSubstr("total: 15 runs: 0 done, 0 partial, 15 to do\n"));
  EXPECT_FALSE(fs::exists(Results()));
}

// Everything a run checks about the low level it reuses (method, shapes, bias,
// PMTG settings, mirror) is checked when the experiment is loaded: the dry
// run and the batch refuse the stage before any run, with the run's own
// message, and write nothing.
TEST_F(BatchCli, DryRunRefusesEveryTransferTheRunWouldRefuse) {
  ASSERT_EQ(Hrl("policy init --method latent --out '" + Path("latent.json") + "'").status, 0);
  ASSERT_EQ(Hrl("policy init --method expert --out '" + Path("expert.json") + "'").status, 0);
  const std::string latent = Path("latent.json"), expert = Path("expert.json");
  struct Case {
    std::string name, fields, policy, expect;  // fields: YAML flow-map entries
  } cases[] = {
      {"pmtg", "method: latent, pmtg: {generator: tg_simple, filter_order: 2}", latent,
       "pmtg.filter_order: the new policy has 2, the transferred low level 1"},
      {"latent_dim", "method: latent, latent_dim: 2", latent, "dimensions.command_dim: the new policy has 2"},
      {"method", "method: expert", latent, "method: the new policy has expert, the transferred low level latent"},
      {"bias", "method: latent, low_level_bias: true", latent, "low_level.bias: the new policy has a bias"},
      {"mirror", "method: expert, low_level_mirror: true", expert, "low_level_mirror: the new policy has a mirrored"},
  };
  for (const auto& c : cases) {
    const std::string common = "{" + c.fields + ", path: " + kPath1 + ", init_policy: " + c.policy +
                               ", max_iterations: 1, ars: {num_directions: 1, top_directions: 1}}";
    // The run's message.
    const std::string config = Write(c.name + "_train.yaml", "{name: t, " + common.substr(1) + "\n");
    const HrlRun run = Hrl("train '" + config + "' --out '" + Path(c.name + "_run") + "' --quiet");
    ASSERT_EQ(run.status, 2) << c.name << ": " << run.err;
    ASSERT_THAT(run.err, StartsWith("hrl: error: " + c.policy + ": " + c.expect)) << c.name;
    const std::string message = run.err.substr(std::string("hrl: error: ").size());
    EXPECT_FALSE(fs::exists(Path(c.name + "_run"))) << c.name;
    // The same stage in an experiment: refused by the dry run and the batch.
    const std::string exp =
        Write(c.name + ".yaml", "experiment: x\nseeds: [1]\ndefaults: " + common + "\nstages:\n  - name: s\n");
    for (const std::string flag : {" --dry-run", ""}) {
      const HrlRun r = Hrl("batch '" + exp + "' --results '" + Results() + "'" + flag);
      EXPECT_EQ(r.status, 2) << c.name << flag << ": " << r.err;
      EXPECT_EQ(Lines(r.err), 1) << r.err;
      EXPECT_THAT(r.err, StartsWith("hrl: error: " + exp + ":3: stages[0].init_policy: ")) << c.name << flag;
      EXPECT_THAT(r.err, HasSubstr(message)) << c.name << flag;
      EXPECT_EQ(r.out, "") << c.name << flag;
      EXPECT_FALSE(fs::exists(Results())) << c.name << flag;
    }
  }
  // A low level from another stage (init_from), not trained yet: its PMTG is
  // the stage's, and the planned policy file is named as the run would name it.
  const std::string exp = Write("init_from.yaml",
                                "experiment: x\nseeds: [1]\n"
                                "defaults: {max_iterations: 1, ars: {num_directions: 1, "
                                "top_directions: 1}}\nstages:\n"
                                "  - name: a\n    method: latent\n    path: " +
                                    kPath1 + "\n  - name: b\n    method: latent\n    path: " + kPath1 +
                                    "\n    init_from: a\n    pmtg: {generator: tg_simple, filter_order: 2}\n");
  const HrlRun dry = Hrl("batch '" + exp + "' --dry-run", dir_.string());
  EXPECT_EQ(dry.status, 2) << dry.err;
  EXPECT_THAT(dry.err, StartsWith("hrl: error: " + exp + ":11: stages[1].init_from: the low level of a"));
  // The run of b, given the policy file a's run will write (a zero one here).
  const std::string planned = "results/x/a/N1_b1_lr0.02_nu0.03_k4/seed1/policy.json";
  EXPECT_THAT(dry.err, HasSubstr(planned + ": pmtg.filter_order: the new policy has 2"));
  fs::create_directories(dir_ / fs::path(planned).parent_path());
  ASSERT_EQ(Hrl("policy init --method latent --out " + planned, dir_.string()).status, 0);
  Write("b.yaml", "name: b\nmethod: latent\npath: " + kPath1 + "\ninit_policy: " + planned +
                      "\npmtg: {generator: tg_simple, filter_order: 2}\nmax_iterations: 1\n");
  const HrlRun run = Hrl("train b.yaml --out b_run --quiet", dir_.string());
  ASSERT_EQ(run.status, 2) << run.err;
  EXPECT_THAT(dry.err, HasSubstr(run.err.substr(std::string("hrl: error: ").size(), run.err.size() - 13)));
}

TEST_F(BatchCli, TinyExperimentEndToEndAndAgain) {
  std::string text = R"(experiment: tiny
seeds: [1, 2]
sweep_seeds: [1]
defaults:
  episode_time_limit_s: 0.5
  max_iterations: 2
  checkpoint_every: 1
  latent_dim: 2
  ars: {num_directions: 1, top_directions: 1}
stages:
  - name: p1
    method: latent
    path: PATH1
    grid: {ars.step_size: [0.02, 0.05]}
  - name: p2
    method: latent
    path: PATH2
    init_from: p1
    freeze: [low_level]
)";
  text.replace(text.find("PATH1"), 5, kPath1);
  text.replace(text.find("PATH2"), 5, kPath2);
  const std::string file = Write("tiny.yaml", text);
  const std::string args = "batch '" + file + "' --results '" + Results() + "' --threads 2";
  const HrlRun first = Hrl(args + " --quiet");
  ASSERT_EQ(first.status, 0) << first.err << first.out;
  EXPECT_EQ(first.err, "");
  EXPECT_THAT(first.out, HasSubstr("[batch] 5 runs trained, 0 already finished\n"));
  EXPECT_EQ(first.out.find("iter "), std::string::npos) << "--quiet prints no iteration lines";
  const fs::path res = Results();
  for (const char* f : {"p1/selection.json", "p1/selection.md", "p2/selection.json", "curves_path1.csv",
                        "curves_path2.csv", "summary.csv", "ratios.csv", "summary.md"})
    EXPECT_TRUE(fs::exists(res / f)) << f;
  const std::string winner = Read(res / "p1/selection.json");
  const std::string curves1 = Read(res / "curves_path1.csv"), curves2 = Read(res / "curves_path2.csv");
  EXPECT_THAT(
      curves2,
      StartsWith("method,stage,env_steps,mean_eval_return,se_eval_return,mean_eval_progress,n_seeds,n_held_at_goal\n"
                 "latent,p2,"));
  // Path 2 starts from path 1's policies of the same seed.
  bool found = false;
  for (const auto& d : fs::directory_iterator(res / "p2"))
    if (d.is_directory()) {
      EXPECT_THAT(Read(d.path() / "seed2/config.yaml"), HasSubstr("/p1/"));
      found = true;
    }
  EXPECT_TRUE(found);
  const std::string manifest = Read(res / "p1/N1_b1_lr0.02_nu0.03_k2/seed1/manifest.json");

  const HrlRun second = Hrl(args);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_THAT(second.out, HasSubstr("[batch] 0 runs trained, 5 already finished\n"));
  EXPECT_EQ(Read(res / "curves_path1.csv"), curves1);
  EXPECT_EQ(Read(res / "curves_path2.csv"), curves2);
  EXPECT_EQ(Read(res / "p1/selection.json"), winner);
  EXPECT_EQ(Read(res / "p1/N1_b1_lr0.02_nu0.03_k2/seed1/manifest.json"), manifest);

  const HrlRun dry = Hrl(args + " --dry-run");
  EXPECT_THAT(dry.out, HasSubstr("total: 5 runs: 5 done, 0 partial, 0 to do\n"));

  // A longer budget for the last stage continues its runs; the others stay.
  std::string longer = text;
  longer.replace(longer.find("    freeze: [low_level]\n"), 24, "    freeze: [low_level]\n    max_iterations: 3\n");
  Write("tiny.yaml", longer);
  const HrlRun third = Hrl(args + " --quiet");
  ASSERT_EQ(third.status, 0) << third.err << third.out;
  EXPECT_THAT(third.out, HasSubstr("[batch] 2 runs trained, 3 already finished\n"));
  EXPECT_EQ(Read(res / "curves_path1.csv"), curves1);
  for (const auto& d : fs::directory_iterator(res / "p2")) {
    if (d.is_directory()) {
      EXPECT_EQ(Lines(Read(d.path() / "seed1/progress.csv")), 4) << "header + 3 iterations";
    }
  }
}

}  // namespace
