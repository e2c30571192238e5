// Outputs under adverse conditions, through the real `hrl`: a full
// disk, a read-only results folder and a missing input, for hrl train, batch,
// eval and figure. Each must fail with exit status 2 and one line on stderr
// naming what is wrong, and leave the good outputs already there byte for
// byte as they were, with no temporary left beside them.
//
// The full disk is a small tmpfs filled to the last page, the read-only
// folder a read-only bind mount, each made in a private mount namespace
// (`unshare -m`) that ends with the command, so nothing stays mounted
// whatever happens. Permissions would not do: root writes through chmod 0555.
// Where mounting is not allowed (not root, no unshare) those tests skip and
// say why.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "cli_fixture.h"

namespace hrlq {
namespace {

namespace fs = std::filesystem;
using hrlq::testing::HrlRun;
using ::testing::HasSubstr;
using ::testing::StartsWith;

enum class Trap { kFullDisk, kReadOnly };

class Reliability : public hrlq::testing::CliTest {
 protected:
  // Every regular file under `dir`, by relative path, with its bytes.
  static std::map<std::string, std::string> Snapshot(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = Read(e.path());
    return files;
  }

  // "" if this process may mount in a private namespace, else why not.
  static const std::string& WhyNoMounts() {
    static const std::string why = [] {
      const fs::path probe = fs::temp_directory_path() / ("hrlq_mount_probe_" + std::to_string(::getpid()));
      fs::create_directories(probe);
      const std::string cmd =
          "unshare -m sh -c 'mount -t tmpfs -o size=64k hrlq_probe \"" + probe.string() + "\"' >/dev/null 2>&1";
      const int raw = std::system(cmd.c_str());
      fs::remove_all(probe);
      return WIFEXITED(raw) && WEXITSTATUS(raw) == 0
                 ? std::string()
                 : std::string("cannot mount a tmpfs in a private mount namespace here (needs root and unshare)");
    }();
    return why;
  }

  // Runs `hrl <args>` with the folder `dir` (holding the good outputs) on a
  // full disk or read-only. Afterwards `dir` holds what the folder held when
  // hrl ended.
  HrlRun Trapped(Trap trap, const fs::path& dir, const std::string& args) const {
    const fs::path out = dir_ / "trapped_stdout.txt", err = dir_ / "trapped_stderr.txt",
                   status = dir_ / "trapped_status.txt", after = dir_ / "trapped_after";
    const std::string d = "'" + dir.string() + "'";
    std::string script = "set -e\n";
    if (trap == Trap::kFullDisk) {
      // A tmpfs over the folder with its files copied in, then filled up.
      script += "cp -a " + d + " " + d + ".before\n" + "mount -t tmpfs -o size=4m hrlq_full " + d + "\n" + "cp -a " +
                d + ".before/. " + d + "/\n" + "dd if=/dev/zero of=" + d + "/.fill bs=4096 >/dev/null 2>&1 || true\n";
    } else {
      script += "mount --bind " + d + " " + d + "\nmount -o remount,bind,ro " + d + "\n";
    }
    script += "set +e\n'" + std::string(HRLQ_HRL_BINARY) + "' " + args + " >'" + out.string() + "' 2>'" + err.string() +
              "'\necho $? >'" + status.string() + "'\n";
    if (trap == Trap::kFullDisk)
      script += "rm -f " + d + "/.fill\nmkdir '" + after.string() + "'\ncp -a " + d + "/. '" + after.string() + "'/\n";
    const fs::path script_file = dir_ / "trapped.sh";
    std::ofstream(script_file) << script;
    const int raw = std::system(("unshare -m sh '" + script_file.string() + "'").c_str());
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << "the trap failed to set up:\n" << script;
    if (trap == Trap::kFullDisk) {
      fs::remove_all(dir.string() + ".before");
      fs::remove_all(dir);
      fs::rename(after, dir);
    }
    HrlRun r;
    r.status = std::stoi("0" + Read(status));
    r.out = Read(out);
    r.err = Read(err);
    return r;
  }

  // One line on stderr naming `what`, exit status 2.
  static void ExpectOneLineError(const HrlRun& r, const std::string& what) {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, StartsWith("hrl: error: "));
    EXPECT_THAT(r.err, HasSubstr(what));
  }
  static const char* Reason(Trap t) {
    return t == Trap::kFullDisk ? "No space left on device" : "Read-only file system";
  }

  // A policy and a trajectory of it, the good outputs of `hrl eval`.
  void MakeEvalOutputs(const fs::path& results) {
    ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + Path("p.json")).status, 0);
    fs::create_directories(results);
    ASSERT_EQ(Hrl(EvalArgs(results / "traj.csv")).status, 0);
  }
  std::string EvalArgs(const fs::path& trajectory, const std::string& policy = "") const {
    return "eval --policy '" + (policy.empty() ? Path("p.json") : policy) + "' --path " + Source("paths/path1.yaml") +
           " --episodes 1 --time-limit 0.2 --trajectory '" + trajectory.string() + "'";
  }

  // A training config of a fraction of a second.
  std::string TrainConfig(int iterations) const {
    return Write("c.yaml", "name: tiny\nmethod: flat\npath: " + Source("paths/path1.yaml") +
                               "\nepisode_time_limit_s: 0.2\nars: {num_directions: 1, top_directions: 1}\n"
                               "max_iterations: " +
                               std::to_string(iterations) + "\ncheckpoint_every: 1\n");
  }

  // A one-stage, one-run experiment whose results go to `results`.
  std::string Experiment(const fs::path& results, int iterations, const std::string& path = "") const {
    return Write("e.yaml", "experiment: tiny\nresults_dir: '" + results.string() +
                               "'\nseeds: [1]\ndefaults:\n  episode_time_limit_s: 0.2\n  max_iterations: " +
                               std::to_string(iterations) +
                               "\n  ars: {num_directions: 1, top_directions: 1}\nstages:\n  - name: s\n"
                               "    method: flat\n    path: " +
                               (path.empty() ? Source("paths/path1.yaml") : path) + "\n");
  }

  std::string FigureArgs(const fs::path& png, const std::string& results = "") const {
    // The paths for the goal lines (else a warning that there are none).
    return "figure curves --results '" + (results.empty() ? Source("results/reference/paper") : results) +
           "' --paths-dir '" + Source("results/reference/paper/paths") + "' --width 320 --height 240 --out '" +
           png.string() + "'";
  }

  void EvalTrapped(Trap trap) {
    if (!WhyNoMounts().empty()) GTEST_SKIP() << WhyNoMounts();
    const fs::path res = dir_ / "results";
    MakeEvalOutputs(res);
    const auto good = Snapshot(res);
    const HrlRun r = Trapped(trap, res, EvalArgs(res / "traj.csv"));
    ExpectOneLineError(r, (res / "traj.csv").string());
    EXPECT_THAT(r.err, HasSubstr(Reason(trap)));
    EXPECT_EQ(Snapshot(res), good);
  }
  void FigureTrapped(Trap trap) {
    if (!WhyNoMounts().empty()) GTEST_SKIP() << WhyNoMounts();
    const fs::path res = dir_ / "results";
    fs::create_directories(res);
    ASSERT_EQ(Hrl(FigureArgs(res / "curves.png")).status, 0);
    const auto good = Snapshot(res);
    const HrlRun r = Trapped(trap, res, FigureArgs(res / "curves.png"));
    ExpectOneLineError(r, (res / "curves.png").string());
    // PLplot does not say why it failed; the check of the file it wrote does.
    EXPECT_THAT(r.err, HasSubstr(trap == Trap::kFullDisk ? "write failed" : "read-only"));
    EXPECT_EQ(Snapshot(res), good);
  }
  // A finished run of 1 iteration, extended to 2 on a full disk or read-only:
  // the run folder stays as it was.
  void TrainTrapped(Trap trap) {
    if (!WhyNoMounts().empty()) GTEST_SKIP() << WhyNoMounts();
    const fs::path res = dir_ / "results";
    const std::string cfg = TrainConfig(1);
    ASSERT_EQ(Hrl("train " + cfg + " --out '" + (res / "run").string() + "' --threads 1 --quiet").status, 0);
    const auto good = Snapshot(res);
    const HrlRun r = Trapped(
        trap, res, "train " + cfg + " --out '" + (res / "run").string() + "' --threads 1 --quiet --max-iterations 2");
    ExpectOneLineError(r, (res / "run").string());
    EXPECT_THAT(r.err, HasSubstr(Reason(trap)));
    EXPECT_EQ(Snapshot(res), good);
  }
  // A finished experiment, its budget extended, on a full disk or read-only.
  void BatchTrapped(Trap trap) {
    if (!WhyNoMounts().empty()) GTEST_SKIP() << WhyNoMounts();
    const fs::path res = dir_ / "results";
    ASSERT_EQ(Hrl("batch " + Experiment(res, 1) + " --threads 1 --quiet").status, 0);
    const auto good = Snapshot(res);
    const HrlRun r = Trapped(trap, res, "batch " + Experiment(res, 2) + " --threads 1 --quiet");
    ExpectOneLineError(r, res.string());
    EXPECT_THAT(r.err, HasSubstr(Reason(trap)));
    EXPECT_EQ(Snapshot(res), good);
  }
};

TEST_F(Reliability, EvalOnAFullDisk) { EvalTrapped(Trap::kFullDisk); }
TEST_F(Reliability, EvalIntoAReadOnlyFolder) { EvalTrapped(Trap::kReadOnly); }
TEST_F(Reliability, FigureOnAFullDisk) { FigureTrapped(Trap::kFullDisk); }
TEST_F(Reliability, FigureIntoAReadOnlyFolder) { FigureTrapped(Trap::kReadOnly); }
TEST_F(Reliability, TrainOnAFullDisk) { TrainTrapped(Trap::kFullDisk); }
TEST_F(Reliability, TrainIntoAReadOnlyFolder) { TrainTrapped(Trap::kReadOnly); }
TEST_F(Reliability, BatchOnAFullDisk) { BatchTrapped(Trap::kFullDisk); }
TEST_F(Reliability, BatchIntoAReadOnlyFolder) { BatchTrapped(Trap::kReadOnly); }

// Missing inputs, named on the command line or inside a file: exit 2, one
// line naming the missing file, and the good outputs untouched.
TEST_F(Reliability, EvalWithAMissingInput) {
  const fs::path res = dir_ / "results";
  MakeEvalOutputs(res);
  const auto good = Snapshot(res);
  const std::string missing = Path("absent.json");
  ExpectOneLineError(Hrl(EvalArgs(res / "traj.csv", missing)), missing);
  ExpectOneLineError(Hrl(EvalArgs(res / "traj.csv") + " --sim-config " + Path("absent.yaml")), Path("absent.yaml"));
  EXPECT_EQ(Snapshot(res), good);
}

TEST_F(Reliability, FigureWithAMissingInput) {
  const fs::path res = dir_ / "results";
  fs::create_directories(res);
  ASSERT_EQ(Hrl(FigureArgs(res / "curves.png")).status, 0);
  const auto good = Snapshot(res);
  ExpectOneLineError(Hrl(FigureArgs(res / "curves.png", Path("absent"))), Path("absent"));
  const std::string panel = "figure path --panel " + Source("paths/path1.yaml") + "=" + Path("absent.json") +
                            " --out '" + (res / "curves.png").string() + "'";
  ExpectOneLineError(Hrl(panel), Path("absent.json"));
  EXPECT_EQ(Snapshot(res), good);
}

TEST_F(Reliability, TrainWithAMissingInput) {
  const fs::path res = dir_ / "results";
  ASSERT_EQ(Hrl("train " + TrainConfig(1) + " --out '" + (res / "run").string() + "' --threads 1 --quiet").status, 0);
  const auto good = Snapshot(res);
  ExpectOneLineError(Hrl("train " + Path("absent.yaml") + " --out '" + (res / "run").string() + "'"),
                     Path("absent.yaml"));
  // A config naming a path file that is not there: the config's line and field.
  const std::string cfg = Write("nopath.yaml", "name: tiny\nmethod: flat\npath: " + Path("absent_path.yaml") + "\n");
  const HrlRun r = Hrl("train " + cfg + " --out '" + (res / "run").string() + "'");
  ExpectOneLineError(r, cfg + ":3: path: path file: ");
  EXPECT_THAT(r.err, HasSubstr(Path("absent_path.yaml")));
  EXPECT_EQ(Snapshot(res), good);
}

TEST_F(Reliability, BatchWithAMissingInput) {
  const fs::path res = dir_ / "results";
  ASSERT_EQ(Hrl("batch " + Experiment(res, 1) + " --threads 1 --quiet").status, 0);
  const auto good = Snapshot(res);
  ExpectOneLineError(Hrl("batch " + Path("absent.yaml")), Path("absent.yaml"));
  const std::string file = Experiment(res, 2, Path("absent_path.yaml"));
  const HrlRun r = Hrl("batch " + file + " --threads 1 --quiet");
  ExpectOneLineError(r, file + ":11: stages[0].path: path file: ");
  EXPECT_THAT(r.err, HasSubstr(Path("absent_path.yaml")));
  EXPECT_EQ(Snapshot(res), good);
}

}  // namespace
}  // namespace hrlq
