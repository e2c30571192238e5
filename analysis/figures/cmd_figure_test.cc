// hrl figure: bad input gets one line naming the file and the problem,
// exit status 2, and no output.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "testing/temp_dir.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct HrlRun {
  int status = -1;
  std::string err;
};

HrlRun Hrl(const std::string& args) {
  const fs::path err = hrlq::testing::TempDir() / "hrlq_cmd_figure_test.err";
  const std::string cmd = std::string(HRLQ_HRL_BINARY) + " " + args + " > /dev/null 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  HrlRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

fs::path Dir() {
  const fs::path d = hrlq::testing::TempDir() / "hrlq_cmd_figure_test";
  fs::create_directories(d);
  return d;
}

const std::string kPath1 = std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml";

TEST(CmdFigure, TrajectoryWithMissingColumnsOrNoRows) {
  const fs::path bad = Dir() / "bad.csv";
  std::ofstream(bad) << "step,t,x,y\n0,0,0,0\n";
  const fs::path out = Dir() / "never.png";
  fs::remove(out);
  HrlRun r = Hrl("figure path --panel " + kPath1 + "=" + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing column"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(out));
  const fs::path empty = Dir() / "empty.csv";
  std::ofstream(empty) << "step,t,x,y,z,roll,pitch,yaw,com_x,com_y,imu_roll,imu_pitch,imu_roll_rate,imu_pitch_rate,"
                          "decided,duration_steps,motor_cmd_0,motor_cmd_1,motor_cmd_2,motor_cmd_3,motor_cmd_4,"
                          "motor_cmd_5,motor_cmd_6,motor_cmd_7,reward,return,progress\n";
  r = Hrl("figure path --panel " + kPath1 + "=" + empty.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no rows"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CmdFigure, RepertoireRefusesBadSweepsBeforeDrawing) {
  const fs::path out = Dir() / "repertoire.png";
  fs::remove(out);
  const fs::path bad = Dir() / "sweep_bad.csv";
  std::ofstream(bad) << "set,index,heading_change_rad,path_length_m,fell_fraction\nslice,0,0.1,1,0\n";
  HrlRun r = Hrl("figure repertoire --sweep a=" + bad.string() + " --path " + kPath1 + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("sweep_bad.csv:1: mean_speed_mps: missing column"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  r = Hrl("figure repertoire --sweep " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is not LABEL=SWEEP_CSV"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const fs::path good = Dir() / "sweep_good.csv";
  std::ofstream(good) << "set,index,heading_change_rad,path_length_m,mean_speed_mps,fell_fraction\n"
                         "slice,0,0.1,1,0.3,0\nslice,1,-0.4,1,0.3,0\n";
  r = Hrl("figure repertoire --sweep a=" + good.string() + " --path " + kPath1 + " --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

TEST(CmdFigure, ResultsWithoutTheRunsAFigureNeeds) {
  const fs::path results = Dir() / "results_empty";
  fs::create_directories(results);
  const fs::path out = Dir() / "never.png";
  HrlRun r = Hrl("figure curves --results " + results.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no curves_<path>.csv"), std::string::npos) << r.err;
  r = Hrl("figure curves --results " + results.string() + " --group path1 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("curves_path1.csv"), std::string::npos) << r.err;
  const fs::path run = Dir() / "unfinished_run";
  fs::create_directories(run);
  r = Hrl("figure path --panel " + kPath1 + "=" + run.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("eval_trajectory.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CmdFigure, UnwritableOutputAndWrongPolicies) {
  const fs::path pol = Dir() / "latent.json";
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + pol.string()).status, 0);
  std::ofstream(Dir() / "a_file") << "x";
  HrlRun r =
      Hrl("figure path --panel " + kPath1 + "=" + pol.string() + " --out " + (Dir() / "a_file" / "f.png").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  r = Hrl("figure expert --policy " + pol.string() + " --out " + (Dir() / "e.png").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("expert policy"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Dir() / "e.png"));
}

// Seeds of the analysis commands are checked like the engine's:
// CLI11 alone wraps -1 and saturates overflows to 2^64 - 1.
TEST(CmdFigure, SeedsOutsideTheirRangeAreRefused) {
  const fs::path pol = Dir() / "latent_seed.json";
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + pol.string()).status, 0);
  for (const std::string seed : {"-1", "18446744073709551616", "1.5"}) {
    const fs::path out = Dir() / "seed.png";
    fs::remove(out);
    const HrlRun r =
        Hrl("figure path --seed " + seed + " --panel " + kPath1 + "=" + pol.string() + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << seed;
    EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << seed;
  }
}

TEST(CmdFigure, TimelineAndExpertFromPolicies) {
  const fs::path lat = Dir() / "lat_t.json", exp = Dir() / "exp_t.json", flat = Dir() / "flat_t.json";
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + lat.string()).status, 0);
  ASSERT_EQ(Hrl("policy init --method expert --out " + exp.string()).status, 0);
  ASSERT_EQ(Hrl("policy init --method flat --out " + flat.string()).status, 0);
  const fs::path csv = Dir() / "claim4.csv", png = Dir() / "timeline.png";
  fs::remove(csv);
  HrlRun r = Hrl("figure timeline --path " + kPath1 + " --item " + lat.string() + " --item " + lat.string() +
                 " --csv " + csv.string() + " --width 400 --height 400 --out " + png.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  std::string header, row1, row2;
  std::getline(in, header), std::getline(in, row1), std::getline(in, row2);
  EXPECT_EQ(header, "label,source,decisions,mean_duration_steps,duration_curvature_rho");
  EXPECT_EQ(row1, row2);  // the same policy and seed: the same episode
  // A flat policy has no decisions: named, exit 2.
  r = Hrl("figure timeline --path " + kPath1 + " --item " + flat.string() + " --out " + (Dir() / "never.png").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no high-level decisions"), std::string::npos) << r.err;
  r = Hrl("figure expert --policy " + exp.string() + " --count 2 --steps 20 --width 400 --height 300 --out " +
          (Dir() / "expert.png").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Dir() / "expert.png"));
}

TEST(CmdFigure, CurvesFromTheReferenceAggregates) {
  const fs::path out = Dir() / "curves.png";
  fs::remove(out);
  const HrlRun r =
      Hrl("figure curves --results " + std::string(HRLQ_SOURCE_DIR) + "/results/reference/paper --paths-dir " +
          std::string(HRLQ_SOURCE_DIR) + "/paths --width 600 --height 300 --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
