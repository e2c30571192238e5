// make reproduce-all: the smoke scale's experiment file covers every stage of
// the quick one (and reuses smoke.yaml's runs), and the pipeline's helper
// script (bench/pipeline/pipeline.sh) finds the runs a figure uses, keeps the
// training's stamp when nothing changed, and writes the index page. The
// pipeline itself is not run here (minutes; README.md gives its wall time).
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "learn/training_config.h"
#include "study/experiment.h"
#include "temp_dir_test.h"

namespace hrlq {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

struct Cwd {  // the shipped files' relative paths are relative to the repository root
  explicit Cwd(const fs::path& to) : from(fs::current_path()) { fs::current_path(to); }
  ~Cwd() { fs::current_path(from); }
  fs::path from;
};

// A stage's settings, with its inherit_from stage's first setting as the
// winner whose fields it inherits.
StageSettings Settings(const Experiment& e, const ExperimentStage& s) {
  if (s.inherit_from.empty()) return ExpandSettings(e, s, nullptr);
  const StageSettings dep = Settings(e, *e.Find(s.inherit_from));
  return ExpandSettings(e, s, &dep.settings.front().config);
}

std::vector<std::string> SettingHashes(const Experiment& e, const ExperimentStage& s) {
  std::vector<std::string> out;
  for (const StageSetting& st : Settings(e, s).settings) out.push_back(st.id + " " + TrainingConfigHash(st.config));
  return out;
}

TEST(ReproducePipeline, SmokeScaleHasEveryStageOfQuickAndSmokeYamlsConfigs) {
  const Cwd cwd(HRLQ_SOURCE_DIR);
  const Experiment smoke_all = LoadExperiment("bench/experiments/smoke_all.yaml");
  const Experiment quick = LoadExperiment("bench/experiments/quick.yaml");
  const Experiment smoke = LoadExperiment("bench/experiments/smoke.yaml");
  ASSERT_EQ(smoke_all.stages.size(), quick.stages.size());
  for (size_t i = 0; i < quick.stages.size(); ++i) {
    const ExperimentStage &a = smoke_all.stages[i], &q = quick.stages[i];
    EXPECT_EQ(a.name, q.name);
    EXPECT_EQ(a.init_from, q.init_from) << a.name;
    const TrainingConfig ca = Settings(smoke_all, a).settings.front().config;
    const TrainingConfig cq = Settings(quick, q).settings.front().config;
    EXPECT_EQ(ca.method, cq.method) << a.name;
    EXPECT_EQ(ca.task, cq.task) << a.name;
    EXPECT_EQ(ca.path, cq.path) << a.name;
    EXPECT_EQ(ca.freeze, cq.freeze) << a.name;
    EXPECT_EQ(a.grid.size(), q.grid.size()) << a.name;
  }
  // Same experiment name and, stage for stage, the same configs as smoke.yaml:
  // the runs of either file in results/smoke are the other's.
  EXPECT_EQ(smoke_all.name, smoke.name);
  for (const ExperimentStage& s : smoke.stages) {
    const ExperimentStage* a = smoke_all.Find(s.name);
    ASSERT_NE(a, nullptr) << s.name;
    EXPECT_EQ(SettingHashes(smoke_all, *a), SettingHashes(smoke, s)) << s.name;
  }
}

struct ShellRun {
  int status = -1;
  std::string out, err;
};

class PipelineScript : public testing::TempDirTest {
 protected:
  // bench/pipeline/pipeline.sh ARGS, run in the test folder.
  ShellRun Pipe(const std::string& args, const std::string& env = "") const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd '" + dir_.string() + "' && " + env + " '" + HRLQ_SOURCE_DIR +
                            "/bench/pipeline/pipeline.sh' " + args + " >'" + out.string() + "' 2>'" + err.string() +
                            "'";
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Read(out), Read(err)};
  }
};

TEST_F(PipelineScript, FindsTheSelectedSettingsRunsAndRefusesAMissingOne) {
  Write("r/latent_path1/selection.json", "{\"stage\": \"latent_path1\", \"winner\": \"N2_k4\", \"settings\": []}\n");
  for (const char* d : {"N2_k4/seed1", "N2_k4/seed10", "N2_k4/seed2", "N2_k2/seed1"})
    fs::create_directories(dir_ / "r/latent_path1" / d);
  EXPECT_EQ(Pipe("winner r latent_path1").out, "r/latent_path1/N2_k4\n");
  EXPECT_EQ(Pipe("runs r latent_path1").out,
            "r/latent_path1/N2_k4/seed1,r/latent_path1/N2_k4/seed2,r/latent_path1/N2_k4/seed10\n");
  EXPECT_EQ(Pipe("first r latent_path1").out, "r/latent_path1/N2_k4/seed1\n");
  EXPECT_EQ(Pipe("setting r latent_path1 _k2").out, "r/latent_path1/N2_k2\n");
  // Of several k = 2 settings, the one with the selected setting's other values.
  fs::create_directories(dir_ / "r/latent_path1/N1_k2/seed1");
  fs::create_directories(dir_ / "r/latent_path1/N3_k2/seed1");
  EXPECT_EQ(Pipe("setting r latent_path1 _k2").out, "r/latent_path1/N2_k2\n");
  fs::remove_all(dir_ / "r/latent_path1/N2_k2");
  EXPECT_EQ(Pipe("setting r latent_path1 _k2").out, "r/latent_path1/N1_k2\n");

  const ShellRun missing = Pipe("runs r flat_path1");
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, HasSubstr("r/flat_path1/selection.json: missing"));
  Write("r/latent_path1/selection.json", "{\"winner\": \"N9_k4\"}\n");
  const ShellRun gone = Pipe("first r latent_path1");
  EXPECT_EQ(gone.status, 2);
  EXPECT_THAT(gone.err, HasSubstr("no such setting folder 'N9_k4'"));
  EXPECT_EQ(Pipe("setting r latent_path1 _k8").status, 2);
  EXPECT_EQ(Pipe("nosuch").status, 2);
}

TEST_F(PipelineScript, TrainingStampChangesOnlyWithTheOutputs) {
  Write("r/summary.csv", "path,stage\npath1,a\n");
  Write("r/a/s/seed1/policy.json", "{}\n");
  fs::create_directories(dir_ / "r/.pipeline");
  ASSERT_EQ(Pipe("stamp r/.pipeline r").status, 0);
  const fs::path sum = dir_ / "r/.pipeline/train.sum";
  ASSERT_TRUE(fs::exists(sum));
  EXPECT_THAT(Read(sum), HasSubstr("./a/s/seed1/policy.json"));
  const auto old = fs::last_write_time(sum) - std::chrono::hours(1);
  fs::last_write_time(sum, old);
  // Rewritten with the same contents (a batch that found every run done): kept.
  Write("r/summary.csv", "path,stage\npath1,a\n");
  ASSERT_EQ(Pipe("stamp r/.pipeline r").status, 0);
  EXPECT_EQ(fs::last_write_time(sum), old);
  Write("r/summary.csv", "path,stage\npath1,b\n");
  ASSERT_EQ(Pipe("stamp r/.pipeline r").status, 0);
  EXPECT_NE(fs::last_write_time(sum), old);
  // Nothing to stamp: an error, and the old stamp stays.
  fs::create_directories(dir_ / "empty/.pipeline");
  EXPECT_EQ(Pipe("stamp empty/.pipeline empty").status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "empty/.pipeline/train.sum"));
}

// The route test of every sweep under sweeps/: the real `hrl path check
// --sweep` on the shipped paths, one row per swept low level, the expert's
// rates at inputs -1, 0, +1 read from its 1-D slice.
TEST_F(PipelineScript, RouteTestTablesEverySweptLowLevelOnEveryPath) {
  std::string expert =
      "set,index,latent_0,heading_change_rad,path_length_m,mean_speed_mps,turning_rate_radps,"
      "fell_fraction\n";
  for (int i = 0; i <= 20; ++i) {  // curvature -0.7 l 1/m at 0.3 m/s over 1.8 m: both ways
    const double l = (i - 10) / 10.0, k = -0.7 * l;
    expert += fmt::format("slice,{},{},{},1.8,0.3,{},0\n", i, l, k * 1.8, k * 0.3);
  }
  Write("r/sweeps/expert_pretrain/seed1/sweep.csv", expert);
  std::string left =
      "set,index,latent_0,latent_1,heading_change_rad,path_length_m,mean_speed_mps,turning_rate_radps,"
      "fell_fraction\n";
  for (int i = 0; i < 5; ++i)  // left only, 0.1 .. 0.5 1/m
    left +=
        fmt::format("slice,{},{},0,{},1.8,0.3,{},0\n", i, 0.5 * i - 1, (0.1 + 0.1 * i) * 1.8, (0.1 + 0.1 * i) * 0.3);
  left += "slice,5,1,1,0.1,0.2,0.05,0.01,1\n";  // fell
  Write("r/sweeps/latent_path1_selected/seed2/sweep.csv", left);
  const std::string src = HRLQ_SOURCE_DIR;
  const ShellRun run = Pipe(std::string("routes r '") + HRLQ_HRL_BINARY + "' '" + src + "/paths/path1.yaml' '" + src +
                            "/paths/path2.yaml'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2 low levels, 2 paths"));
  // routes.csv: one row per low level and path, sweeps relative to OUT.
  const std::string csv = Read(dir_ / "r/sweeps/routes.csv");
  EXPECT_THAT(csv, StartsWith("path,sweep,commands,fallen,"));
  EXPECT_THAT(csv, HasSubstr("\npath2,sweeps/latent_path1_selected/seed2/sweep.csv,6,1,"));
  EXPECT_THAT(csv, HasSubstr(",no_route\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header, 2 x 2 rows
  EXPECT_FALSE(fs::exists(dir_ / "r/sweeps/routes.tmp"));
  const std::string table = Read(dir_ / "r/sweeps/routes.md");
  EXPECT_THAT(table,
              HasSubstr("| low level | seed | rates at -1 / 0 / +1 (rad/s) | curvature (1/m) | path1 | path2 |"));
  EXPECT_THAT(table, ::testing::ContainsRegex(
                         "\\| expert_pretrain \\| 1 \\| \\+0\\.210 / [+-]0\\.000 / -0\\.210 \\| -0\\.700 \\.\\. "
                         "\\+0\\.700 \\(0 of 21 fall\\) \\| [0-9.]+ s of 20 s \\| [0-9.]+ s of 20 s \\|"));
  // Left only: path 2 turns right first.
  EXPECT_THAT(table, ::testing::ContainsRegex("\\| latent_path1_selected \\| 2 \\|  \\| \\+0\\.100 \\.\\. \\+0\\.500 "
                                              "\\(1 of 6 fall\\) \\| [^|]+ \\| no route \\|"));
  // Nothing swept: an error, no table.
  fs::remove_all(dir_ / "r/sweeps");
  fs::create_directories(dir_ / "r/sweeps");
  const ShellRun none = Pipe(std::string("routes r '") + HRLQ_HRL_BINARY + "' '" + src + "/paths/path1.yaml'");
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("r/sweeps: no sweep.csv to test"));
  EXPECT_FALSE(fs::exists(dir_ / "r/sweeps/routes.md"));
}

TEST_F(PipelineScript, StagesRecordTheirCommandsAndTheIndexShowsThem) {
  const std::string env = "PIPELINE_STAGES='figures index' PIPELINE_SCALE=smoke PIPELINE_T0=$(date +%s)";
  Write("exp.yaml", "experiment: x\n");
  const ShellRun begin = Pipe("begin r/.pipeline 1 2 figures", env);
  ASSERT_EQ(begin.status, 0) << begin.err;
  EXPECT_THAT(begin.out, HasSubstr("stage 1 of 2: figures"));
  EXPECT_THAT(begin.out, HasSubstr("left: unknown (no earlier wall time of: figures index)"));
  ASSERT_EQ(Pipe("run r/.pipeline figures mkdir -p r/figures", env).status, 0);
  ASSERT_EQ(Pipe("run r/.pipeline figures cp exp.yaml 'r/figures/a b.png'", env).status, 0);
  // A failing command fails the stage and is still recorded.
  EXPECT_NE(Pipe("run r/.pipeline figures false", env).status, 0);
  ASSERT_EQ(Pipe("end r/.pipeline 1 2 figures", env).status, 0);
  EXPECT_EQ(Read(dir_ / "r/.pipeline/figures.cmds"), "mkdir -p r/figures\ncp exp.yaml 'r/figures/a b.png'\nfalse\n");
  // The next start estimates from this one's wall time.
  EXPECT_THAT(Pipe("begin r/.pipeline 1 2 figures", env).out, HasSubstr("no earlier wall time of: index"));

  const ShellRun index = Pipe("index r smoke exp.yaml r/.pipeline", env);
  ASSERT_EQ(index.status, 0) << index.err;
  const std::string page = Read(dir_ / "r/README.md");
  EXPECT_THAT(page, HasSubstr("# Results of `make reproduce-all SCALE=smoke`"));
  EXPECT_THAT(page, HasSubstr("| experiment file | `exp.yaml`, sha256 "));
  EXPECT_THAT(page, HasSubstr("cp exp.yaml 'r/figures/a b.png'"));
  EXPECT_THAT(page, HasSubstr("![figures/a b.png](figures/a b.png)"));
  EXPECT_THAT(page, HasSubstr("| figures | "));
  EXPECT_THAT(page, HasSubstr("Stage `train` has not run to the end."));
  for (const auto& e : fs::directory_iterator(dir_ / "r"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace hrlq
