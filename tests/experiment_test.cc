// Experiment files: parsing, grid expansion, setting ids, dependencies and
// every kind of malformed file.
#include "study/experiment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "control/policy_io.h"
#include "core/error.h"

namespace hrlq {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kPath1 = std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml";
const std::string kPath2 = std::string(HRLQ_SOURCE_DIR) + "/paths/path2.yaml";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// A valid experiment: latent on path 1 over a grid, then path 2 from it.
std::string Valid() {
  const std::string text =
      "experiment: test\n"                                                // 1
      "seeds: [1, 2, 3]\n"                                                // 2
      "sweep_seeds: [1, 2]\n"                                             // 3
      "defaults:\n"                                                       // 4
      "  max_iterations: 3\n"                                             // 5
      "  ars: {num_directions: 8, top_directions: 4, step_size: 0.02}\n"  // 6
      "stages:\n"                                                         // 7
      "  - name: latent_path2\n"                                          // 8
      "    method: latent\n"                                              // 9
      "    path: PATH2\n"                                                 // 10
      "    init_from: latent_path1\n"                                     // 11
      "    freeze: [low_level]\n"                                         // 12
      "  - name: latent_path1\n"                                          // 13
      "    method: latent\n"                                              // 14
      "    path: PATH1\n"                                                 // 15
      "    grid:\n"                                                       // 16
      "      latent_dim: [2, 4]\n"                                        // 17
      "      ars.step_size: [0.02, 0.05]\n";                              // 18
  return Replace(Replace(text, "PATH1", kPath1), "PATH2", kPath2);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseExperiment(text, "exp.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Experiment, ParsesStagesSeedsAndOrder) {
  const Experiment e = ParseExperiment(Valid(), "exp.yaml");
  EXPECT_EQ(e.name, "test");
  EXPECT_EQ(e.results_dir, "results/test");
  ASSERT_EQ(e.stages.size(), 2u);
  // latent_path2 comes first in the file but depends on latent_path1.
  EXPECT_EQ(e.order, (std::vector<int>{1, 0}));
  const ExperimentStage& p2 = e.stages[0];
  EXPECT_EQ(p2.init_from, "latent_path1");
  EXPECT_EQ(p2.inherit, (std::vector<std::string>{"latent_dim", "low_level_bias"}));
  EXPECT_EQ(p2.seeds, (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(p2.sweep_seeds, (std::vector<uint64_t>{1, 2}));
  EXPECT_EQ(WinnerSeeds(p2), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(e.Find("latent_path1"), &e.stages[1]);
  EXPECT_EQ(e.Find("nope"), nullptr);
}

TEST(Experiment, GridExpandsInOrderWithStableIds) {
  const Experiment e = ParseExperiment(Valid(), "exp.yaml");
  const StageSettings s = ExpandSettings(e, e.stages[1], nullptr);
  ASSERT_EQ(s.settings.size(), 4u);
  const char* ids[] = {"N8_b4_lr0.02_nu0.03_k2", "N8_b4_lr0.05_nu0.03_k2", "N8_b4_lr0.02_nu0.03_k4",
                       "N8_b4_lr0.05_nu0.03_k4"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.settings[i].id, ids[i]);
    EXPECT_EQ(s.settings[i].index, i);
  }
  EXPECT_EQ(s.settings[1].values,
            (std::vector<std::pair<std::string, std::string>>{{"latent_dim", "2"}, {"ars.step_size", "0.05"}}));
  // Defaults, the stage's fields and the grid all arrive in the config.
  const TrainingConfig& c = s.settings[3].config;
  EXPECT_EQ(c.latent_dim, 4);
  EXPECT_EQ(c.ars.step_size, 0.05);
  EXPECT_EQ(c.ars.num_directions, 8);
  EXPECT_EQ(c.max_iterations, 3);
  EXPECT_EQ(c.path, kPath1);
  EXPECT_TRUE(s.skipped.empty());
}

TEST(Experiment, DependentStageInheritsTheWinnersLatentDim) {
  const Experiment e = ParseExperiment(Valid(), "exp.yaml");
  const StageSettings p1 = ExpandSettings(e, e.stages[1], nullptr);
  const StageSettings p2 = ExpandSettings(e, e.stages[0], &p1.settings[0].config);  // k = 2
  ASSERT_EQ(p2.settings.size(), 1u);
  EXPECT_EQ(p2.settings[0].config.latent_dim, 2);
  EXPECT_EQ(p2.settings[0].id, "N8_b4_lr0.02_nu0.03_k2");
  // Its runs start from the winner's policy of the same seed.
  const TrainingConfig run = RunConfig(e, e.stages[0], p2.settings[0], 3, "out", p1.settings[0].id);
  EXPECT_EQ(run.ars.seed, 3u);
  EXPECT_EQ(run.name, "test/latent_path2/N8_b4_lr0.02_nu0.03_k2/seed3");
  EXPECT_EQ(run.init_policy, "out/latent_path1/N8_b4_lr0.02_nu0.03_k2/seed3/policy.json");
  EXPECT_EQ(run.freeze, (std::vector<std::string>{"low_level"}));
  EXPECT_EQ(RunDir("out", "latent_path2", "X", 3), "out/latent_path2/X/seed3");
}

// A hand-written init_policy with "{seed}" names each seed's own file: the
// runs get their seed's, and every seed's file must load (the one missing is
// named).
TEST(Experiment, AnInitPolicyPatternNamesEachSeedsFile) {
  EXPECT_EQ(InitPolicyForSeed("r/seed{seed}/p{seed}.json", 12), "r/seed12/p12.json");
  EXPECT_EQ(InitPolicyForSeed("r/policy.json", 12), "r/policy.json");
  const std::string dir = ::testing::TempDir() + "init_pattern";
  std::filesystem::remove_all(dir);  // seed 2's file from an earlier run
  std::filesystem::create_directories(dir + "/seed1");
  std::filesystem::create_directories(dir + "/seed2");
  PolicySpec spec;
  spec.method = PolicyMethod::kExpert;
  SavePolicy(HierarchicalPolicy(spec), dir + "/seed1/policy.json");
  const std::string text =
      "experiment: t\nseeds: [1, 2]\nstages:\n  - name: e\n    method: expert\n    path: " + kPath1 +
      "\n    max_iterations: 1\n    init_policy: " + dir + "/seed{seed}/policy.json\n    freeze: [low_level]\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("stages[0].init_policy: policy file: " + dir + "/seed2/policy.json"));
  SavePolicy(HierarchicalPolicy(spec), dir + "/seed2/policy.json");
  const Experiment e = ParseExperiment(text, "exp.yaml");
  const StageSettings s = ExpandSettings(e, e.stages[0], nullptr);
  for (uint64_t seed : {1, 2})
    EXPECT_EQ(RunConfig(e, e.stages[0], s.settings[0], seed, "out", "").init_policy,
              dir + "/seed" + std::to_string(seed) + "/policy.json");
}

TEST(Experiment, SettingIdsForOtherAxes) {
  TrainingConfig c;
  c.method = PolicyMethod::kFlat;
  c.ars.num_directions = 16;
  c.ars.top_directions = 8;
  EXPECT_EQ(SettingId(c, {}), "N16_b8_lr0.02_nu0.03");
  c.ars.use_top_directions = false;  // b = N
  EXPECT_EQ(SettingId(c, {"ars.use_top_directions"}), "N16_b16_lr0.02_nu0.03");
  c.ars.version = ArsVersion::kV1;
  c.episode_time_limit_s = 2.5;
  EXPECT_EQ(SettingId(c, {"ars.version", "episode_time_limit_s"}),
            "N16_b16_lr0.02_nu0.03_versionV1_episode-time-limit-s2.5");
}

TEST(Experiment, InvalidGridSettingsCanBeSkipped) {
  const std::string base = "experiment: t\nseeds: [1]\nstages:\n  - name: s\n    method: flat\n    path: " + kPath1 +
                           "\n    grid:\n      ars.num_directions: [2, 8]\n      ars.top_directions: [4]\n";
  EXPECT_THAT(ErrorOf(base), StartsWith("exp.yaml:7: stages[0].grid: setting ars.num_directions=2, "
                                        "ars.top_directions=4: ars.top_directions: must be in [1, num_directions"));
  const Experiment e = ParseExperiment(base + "    skip_invalid_settings: true\n", "exp.yaml");
  const StageSettings s = ExpandSettings(e, e.stages[0], nullptr);
  ASSERT_EQ(s.settings.size(), 1u);
  EXPECT_EQ(s.settings[0].id, "N8_b4_lr0.02_nu0.03");
  EXPECT_EQ(s.settings[0].index, 1);  // its place in the grid, for tie-breaks
  ASSERT_EQ(s.skipped.size(), 1u);
  EXPECT_EQ(s.skipped[0].values, "ars.num_directions=2, ars.top_directions=4");
}

TEST(Experiment, MalformedFilesGiveOneLineNamingFileLineAndField) {
  const std::string top = "experiment: t\nseeds: [1, 2]\n";
  const std::string head = top + "stages:\n";                                               // lines 1-3
  const std::string flat = "  - name: flat\n    method: flat\n    path: " + kPath1 + "\n";  // lines 4-6
  struct Case {
    std::string name, text, expect;
  } cases[] = {
      {"unknown top-level field", "experimant: t\nseeds: [1, 2]\nstages:\n" + flat,
       "exp.yaml:1: experimant: unknown field"},
      {"unknown default field", top + "defaults: {ars: {num_directionz: 3}}\nstages:\n" + flat,
       "exp.yaml:3: defaults.ars.num_directionz: unknown field"},
      {"unknown stage field", head + flat + "    max_iteration: 3\n",
       "exp.yaml:7: stages[0].max_iteration: unknown field"},
      {"repeated field", head + flat + "    max_iterations: 3\n    max_iterations: 4\n",
       "exp.yaml:8: stages[0].max_iterations: repeated field (first on line 7)"},
      {"bad type", head + flat + "    max_iterations: lots\n",
       "exp.yaml:7: stages[0].max_iterations: expected an integer, got 'lots'"},
      {"unknown init_from", head + flat + "    init_from: nowhere\n",
       "exp.yaml:7: stages[0].init_from: unknown stage 'nowhere' (stages: flat)"},
      {"cycle",
       head + "  - name: a\n    method: latent\n    path: " + kPath1 + "\n    init_from: b\n    freeze: [low_level]\n" +
           "  - name: b\n    method: latent\n    path: " + kPath1 + "\n    init_from: a\n",
       "exp.yaml:12: stages[1].init_from: dependency cycle: a -> b -> a"},
      {"missing path file", head + "  - name: flat\n    method: flat\n    path: /nonexistent/p.yaml\n",
       "exp.yaml:6: stages[0].path: path file: /nonexistent/p.yaml: cannot open file"},
      {"b > N without grid", head + flat + "    ars: {num_directions: 2, top_directions: 4}\n",
       "exp.yaml:7: stages[0].ars.top_directions: must be in [1, num_directions = 2], got 4"},
      {"empty seeds", head + flat + "    seeds: []\n", "exp.yaml:7: stages[0].seeds: must not be empty"},
      {"no seeds", "experiment: t\nstages:\n" + flat.substr(0, flat.size()), "exp.yaml:3: stages[0].seeds: no seeds"},
      {"duplicate seed", head + flat + "    seeds: [1, 1]\n", "exp.yaml:7: stages[0].seeds[1]: seed 1 is listed twice"},
      {"negative seed", head + flat + "    sweep_seeds: [-1]\n",
       "exp.yaml:7: stages[0].sweep_seeds[0]: expected a non-negative integer seed"},
      {"duplicate stage names", head + flat + flat,
       "exp.yaml:7: stages[1].name: duplicate stage name 'flat' (also stages[0], line 4)"},
      {"unknown grid axis", head + flat + "    grid: {ars.num_dirs: [1, 2]}\n",
       "exp.yaml:7: stages[0].grid.ars.num_dirs: not a TrainingConfig field"},
      {"bad grid value", head + flat + "    grid:\n      ars.num_directions: [8, many]\n",
       "exp.yaml:8: stages[0].grid.ars.num_directions[1]: expected an integer, got 'many'"},
      {"repeated grid value", head + flat + "    grid:\n      ars.step_size: [0.1, 0.1]\n",
       "exp.yaml:8: stages[0].grid.ars.step_size[1]: value 0.1 is listed twice"},
      {"grid axis also set", head + flat + "    ars: {step_size: 0.1}\n    grid: {ars.step_size: [0.2]}\n",
       "exp.yaml:8: stages[0].grid.ars.step_size: also set in the stage"},
      {"seed set by hand", head + flat + "    ars: {seed: 4}\n",
       "exp.yaml:7: stages[0].ars.seed: set by hrl batch for every run"},
      {"run name set by hand", "experiment: t\nseeds: [1]\ndefaults: {name: x}\nstages:\n" + flat,
       "exp.yaml:3: defaults.name: set by hrl batch"},
      {"bad experiment name", "experiment: a/b\nseeds: [1]\nstages:\n" + flat,
       "exp.yaml:1: experiment: 'a/b' must be a folder name"},
      {"no stages", "experiment: t\nseeds: [1]\n", "exp.yaml:1: stages: required"},
      {"yaml syntax", "experiment: t\nseeds: [1\n", "exp.yaml:3: YAML syntax error"},
      {"bad rule", head + flat + "    select: {by: luck}\n",
       "exp.yaml:7: stages[0].select.by: unknown value 'luck' (expected one of: final_eval_return, "
       "area_under_curve, steps_to_success)"},
      {"selection without evaluations",
       head + flat + "    ars: {eval_episodes: 0}\n    grid: {ars.step_size: [0.1, 0.2]}\n",
       "exp.yaml:8: stages[0].ars.eval_episodes: setting N16_b8_lr0.1_nu0.03: selection by "
       "final_eval_return needs "
       "evaluations"},
      {"dependency lacks the seed",
       head + "  - name: a\n    method: latent\n    path: " + kPath1 + "\n    seeds: [1]\n" +
           "  - name: b\n    method: latent\n    path: " + kPath1 + "\n    init_from: a\n",
       "exp.yaml:11: stages[1].init_from: seed 2 has no run in a"},
      {"latent_dim not inherited",
       head + "  - name: a\n    method: latent\n    path: " + kPath1 + "\n    grid: {latent_dim: [2, 4]}\n" +
           "  - name: b\n    method: latent\n    path: " + kPath1 + "\n    init_from: a\n    inherit: []\n",
       "exp.yaml:11: stages[1].init_from: the low level of a (setting N16_b8_lr0.02_nu0.03_k2) "
       "cannot be reused by "
       "setting N16_b8_lr0.02_nu0.03_k4: results/t/a/N16_b8_lr0.02_nu0.03_k2/seed1/policy.json: "
       "dimensions.command_dim: the new policy has 4, the transferred low level 2"},
      {"init_policy with init_from",
       head + flat + "  - name: b\n    method: latent\n    path: " + kPath1 +
           "\n    init_from: flat\n    init_policy: x\n",
       "exp.yaml:11: stages[1].init_policy: set by hrl batch from init_from"},
      {"missing init_policy file",
       head + "  - name: a\n    method: latent\n    path: " + kPath1 + "\n    init_policy: /nonexistent/policy.json\n",
       "exp.yaml:7: stages[0].init_policy: policy file: /nonexistent/policy.json"},
      {"flat from a policy",
       head + flat + "  - name: b\n    method: flat\n    path: " + kPath1 + "\n    init_from: flat\n",
       "exp.yaml:7: stages[1].init_policy: a flat policy has no low level to transfer"},
      {"repeated field", head + flat + "    method: latent\n",
       "exp.yaml:7: stages[0].method: repeated field (first on line 5)"},
      {"init_from over a default init_policy",
       top + "defaults: {init_policy: p.json}\nstages:\n" + flat +
           "  - name: b\n    method: latent\n    path: " + kPath1 + "\n    init_from: flat\n",
       "exp.yaml:11: stages[1].init_from: would replace defaults.init_policy (line 3)"},
      {"self dependency", head + "  - name: a\n    method: latent\n    path: " + kPath1 + "\n    init_from: a\n",
       "exp.yaml:7: stages[0].init_from: dependency cycle: a -> a"},
      {"inherit_from without inherit",
       head + flat + "  - name: b\n    method: flat\n    path: " + kPath1 + "\n    inherit_from: flat\n",
       "exp.yaml:10: stages[1].inherit_from: needs inherit"},
      {"inherit without a source", head + flat + "    inherit: [latent_dim]\n",
       "exp.yaml:7: stages[0].inherit: needs init_from or inherit_from"},
  };
  for (const auto& c : cases) {
    const std::string err = ErrorOf(c.text);
    EXPECT_THAT(err, StartsWith(c.expect)) << c.name << "\n" << c.text;
    EXPECT_EQ(err.find('\n'), std::string::npos) << c.name;
  }
}

TEST(Experiment, StageSelectOverridesTheDefaultRule) {
  const Experiment e = ParseExperiment(
      "experiment: t\nseeds: [1]\nselect: {by: area_under_curve, last_evals: 3}\nstages:\n"
      "  - name: a\n    method: flat\n    path: " +
          kPath1 +
          "\n    select: {by: steps_to_success}\n"
          "  - name: b\n    method: flat\n    path: " +
          kPath1 + "\n",
      "exp.yaml");
  EXPECT_EQ(e.stages[0].select.by, SelectionMetric::kStepsToSuccess);
  EXPECT_EQ(e.stages[0].select.last_evals, 3);
  EXPECT_EQ(e.stages[1].select.by, SelectionMetric::kAreaUnderCurve);
}

TEST(Experiment, ShippedExperimentsAreValid) {
  // Relative paths in the shipped files are relative to the repository root.
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(HRLQ_SOURCE_DIR);
  const std::vector<std::pair<const char*, size_t>> files = {
      {"bench/experiments/paper.yaml", 10}, {"bench/experiments/smoke.yaml", 7}, {"bench/experiments/quick.yaml", 10}};
  for (const auto& [f, stages] : files) {
    EXPECT_NO_THROW({
      const Experiment e = LoadExperiment(f);
      EXPECT_EQ(e.stages.size(), stages) << f;
      EXPECT_EQ(e.Find("latent_path2")->init_from, "latent_path1") << f;
      EXPECT_EQ(e.Find("expert_path2")->init_from, "expert_pretrain") << f;
    }) << f;
  }
  // Every other shipped file too (the studies): each is checked in full,
  // including the policy files a stage reuses, which must be committed.
  size_t others = 0;
  for (const auto& entry : std::filesystem::directory_iterator("bench/experiments")) {
    const std::string f = entry.path().string();
    if (entry.path().extension() != ".yaml" ||
        std::any_of(files.begin(), files.end(), [&](const auto& fs) { return f == fs.first; }))
      continue;
    EXPECT_NO_THROW(LoadExperiment(f)) << f;
    ++others;
  }
  EXPECT_GE(others, 1u);  // study_stall.yaml at least
  std::filesystem::current_path(cwd);
}

}  // namespace
}  // namespace hrlq
