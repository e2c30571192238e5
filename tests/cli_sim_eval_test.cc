// `hrl sim`, `hrl eval` and `hrl train` run as a user would.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_fixture.h"
#include "core/csv.h"
#include "sim/motor_commands.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using SimCli = hrlq::testing::CliTest;
using EvalCli = hrlq::testing::CliTest;
using TrainCli = hrlq::testing::CliTest;

std::string CommandsHeader() {
  std::string h = "t";
  for (const auto& n : MotorColumnNames()) h += "," + n;
  return h + "\n";
}

TEST_F(SimCli, GaitWritesTheDocumentedLog) {
  const auto r =
      Hrl("sim --gait sine --duration 0.6 --path " + Source("paths/path1.yaml") + " --out " + Path("log.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ReadNumericCsv(Path("log.csv"));
  std::vector<std::string> expected = {"t", "x", "y", "z", "roll", "pitch", "yaw"};
  for (const auto& n : MotorColumnNames()) expected.push_back(n);
  EXPECT_EQ(t.header, expected);
  EXPECT_EQ(t.rows.size(), 101u);  // t = 0 and 100 control steps of 6 ms
  EXPECT_DOUBLE_EQ(t.rows[0][0], 0.0);
  EXPECT_NEAR(t.rows[100][0], 0.6, 1e-12);
}

TEST_F(SimCli, CommandFileIsReplayedWithZeroOrderHold) {
  // Hold the reset pose, then crouch (extension command) from t = 0.3 s.
  std::string text = CommandsHeader() + "0";
  for (int k = 0; k < 8; ++k) text += ",1.5707963";
  text += "\n0.3";
  for (int k = 0; k < 8; ++k) text += ",2.0";
  text += "\n";
  const auto r = Hrl("sim --commands " + Write("cmds.csv", text) + " --out " + Path("log.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ReadNumericCsv(Path("log.csv"));
  EXPECT_EQ(t.rows.size(), static_cast<size_t>(std::llround(1.3 / 0.006)) + 1);  // default duration: last + 1 s
  const size_t m0 = t.Column(MotorColumnNames()[0]);
  EXPECT_LT(t.rows[40][m0], 1.6);     // t = 0.24 s: still holding about pi/2 (it sags under load)
  EXPECT_GT(t.rows.back()[m0], 1.8);  // long after 0.3 s: moved toward 2.0
  // The same replay in process gives the same file, bit for bit.
  const MotorCommandTable table = ParseMotorCommands(text, "cmds.csv");
  SimOptions o;
  MinitaurSim sim(RobotModel::Create(o.model), o);
  sim.Reset();
  std::ostringstream expected;
  RunOpenLoop(
      sim, [&](double time) { return table.At(time); }, 1.3, expected);
  EXPECT_EQ(Read(Path("log.csv")), expected.str());
}

TEST_F(SimCli, BadInputExitsWith2AndWritesNothing) {
  const auto bad = Write("bad.csv", CommandsHeader() + "0,1,1,1,1,1,1,1\n");  // one cell short
  auto r = Hrl("sim --commands " + bad + " --out " + Path("log.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bad.csv:2"));
  EXPECT_FALSE(fs::exists(Path("log.csv")));
  r = Hrl("sim --out " + Path("log.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--gait"));
  r = Hrl("sim --gait sine --duration -1 --out " + Path("log.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(Path("log.csv")));
}

TEST_F(EvalCli, RunsEpisodesAndWritesTheTrajectory) {
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + Path("p.json")).status, 0);
  const auto r = Hrl("eval --policy " + Path("p.json") + " --path " + Source("paths/path1.yaml") +
                     " --episodes 2 --time-limit 1 --trajectory " + Path("traj.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("return_m"));
  EXPECT_THAT(r.out, HasSubstr("goal reached in 0/2 episodes"));
  const CsvTable t = ReadNumericCsv(Path("traj.csv"), {"step", "cmd_0", "cmd_1", "decided", "return", "progress"});
  EXPECT_GT(t.rows.size(), 100u);
  EXPECT_DOUBLE_EQ(t.rows[1][t.Column("decided")], 1.0);  // the high level decides at the first step
}

TEST_F(EvalCli, BadPolicyExitsWith2AndWritesNothing) {
  const auto r = Hrl("eval --policy " + Write("p.json", "{\"format\": ") + " --path " + Source("paths/path1.yaml") +
                     " --trajectory " + Path("traj.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("p.json"));
  EXPECT_FALSE(fs::exists(Path("traj.csv")));
}

TEST_F(TrainCli, TrainsResumesAndRefusesBadConfigs) {
  const std::string cfg =
      Write("c.yaml", "name: tiny\nmethod: flat\npath: " + Source("paths/path1.yaml") +
                          "\nepisode_time_limit_s: 0.3\nars: {num_directions: 2, top_directions: 1}\n"
                          "max_iterations: 2\ncheckpoint_every: 1\n");
  auto r = Hrl("train " + cfg + " --out " + Path("run") + " --threads 1 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"config.yaml", "manifest.json", "progress.csv", "checkpoint.json", "policy.json"})
    EXPECT_TRUE(fs::exists(Path(std::string("run/") + f))) << f;
  EXPECT_THAT(Read(Path("run/manifest.json")), HasSubstr("\"status\": \"finished\""));
  r = Hrl("train " + cfg + " --out " + Path("run") + " --threads 1");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("already finished"));
  // Unknown field: one line naming file, line and field; nothing written.
  const std::string bad = Write("bad.yaml", "name: x\nmethod: flat\npath: p.yaml\nmax_iteration: 3\n");
  r = Hrl("train " + bad + " --out " + Path("run2"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:4: max_iteration: unknown field"));
  EXPECT_FALSE(fs::exists(Path("run2")));
  const std::string bad2 = Write("bad2.yaml", "name: x\nmethod: latent\nlatent_dim: 40\npath: p.yaml\n");
  r = Hrl("train " + bad2 + " --out " + Path("run2"));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("bad2.yaml:3: latent_dim: must be in [1, 16], got 40"));
}

// A run is resolved once (learn/run_spec.h): a fresh `hrl train` opens its
// path file once (it used to parse it three times), and so does a resume
// (four before); the config once. Counted through HRLQ_TRACE_INPUTS, which
// names every input the program opens.
TEST_F(TrainCli, ARunReadsEachOfItsFilesOnce) {
  fs::copy_file(Source("paths/path1.yaml"), Path("the_path.yaml"));
  const std::string cfg =
      Write("c.yaml", "name: once\nmethod: flat\npath: " + Path("the_path.yaml") +
                          "\nepisode_time_limit_s: 0.3\nars: {num_directions: 2, top_directions: 1}\n"
                          "max_iterations: 2\ncheckpoint_every: 1\n");
  auto count = [](const std::string& err, const std::string& file) {
    int n = 0;
    for (size_t at = err.find("hrlq: read " + file + " "); at != std::string::npos;
         at = err.find("hrlq: read " + file + " ", at + 1))
      ++n;
    return n;
  };
  auto r = Hrl("train " + cfg + " --out " + Path("run") + " --threads 1 --quiet", "", 0, "HRLQ_TRACE_INPUTS=1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(count(r.err, Path("the_path.yaml")), 1) << r.err;
  EXPECT_EQ(count(r.err, cfg), 1) << r.err;
  // A longer budget resumes from the checkpoint: the path is read once more, once.
  r = Hrl("train " + cfg + " --out " + Path("run") + " --threads 1 --quiet --max-iterations 3", "", 0,
          "HRLQ_TRACE_INPUTS=1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(count(r.err, Path("the_path.yaml")), 1) << r.err;
  // Without the variable nothing is traced.
  r = Hrl("train " + cfg + " --out " + Path("run") + " --threads 1 --quiet --max-iterations 3");
  EXPECT_EQ(r.err.find("hrlq: read"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hrlq
