// The classes of failure a hostile probe of every command found,
// one table per class, each case run through the real `hrl`: outputs,
// numbers, YAML/JSON strictness, run names and folders, messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <functional>
#include <regex>

#include "cli_fixture.h"
#include "control/policy_io.h"
#include "sim/motor_commands.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Case {
  std::string what;
  std::string args;                       // "{d}" stands for the test directory
  int status;                             // expected exit status
  std::string message;                    // expected in stderr ("" for none)
  std::function<void()> check = nullptr;  // more expectations after the run
};

class Hardening : public hrlq::testing::CliTest {
 protected:
  std::string D(std::string s) const { return std::regex_replace(s, std::regex("\\{d\\}"), dir_.string()); }
  void RunTable(const std::vector<Case>& cases, const std::string& cwd = "") {
    for (const Case& c : cases) {
      SCOPED_TRACE(c.what + ": hrl " + D(c.args));
      const auto r = Hrl(D(c.args), cwd, 60);
      EXPECT_EQ(r.status, c.status) << r.err;
      if (!c.message.empty()) {
        EXPECT_THAT(r.err, HasSubstr(D(c.message)));
      }
      if (c.status == 2) {
        EXPECT_EQ(Lines(r.err), 1) << "one line: " << r.err;
      }
      if (c.check) c.check();
    }
  }
  // A training config that trains in a fraction of a second; `extra` lines
  // are appended (a repeated key would be refused, so `ars` is a parameter).
  std::string TrainConfig(const std::string& name, const std::string& ars = "", const std::string& extra = "",
                          int iterations = 1) {
    return "name: " + name + "\nmethod: flat\npath: " + Source("paths/path1.yaml") +
           "\nepisode_time_limit_s: 0.2\nars: {top_directions: 1, eval_episodes: 0" +
           (ars.find("num_directions") == std::string::npos ? ", num_directions: 1" : "") +
           (ars.empty() ? "" : ", " + ars) + "}\nmax_iterations: " + std::to_string(iterations) + "\n" + extra;
  }
  std::string Commands(const std::string& rows) const {
    std::string h = "t";
    for (const auto& n : MotorColumnNames()) h += "," + n;
    return h + "\n" + rows;
  }
  void WritePolicy(const std::string& name) const {
    PolicySpec spec;
    spec.method = PolicyMethod::kFlat;
    SavePolicy(HierarchicalPolicy(spec), dir_ / name);
  }
  std::string Manifest(const std::string& run) const { return Read(dir_ / run / "manifest.json"); }
};

// "Billion laughs": 10 levels of 9 aliases, 1.3 kB, 10^9 strings if expanded.
std::string BillionLaughs() {
  std::string s = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i < 10; ++i) {
    s += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) s += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    s += "]\n";
  }
  return s;
}

TEST_F(Hardening, OutputsReplaceOnlyRegularFilesAndNameTheUsersPath) {
  WritePolicy("good.json");
  const std::string good = Read(dir_ / "good.json");
  ASSERT_EQ(::mkfifo(Path("fifo").c_str(), 0600), 0);
  fs::create_symlink(dir_ / "good.json", dir_ / "link.json");
  fs::create_directories(dir_ / "folder");
  Write("t.yaml", TrainConfig("t"));
  auto unchanged = [&] {
    EXPECT_TRUE(fs::is_fifo(dir_ / "fifo"));
    EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
    EXPECT_TRUE(fs::is_directory(dir_ / "folder"));
    EXPECT_EQ(Read(dir_ / "good.json"), good);
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  };
  RunTable({
      {"FIFO", "policy init --method flat --out {d}/fifo", 2, "{d}/fifo: is a FIFO", unchanged},
      {"symlink", "policy init --method flat --out {d}/link.json", 2, "{d}/link.json: is a symbolic link", unchanged},
      {"directory", "sim --gait sine --duration 0.1 --out {d}/folder", 2, "{d}/folder: is a directory", unchanged},
      {"empty name", "policy init --method flat --out ''", 2, "'': the output file name is empty", unchanged},
      {"proc", "policy init --method flat --out /proc/hrlq_probe.json", 2,
       "/proc/hrlq_probe.json: cannot create a file in /proc", unchanged},
      {"under a file", "policy init --method flat --out {d}/good.json/p.json", 2,
       "{d}/good.json/p.json: cannot create its folder", unchanged},
      {"sim FIFO, before simulating", "sim --gait sine --duration 100 --out {d}/fifo", 2, "is a FIFO", unchanged},
      {"run folder is a file", "train {d}/t.yaml --out {d}/good.json --quiet", 2, "{d}/good.json: is not a folder",
       unchanged},
      {"run folder under a file", "train {d}/t.yaml --out {d}/good.json/run --quiet", 2,
       "{d}/good.json/run: cannot create it: {d}/good.json is not a folder", unchanged},
      {"run folder in /proc", "train {d}/t.yaml --out /proc/hrlq_probe_run --quiet", 2,
       "/proc/hrlq_probe_run: cannot create it", unchanged},
      {"eval trajectory FIFO",
       "eval --policy {d}/good.json --path " + Source("paths/path1.yaml") + " --time-limit 0.1 --trajectory {d}/fifo",
       2, "{d}/fifo: is a FIFO", unchanged},
  });
}

TEST_F(Hardening, NumbersNaNInfinitiesSeedsSizesDivergenceDurations) {
  WritePolicy("p.json");
  Write("late.csv", Commands("0,0,0,0,0,0,0,0,0\n4000,0,0,0,0,0,0,0,0\n"));
  Write("never.csv", Commands("0,0,0,0,0,0,0,0,0\n1e17,0,0,0,0,0,0,0,0\n"));
  Write("good.csv", "kept\n");
  Write("tiny_step.yaml", "physics: {time_step_s: 1e-9}\ncontrol_period_s: 0.006\n");
  Write("huge_n.yaml", TrainConfig("huge_n", "num_directions: 1000000000"));
  Write("neg_seed.yaml", TrainConfig("neg_seed", "seed: -1"));
  Write("big_seed.yaml", TrainConfig("big_seed", "seed: 18446744073709551616"));
  Write("nines_seed.yaml", TrainConfig("nines_seed", "seed: 99999999999999999999"));
  Write("diverges.yaml", TrainConfig("diverges", "step_size: 1e308", "", 3));
  Write("window.yaml", TrainConfig("window", "", "expert: {window_steps: 2000000000}\n"));
  std::string grid =
      "experiment: big\nseeds: [1]\ndefaults: {episode_time_limit_s: 0.2}\nstages:\n"
      "  - name: s\n    method: flat\n    path: " +
      Source("paths/path1.yaml") + "\n    grid:\n";
  for (const char* axis : {"ars.step_size", "ars.noise_std", "max_iterations"}) {
    grid += std::string("      ") + axis + ": [";
    for (int i = 1; i <= 40; ++i) grid += (i > 1 ? ", " : "") + std::to_string(i);
    grid += "]\n";
  }
  Write("grid.yaml", grid);
  const std::string eval = "eval --policy {d}/p.json --path " + Source("paths/path1.yaml") + " --time-limit ";
  const std::string seed =
      "eval --policy {d}/p.json --path " + Source("paths/path1.yaml") + " --time-limit 0.1 --seed ";
  RunTable({
      {"duration nan", "sim --gait sine --duration nan --out {d}/o.csv", 2, "--duration: 'nan' is not in [0, 3600]"},
      {"duration inf", "sim --gait sine --duration inf --out {d}/o.csv", 2, "--duration: 'inf' is not in [0, 3600]"},
      {"frequency nan", "sim --gait sine --frequency nan --out {d}/o.csv", 2, "--frequency: 'nan' is not in [0.1, 10]"},
      {"time limit nan", eval + "nan", 2, "--time-limit: 'nan' is not in (0, 3600]"},
      {"time limit inf", eval + "inf", 2, "--time-limit: 'inf' is not in (0, 3600]"},
      {"seed -1", seed + "-1", 2, "--seed: '-1' is not an integer in [0, 2^64)"},
      {"seed 2^64", seed + "18446744073709551616", 2, "is not an integer in [0, 2^64)"},
      {"seed 20 nines", seed + "99999999999999999999", 2, "is not an integer in [0, 2^64)"},
      {"file seed -1", "train {d}/neg_seed.yaml --out {d}/r1 --quiet", 2, "ars.seed: expected a non-negative integer"},
      {"file seed 2^64", "train {d}/big_seed.yaml --out {d}/r2 --quiet", 2,
       "ars.seed: expected a non-negative integer"},
      {"file seed nines", "train {d}/nines_seed.yaml --out {d}/r3 --quiet", 2, "ars.seed"},
      {"num_directions 1e9", "train {d}/huge_n.yaml --out {d}/r4 --quiet", 2,
       "ars.num_directions: must be in [1, 10000], got 1000000000", [&] { EXPECT_FALSE(fs::exists(dir_ / "r4")); }},
      {"window_steps 2e9", "train {d}/window.yaml --out {d}/r5 --quiet", 2, "expert.window_steps"},
      // Refused before training, at the flags' bound (it used to diverge in
      // iteration 1; RunArsIteration's divergence check is tested in ars_test).
      {"step size 1e308", "train {d}/diverges.yaml --out {d}/div --quiet", 2,
       "ars.step_size: must be in (0, 100], got 1e+308", [&] { EXPECT_FALSE(fs::exists(dir_ / "div/policy.json")); }},
      {"command time 4000", "sim --commands {d}/late.csv --out {d}/good.csv", 2,
       "{d}/late.csv:3: t: 4000 s is too late: a run simulates at most 3600 s",
       [&] { EXPECT_EQ(Read(dir_ / "good.csv"), "kept\n"); }},
      {"command time 1e17", "sim --commands {d}/never.csv --out {d}/good.csv", 2, "t: 1e+17 s is too late",
       [&] { EXPECT_EQ(Read(dir_ / "good.csv"), "kept\n"); }},
      {"physics step 1e-9", "sim --gait sine --duration 0.1 --sim-config {d}/tiny_step.yaml --out {d}/o.csv", 2,
       "physics.time_step_s = 1e-09: must be in [1e-05, 0.01]"},
      {"grid of 64000 settings", "batch {d}/grid.yaml --dry-run --results {d}/res", 2,
       "stages[0].grid: 64000 settings (the product of the axes' lengths); at most 10000"},
  });
}

TEST_F(Hardening, YamlAndJsonAreStrictEverywhere) {
  Write("laughs.yaml", BillionLaughs());
  Write("two_docs_train.yaml", TrainConfig("two") + "---\nname: other\n");
  Write("two_docs_sim.yaml", "settle_s: 0.5\n---\nsettle_s: 1\n");
  Write("two_docs_exp.yaml", "experiment: e\nseeds: [1]\nstages:\n  - name: s\n    method: flat\n    path: " +
                                 Source("paths/path1.yaml") + "\n---\nexperiment: f\n");
  Write("nul_path.yaml",
        "name: \"ab\\0cd\"\nwidth_m: 0.5\ncentreline: {points: [[0, 0], [2, 0]]}\n"
        "start: {x: 0, y: 0, yaw_deg: 0}\n");
  WritePolicy("p.json");
  std::string policy = Read(dir_ / "p.json");
  Write("unknown_key.json", "{\n  \"comment\": \"mine\"," + policy.substr(1));
  Write("repeated_key.json", "{\n  \"method\": \"flat\"," + policy.substr(1));
  std::string nul = policy;
  nul.replace(nul.find("\"flat\""), 6, "\"fl\\u0000at\"");
  Write("nul_method.json", nul);
  const std::string zero = "0,0,0,0,0,0,0,0,0\n";
  Write("bom.csv", "\xEF\xBB\xBF" + Commands(zero + "0.1,0,0,0,0,0,0,0,0\n"));
  std::string with_note = "t,note";
  for (const auto& n : MotorColumnNames()) with_note += "," + n;
  Write("note.csv", with_note + "\n0,abc,0,0,0,0,0,0,0,0\n0.1,,0,0,0,0,0,0,0,0\n");
  RunTable({
      {"aliases in an experiment", "batch {d}/laughs.yaml --dry-run", 2,
       "{d}/laughs.yaml:2: YAML aliases (*name) are not supported"},
      {"aliases in a train config", "train {d}/laughs.yaml --quiet", 2, "YAML aliases"},
      {"aliases in a path file", "path check {d}/laughs.yaml", 2, "YAML aliases"},
      {"aliases in a sim config", "sim --gait sine --sim-config {d}/laughs.yaml --out {d}/o.csv", 2, "YAML aliases"},
      {"second document, train", "train {d}/two_docs_train.yaml --out {d}/r --quiet", 2,
       "{d}/two_docs_train.yaml:8: expected one YAML document, got several",
       [&] { EXPECT_FALSE(fs::exists(dir_ / "r")); }},
      {"second document, sim config", "sim --gait sine --sim-config {d}/two_docs_sim.yaml --out {d}/o.csv", 2,
       "{d}/two_docs_sim.yaml:3: expected one YAML document"},
      {"second document, experiment", "batch {d}/two_docs_exp.yaml --dry-run", 2, "expected one YAML document"},
      {"NUL in a quoted name", "path check {d}/nul_path.yaml", 2,
       "{d}/nul_path.yaml:1: control character (code 0) in 'ab'"},
      {"policy: unknown key", "policy show {d}/unknown_key.json", 2, "{d}/unknown_key.json: comment: unknown field"},
      {"policy: NUL in a string", "policy show {d}/nul_method.json", 2,
       "{d}/nul_method.json: method: control character (code 0) in 'fl'"},
      {"policy: repeated key", "policy show {d}/repeated_key.json", 2, "{d}/repeated_key.json: method: repeated field"},
      {"motor CSV with a byte order mark", "sim --commands {d}/bom.csv --duration 0.1 --out {d}/o.csv", 0, ""},
      {"motor CSV: other columns ignored", "sim --commands {d}/note.csv --duration 0.1 --out {d}/o.csv", 0, ""},
  });
}

TEST_F(Hardening, RunNamesAreFolderNamesAndResumeNeverLosesRows) {
  fs::create_directories(dir_ / "w/x/y");
  Write("escape.yaml", TrainConfig("../../../escaped_run"));
  Write("slash.yaml", TrainConfig("a/b"));
  Write("short.yaml", TrainConfig("short"));
  Write("longer.yaml", TrainConfig("short", "", "", 2));
  std::string other = TrainConfig("other", "step_size: 0.5");
  other.replace(other.find(Source("paths/path1.yaml")), Source("paths/path1.yaml").size(), "/no/such/path.yaml");
  Write("other_bad_path.yaml", other);
  ASSERT_EQ(Hrl("train " + Path("short.yaml") + " --out " + Path("run") + " --quiet --threads 1").status, 0);
  const std::string rows = Read(dir_ / "run/progress.csv");
  RunTable(
      {
          {"name climbing out", "train {d}/escape.yaml --quiet", 2,
           "{d}/escape.yaml:1: name: '../../../escaped_run' must be one folder name",
           [&] {
             EXPECT_FALSE(fs::exists(dir_ / "escaped_run"));
             EXPECT_FALSE(fs::exists(dir_ / "w/results"));
           }},
          {"name with a slash", "train {d}/slash.yaml --quiet", 2, "name: 'a/b' must be one folder name"},
          // With --out the name names no folder: a path of folder names (a
          // batch run's own config.yaml) is accepted, '..' in it is not.
          {"name climbing out, with --out", "train {d}/escape.yaml --out {d}/esc --quiet", 2,
           "{d}/escape.yaml:1: name: '../../../escaped_run': '..' is not a folder name",
           [&] { EXPECT_FALSE(fs::exists(dir_ / "esc")); }},
      },
      (dir_ / "w/x/y").string());
  const auto batch_name = Hrl("train " + Path("slash.yaml") + " --out " + Path("slash_run") + " --quiet --threads 1");
  EXPECT_EQ(batch_name.status, 0) << batch_name.err;
  EXPECT_TRUE(fs::exists(dir_ / "slash_run/policy.json"));
  fs::remove(dir_ / "run/progress.csv");
  RunTable({
      {"resume without progress.csv", "train {d}/longer.yaml --out {d}/run --quiet --threads 1", 2,
       "{d}/run/progress.csv: missing, but the checkpoint is at iteration 1",
       [&] { EXPECT_FALSE(fs::exists(dir_ / "run/progress.csv")) << "nothing written"; }},
  });
  Write("run/progress.csv", rows.substr(0, rows.find('\n') + 1));  // the header only
  RunTable({
      {"resume with rows missing", "train {d}/longer.yaml --out {d}/run --quiet --threads 1", 2,
       "{d}/run/progress.csv: has 0 rows for iterations 1 to 1"},
      {"the config's own errors before the folder's", "train {d}/other_bad_path.yaml --out {d}/run --quiet", 2,
       "/no/such/path.yaml: cannot open file"},
  });
  Write("run/progress.csv", rows);
  RunTable({{"with its rows back, the run resumes", "train {d}/longer.yaml --out {d}/run --quiet --threads 1", 0, "",
             [&] { EXPECT_EQ(Lines(Read(dir_ / "run/progress.csv")), 3) << "header and 2 iterations"; }}});
}

TEST_F(Hardening, MessagesNameWhatIsWrong) {
  fs::create_directories(dir_ / "a_dir");
  Write("bad_urdf.yaml", "model: {urdf_file: " + Path("absent.urdf") + "}\n");
  WritePolicy("p.json");
  const std::string eval = "eval --policy {d}/p.json --path " + Source("paths/path1.yaml");
  RunTable({
      {"unknown subcommand", "bogus", 2,
       "unknown subcommand 'bogus' of hrl (known: sim, path, policy, eval, train, batch"},
      {"unknown nested subcommand", "path bogus", 2, "unknown subcommand 'bogus' of hrl path (known: check"},
      {"a directory for a file", "path check {d}/a_dir", 2, "{d}/a_dir: is a directory, not a file"},
      {"a directory for a policy", "policy show {d}/a_dir", 2, "{d}/a_dir: is a directory, not a file"},
      {"bad urdf_file names the config", "sim --gait sine --sim-config {d}/bad_urdf.yaml --out {d}/o.csv", 2,
       "{d}/bad_urdf.yaml:1: model.urdf_file: URDF {d}/absent.urdf: cannot open file"},
      {"range bounds compact", eval + " --time-limit -1e300", 2, "--time-limit: '-1e300' is not in (0, 3600]"},
  });
  const auto r = Hrl(D(eval + " --time-limit -1e300"));
  EXPECT_LT(r.err.size(), 120u) << r.err;
}

}  // namespace
}  // namespace hrlq
