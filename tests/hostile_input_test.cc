// The classes of failure of the second hostile probe of `hrl` and its
// readers, one table per class, each case run through the real program: no
// input aborts it, inputs are regular files within a size cap, memory is
// bounded up front, every float flag refuses NaN and infinity, numbers read
// from files have the flags' ranges.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <functional>
#include <regex>
#include <sstream>

#include "cli_fixture.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/folder_lock.h"
#include "core/staged_folder.h"
#include "sim/motor_commands.h"

namespace hrlq {
namespace {

// How much slower the sanitizer builds run the program (make sanitize: -O1
// and AddressSanitizer's checks, about 5-8x here), for the one test that
// bounds a command's time: it bounds how the work grows, not the speed.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr int kSanitizerSlowdown = 10;
#else
constexpr int kSanitizerSlowdown = 1;
#endif
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct Case {
  std::string what;
  std::string args;     // "{d}" stands for the test directory, "{s}" for the source tree
  int status;           // expected exit status
  std::string message;  // expected in stderr ("" for none)
  std::function<void()> setup = nullptr;
  std::string cwd = "";  // run in this folder ("" for the test's)
};

class HostileInput : public hrlq::testing::CliTest {
 protected:
  std::string D(std::string s) const {
    s = std::regex_replace(s, std::regex("\\{d\\}"), dir_.string());
    return std::regex_replace(s, std::regex("\\{s\\}"), std::string(HRLQ_SOURCE_DIR));
  }
  // Each case: the expected status, one line of stderr, never a signal or an
  // abort (status -1 or 134), the message.
  void RunTable(const std::vector<Case>& cases, int timeout_s = 60) {
    for (const Case& c : cases) {
      SCOPED_TRACE(c.what + ": hrl " + D(c.args));
      if (c.setup) c.setup();
      const auto r = Hrl(D(c.args), c.cwd, timeout_s);
      EXPECT_EQ(r.status, c.status) << r.err;
      if (!c.message.empty()) {
        EXPECT_THAT(r.err, HasSubstr(D(c.message)));
      }
      if (c.status != 0) {
        // One error line (warnings before it, "hrl: warning: ...", aside).
        std::string errors;
        std::istringstream lines(r.err);
        for (std::string line; std::getline(lines, line);)
          if (line.rfind("hrl: warning:", 0) != 0) errors += line + "\n";
        EXPECT_EQ(Lines(errors), 1) << "one line: " << r.err;
        EXPECT_THAT(r.err, Not(HasSubstr("terminate called"))) << r.err;
      }
    }
  }
  bool HasAnalysis() const { return Hrl("figure --help").status == 0; }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream f(dir_ / name, std::ios::binary);
    f << text;
  }
  // A trajectory CSV of a short real episode with the column `column` of
  // every row after the header set to `value`.
  // clean.csv: a real trajectory of 0.1 s.
  void CleanTrajectory() const {
    ASSERT_EQ(Hrl("policy init --method flat --out " + (dir_ / "flat.json").string()).status, 0);
    ASSERT_EQ(Hrl("eval --policy " + (dir_ / "flat.json").string() + " --path " + Source("paths/path1.yaml") +
                  " --time-limit 0.1 --trajectory " + (dir_ / "clean.csv").string())
                  .status,
              0);
  }
  void TrajectoryWith(const std::string& name, const std::string& column, const std::string& value) const {
    CleanTrajectory();
    std::istringstream in(Read(dir_ / "clean.csv"));
    std::string line, out;
    int col = -1;
    for (int row = 0; std::getline(in, line); ++row) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      if (row == 0) {
        for (size_t i = 0; i < cells.size(); ++i)
          if (cells[i] == column) col = static_cast<int>(i);
        ASSERT_GE(col, 0) << column;
      } else {
        cells[col] = value;
      }
      for (size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
      out += "\n";
    }
    Write(name, out);
  }
};

// No input makes the program abort: the catch-all at main (hrl's Report and
// Terminate: InputError and out-of-memory exit 2, anything else 1, one line),
// HRLQ_CHECK exiting instead of aborting in the program, exceptions kept
// inside OpenMP regions, and figure values checked before drawing.
TEST_F(HostileInput, NoInputAbortsTheProgram) {
  if (!HasAnalysis()) GTEST_SKIP() << "built without the analysis tools";
  ASSERT_EQ(Hrl(D("policy init --method latent --out {d}/latent.json")).status, 0);
  const std::string curves_header =
      "method,stage,env_steps,mean_eval_return,se_eval_return,mean_eval_progress,n_seeds\n";
  RunTable({
      {"means and errors of +-1e308 overflow the band", "figure curves --results {d}/big --out {d}/big.png", 2,
       "{d}/big.png: cannot draw the figure: panel 1: the value",
       [&] {
         fs::create_directories(dir_ / "big");
         std::ofstream(dir_ / "big" / "curves_p.csv")
             << curves_header << "flat,flat_p,100,1e308,1e308,0.5,2\nflat,flat_p,200,-1e308,1e308,0.5,2\n";
       }},
      {"a trajectory at x = 1e308", "figure path --panel {s}/paths/path1.yaml={d}/far.csv --out {d}/far.png", 2,
       "{d}/far.png: cannot draw the figure: panel 1: the value 1e+308",
       [&] { TrajectoryWith("far.csv", "com_x", "1e308"); }},
      {"a latent sweep of 2e9 steps per episode",
       "latent sweep --policy {d}/latent.json --out {d}/sw --steps 2000000000", 2, "--steps"},
      {"a latent sweep of 1e9 cube samples", "latent sweep --policy {d}/latent.json --out {d}/sw --samples 1000000000",
       2, "--samples"},
  });
  EXPECT_FALSE(fs::exists(dir_ / "big.png"));
  EXPECT_FALSE(fs::exists(dir_ / "far.png"));
}

// Every input is read through one bounded opener (ReadFileOrThrow with its
// InputKind, core/atomic_file.h): what is not a regular file is refused
// without being read or waited on, and each kind has a size cap. One case
// per kind of input and way in: a file on the command line, one named inside
// a config, a replay file's entries.
TEST_F(HostileInput, InputsAreRegularFilesWithinTheirSizeCap) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  fs::create_directories(dir_ / "folder");
  // Sparse files just over each cap (no disk blocks): refused from their size.
  auto sparse = [&](const std::string& name, uintmax_t bytes) {
    std::ofstream(dir_ / name) << "x";
    fs::resize_file(dir_ / name, bytes);
  };
  sparse("big.yaml", (4u << 20) + 1);
  sparse("big.json", (16u << 20) + 1);
  sparse("big.csv", (256u << 20) + 1);
  const std::string path1 = Source("paths/path1.yaml");
  auto train_config = [&](const std::string& init) {
    Write("train.yaml", "name: t\nmethod: latent\npath: " + path1 + "\ninit_policy: " + init +
                            "\nfreeze: [low_level]\nmax_iterations: 1\n");
  };
  std::vector<Case> cases = {
      {"a FIFO as a path file", "path check {d}/fifo", 2, "{d}/fifo: is a FIFO; an input must be a regular file"},
      {"a device as a path file", "path check /dev/zero", 2, "/dev/zero: is a device; an input must be a regular file"},
      {"a folder as a path file", "path check {d}/folder", 2, "{d}/folder: is a directory"},
      {"a path file over 4 MiB", "path check {d}/big.yaml", 2,
       "{d}/big.yaml: 4194305 bytes; a config file may have at most 4194304 bytes"},
      {"a FIFO as a policy", "policy show {d}/fifo", 2, "{d}/fifo: is a FIFO"},
      {"a device as a policy", "policy show /dev/zero", 2, "/dev/zero: is a device"},
      {"a policy over 16 MiB", "policy show {d}/big.json", 2, "a policy or checkpoint file may have at most"},
      {"a device as a training config", "train /dev/zero", 2, "/dev/zero: is a device"},
      {"a FIFO as a training config", "train {d}/fifo", 2, "{d}/fifo: is a FIFO"},
      {"a device as init_policy", "train {d}/train.yaml --out {d}/run", 2, "/dev/zero: is a device",
       [&] { train_config("/dev/zero"); }},
      {"a FIFO as init_policy", "train {d}/train.yaml --out {d}/run", 2, "{d}/fifo: is a FIFO",
       [&] { train_config((dir_ / "fifo").string()); }},
      {"a device as a sim config", "sim --gait sine --duration 0.1 --out {d}/s.csv --sim-config /dev/zero", 2,
       "/dev/zero: is a device"},
      {"a device as motor commands", "sim --commands /dev/zero --out {d}/s.csv", 2, "/dev/zero: is a device"},
      {"a CSV over 256 MiB as motor commands", "sim --commands {d}/big.csv --out {d}/s.csv", 2,
       "a CSV file may have at most 268435456 bytes"},
      {"a device as an experiment", "batch /dev/zero --dry-run", 2, "/dev/zero: is a device"},
  };
  if (HasAnalysis()) {
    const std::string sample = Source("analysis/replay/samples/synthetic_run");
    for (const auto& [what, file] : std::vector<std::pair<std::string, std::string>>{
             {"device", "/dev/zero"}, {"FIFO", (dir_ / "fifo").string()}}) {
      cases.push_back({"a " + what + " as a robot log", "log show " + file, 2, file + ": is a"});
      cases.push_back({"a " + what + " as a sysid log", "sysid --robot-log " + file, 2, file + ": is a"});
      cases.push_back({"a " + what + " in a replay file's entries", "replay --replay-file {d}/replay.yaml --out {d}/r",
                       2, file + ": is a", [this, file, sample] {
                         Write("replay.yaml",
                               "policy: " + sample + "/policy.json\npath: " + Source("paths/bend_left.yaml") +
                                   "\nsegments:\n  - name: a\n    runs:\n      - {robot_log: " + file + "}\n");
                       }});
      cases.push_back(
          {"a " + what + " as a replay file", "replay --replay-file " + file + " --out {d}/r", 2, file + ": is a"});
    }
    cases.push_back({"a robot log over 256 MiB", "log show {d}/big.pb", 2, "a robot log may have at most 268435456",
                     [&] { sparse("big.pb", (256u << 20) + 1); }});
  }
  // Each case within seconds: nothing is read for ever or waited on.
  RunTable(cases, 20);
  EXPECT_FALSE(fs::exists(dir_ / "run"));
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

// Memory is bounded by limits checked before anything is allocated: JSON and
// YAML nesting depth (kMaxJsonDepth, kMaxYamlDepth: the strict readers), a
// robot log's steps and motor states counted on the wire (kMaxLogSteps,
// kMaxLogMotorStates), every size flag of the latent sweep (its Problem()).
TEST_F(HostileInput, NestingCountsAndSizeFlagsAreBounded) {
  std::string deep_json = "{\"method\": ";
  for (int i = 0; i < 100000; ++i) deep_json += "{\"a\": ";
  deep_json += "1" + std::string(100000, '}') + "}";
  std::string deep_list = std::string(100000, '[') + std::string(100000, ']');
  std::string deep_yaml = "name: ";
  for (int i = 0; i < 100000; ++i) deep_yaml += "{a: ";
  deep_yaml += "1" + std::string(100000, '}') + "\n";
  std::vector<Case> cases = {
      {"a policy of 10^5 nested objects", "policy show {d}/deep.json", 2, "{d}/deep.json: method.a.a",
       [&] { Write("deep.json", deep_json); }},
      {"a policy of 10^5 nested arrays", "policy show {d}/list.json", 2, "nested deeper than 32 levels",
       [&] { Write("list.json", deep_list); }},
      {"a path of 10^5 nested maps", "path check {d}/deep.yaml", 2, "{d}/deep.yaml:1: nested deeper than 32 levels",
       [&] { Write("deep.yaml", deep_yaml); }},
      {"a training config of 10^5 nested lists", "train {d}/list.yaml", 2, "nested deeper than 32 levels",
       [&] { Write("list.yaml", "name: " + deep_list + "\n"); }},
  };
  if (HasAnalysis()) {
    ASSERT_EQ(Hrl(D("policy init --method latent --out {d}/latent.json")).status, 0);
    // 20 MB of empty steps (field 1, length 0): 10^7 steps on the wire.
    std::string empty_steps;
    for (int i = 0; i < 10000000; ++i) empty_steps += std::string("\x0a\x00", 2);
    // One step of 10^6 empty motor states (its field 5).
    std::string motors;
    for (int i = 0; i < 1000000; ++i) motors += std::string("\x2a\x00", 2);
    std::string one_step = "\x0a";
    for (uint64_t n = motors.size();; n >>= 7) {
      one_step += static_cast<char>((n & 0x7f) | (n >> 7 ? 0x80 : 0));
      if (!(n >> 7)) break;
    }
    one_step += motors;
    cases.push_back({"a robot log of 10^7 empty steps", "log show {d}/steps.pb", 2,
                     "{d}/steps.pb: more than 500000 steps", [this, empty_steps] { Write("steps.pb", empty_steps); }});
    cases.push_back({"a robot step of 10^6 motor states", "log show {d}/motors.pb", 2,
                     "{d}/motors.pb: step 0: more than 64 motor states",
                     [this, one_step] { Write("motors.pb", one_step); }});
    for (const auto& [flag, value] : std::vector<std::pair<std::string, std::string>>{
             {"--steps", "2000000000"}, {"--samples", "1000000000"}, {"--samples", "-1"}, {"--threads", "100000"}})
      cases.push_back({"latent sweep " + flag + " " + value,
                       "latent sweep --policy {d}/latent.json --out {d}/sw " + flag + " " + value, 2, flag});
    cases.push_back({"a latent sweep whose tracks would not fit",
                     "latent sweep --policy {d}/latent.json --out {d}/sw --grid 101 --starts 64 --steps 10000", 2,
                     "track points, more than 10000000"});
  }
  RunTable(cases, 30);
  EXPECT_FALSE(fs::exists(dir_ / "sw"));
}

// A protocol-buffer varint.
std::string Varint(uint64_t v) {
  std::string s;
  for (; v >> 7; v >>= 7) s += static_cast<char>((v & 0x7f) | 0x80);
  return s + static_cast<char>(v);
}
// A MinitaurEpisode of valid steps at the given times (seconds, nanos).
std::string RobotLogAt(const std::vector<std::pair<int64_t, int32_t>>& times) {
  std::string out;
  for (const auto& [sec, ns] : times) {
    const std::string time = "\x08" + Varint(static_cast<uint64_t>(sec)) + "\x10" + Varint(static_cast<uint32_t>(ns));
    std::string step = "\x0a" + Varint(time.size()) + time;
    for (int m = 0; m < 8; ++m) step += std::string("\x2a\x00", 2);
    step += "\x30\x01";
    out += "\x0a" + Varint(step.size()) + step;
  }
  return out;
}

// Numbers read from files have the flags' ranges (core/limits.h, shared by
// the flag checks and the readers): a path's time_limit_s and a training
// config's episode limits at most kMaxEpisodeS like `--time-limit`; a robot
// log's times in [0, kMaxEpisodeS], like the windows of `hrl sysid`.
TEST_F(HostileInput, FileNumbersHaveTheFlagsRanges) {
  const std::string path1 = Read(Source("paths/path1_v1.yaml"));
  auto path_with = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = path1;
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    Write(name, text.replace(at, from.size(), to));
  };
  std::vector<Case> cases = {
      {"a path's time_limit_s of 1e300 s", "path check {d}/long.yaml", 2,
       "{d}/long.yaml:51: time_limit_s: must be in (0, 3600] s, got 1e+300",
       [&] { path_with("long.yaml", "time_limit_s: 20", "time_limit_s: 1e300"); }},
      {"a path's time_limit_s of 3601 s", "path check {d}/hour.yaml", 2, "must be in (0, 3600] s, got 3601",
       [&] { path_with("hour.yaml", "time_limit_s: 20", "time_limit_s: 3601"); }},
      {"path generate --time-limit 3601", "path generate --segment straight:1 --time-limit 3601 --out {d}/g.yaml", 2,
       "--time-limit"},
      {"a training config's episode_time_limit_s of 1e9", "train {d}/t.yaml --out {d}/run", 2,
       "episode_time_limit_s: must be in [0, 3600]",
       [&] {
         Write("t.yaml", "name: t\nmethod: flat\npath: " + Source("paths/path1.yaml") +
                             "\nepisode_time_limit_s: 1e9\nmax_iterations: 1\n");
       }},
  };
  if (HasAnalysis()) {
    for (const auto& [what, times] : std::vector<std::pair<std::string, std::vector<std::pair<int64_t, int32_t>>>>{
             {"a step at t = 1e9 s", {{0, 0}, {1000000000, 0}}},
             {"a step at 2^63 - 1 s", {{0, 0}, {INT64_MAX, 0}}},
             {"a step at a negative time", {{-5, 0}, {0, 0}}},
         }) {
      const std::string file = "log" + std::to_string(cases.size()) + ".pb";
      const std::string log = RobotLogAt(times);
      cases.push_back({what + " (log show)", "log show {d}/" + file, 2, "{d}/" + file + ": step ",
                       [this, file, log] { Write(file, log); }});
      cases.push_back({what + " (replay)",
                       "replay --robot-log {d}/" + file + " --policy {d}/flat.json --path " +
                           Source("paths/path1.yaml") + " --out {d}/r",
                       2, "s is outside [0, 3600] s", [this] {
                         ASSERT_EQ(Hrl("policy init --method flat --out " + (dir_ / "flat.json").string()).status, 0);
                       }});
    }
  }
  RunTable(cases, 30);
  EXPECT_FALSE(fs::exists(dir_ / "r"));
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

// Contradictions are refused, never resolved by "the last wins": a capture's
// directive given twice (ParseMocapCsv), a parameter fitted twice
// (SysIdOptions::IsValid), a replay segment ending before the path begins
// (ReadReplayFile), ARS step sizes and noise beyond the flags' bounds
// (ArsOptions::IsValid, kMaxArsStepSize and kMaxArsNoiseStd).
TEST_F(HostileInput, ContradictionsAreRefused) {
  auto train = [&](const std::string& ars) {
    Write("t.yaml", "name: t\nmethod: flat\npath: " + Source("paths/path1.yaml") +
                        "\nepisode_time_limit_s: 0.2\nars: {num_directions: 1, top_directions: 1, eval_episodes: 0, " +
                        ars + "}\nmax_iterations: 1\n");
  };
  std::vector<Case> cases = {
      {"ARS step size 1e300", "train {d}/t.yaml --out {d}/run", 2, "step_size: must be in (0, 100], got 1e+300",
       [&] { train("step_size: 1e300"); }},
      {"ARS noise 1e300", "train {d}/t.yaml --out {d}/run", 2, "noise_std: must be in (0, 100], got 1e+300",
       [&] { train("noise_std: 1e300"); }},
  };
  if (HasAnalysis()) {
    const std::string sample = Source("analysis/replay/samples/synthetic_run");
    const std::string mocap = Read(sample + "/mocap.csv");
    cases.push_back({"a capture declaring its units twice", "log show {d}/twice.csv", 2,
                     "{d}/twice.csv:4: units: declared again (first on line 3)", [this, mocap] {
                       Write("twice.csv", std::string(mocap).insert(mocap.find("# up"), "# units: m\n"));
                     }});
    cases.push_back({"a sysid parameter given twice",
                     "sysid --robot-log " + sample + "/robot_log.pb --params kp,strength,kp", 2,
                     "parameter 'kp' given twice"});
    cases.push_back({"a replay segment ending at -1 m", "replay --replay-file {d}/replay.yaml --out {d}/r", 2,
                     "segments[0].end_m: must be in [0, 1e6] m, got -1", [this, sample] {
                       Write("replay.yaml",
                             "policy: " + sample + "/policy.json\npath: " + Source("paths/bend_left.yaml") +
                                 "\nsegments:\n  - name: a\n    end_m: -1\n    runs:\n      - {robot_log: " + sample +
                                 "/robot_log.pb}\n");
                     }});
  }
  RunTable(cases, 60);
  EXPECT_FALSE(fs::exists(dir_ / "run"));
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

// A run that failed at its final write (here eval_trajectory.csv, a folder in
// the way) and is run again once the cause is gone trains nothing more: its
// final evaluation is the one in progress.csv (FinalFromProgress), on the
// console and in the manifest, not 0.
TEST_F(HostileInput, AResumeAfterAFailedFinalWriteReportsTheRealFinalReturn) {
  Write("t.yaml", "name: t\nmethod: flat\npath: " + Source("paths/path1.yaml") +
                      "\nepisode_time_limit_s: 0.3\nars: {num_directions: 1, top_directions: 1, eval_episodes: 1}\n"
                      "max_iterations: 2\n");
  fs::create_directories(dir_ / "run" / "eval_trajectory.csv");
  ASSERT_EQ(Hrl(D("train {d}/t.yaml --out {d}/run --threads 1"), "", 120).status, 2);
  fs::remove(dir_ / "run" / "eval_trajectory.csv");
  const auto r = Hrl(D("train {d}/t.yaml --out {d}/run --threads 1"), "", 120);
  ASSERT_EQ(r.status, 0) << r.err;
  // The last row's eval_return, as the program prints it.
  std::istringstream csv(Read(dir_ / "run" / "progress.csv"));
  std::string header, line, last;
  std::getline(csv, header);
  while (std::getline(csv, line))
    if (!line.empty()) last = line;
  std::vector<std::string> names, cells;
  for (std::stringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  for (std::stringstream l(last); std::getline(l, line, ',');) cells.push_back(line);
  const auto col = std::find(names.begin(), names.end(), "eval_return") - names.begin();
  ASSERT_LT(static_cast<size_t>(col), cells.size());
  const double final_return = std::stod(cells[col]);
  ASSERT_NE(final_return, 0.0) << "the test needs a non-zero evaluation";
  EXPECT_THAT(r.out + r.err, HasSubstr(fmt::format("final eval return {:.3f}", final_return)));
  const auto manifest = nlohmann::json::parse(Read(dir_ / "run" / "manifest.json"));
  EXPECT_EQ(manifest["status"], "finished");
  // As exact as progress.csv's text holds it.
  EXPECT_NEAR(manifest["final_eval_return"].get<double>(), final_return, 1e-9 * std::abs(final_return));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "run" / "eval_trajectory.csv"));
}

// One writer per folder (FolderLock, core/folder_lock.h): while a process
// holds a run, results or render folder, `hrl train`, `hrl batch` and `hrl
// render` into it stop at once with "folder in use by process P on host H";
// once it is released they run, and leave no lock file behind.
TEST_F(HostileInput, OneWriterPerFolder) {
  char host[256] = {0};
  ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
  const std::string holder = fmt::format("folder in use by process {} on host {}", ::getpid(), host);
  Write("t.yaml", "name: t\nmethod: flat\npath: " + Source("paths/path1.yaml") +
                      "\nepisode_time_limit_s: 0.2\nars: {num_directions: 1, top_directions: 1, eval_episodes: 0}\n"
                      "max_iterations: 1\n");
  {
    const FolderLock held(dir_ / "run");
    EXPECT_THROW(FolderLock(dir_ / "run"), InputError);  // a second holder, even in this process
    const FolderLock results(dir_ / "res");
    std::vector<Case> cases = {
        {"train into a held run folder", "train {d}/t.yaml --out {d}/run", 2, "{d}/run: " + holder},
        {"batch into a held results folder",
         "batch " + Source("bench/experiments/smoke_all.yaml") + " --results {d}/res --threads 1", 2,
         "{d}/res: " + holder, nullptr, HRLQ_SOURCE_DIR},
    };
    if (HasAnalysis()) {
      CleanTrajectory();
      fs::create_directories(dir_ / "frames");
      cases.push_back({"render into a held folder",
                       "render --replay {d}/clean.csv --path " + Source("paths/path1.yaml") +
                           " --out {d}/frames --fps 10 --width 64 --height 48",
                       2, "{d}/frames: folder in use by process", [] {}});
    }
    const FolderLock frames(dir_ / "frames");
    RunTable(cases, 60);
    EXPECT_FALSE(fs::exists(dir_ / "run" / "manifest.json"));
    EXPECT_TRUE(fs::is_empty(dir_ / "frames") || !fs::exists(dir_ / "frames" / "frame_00000.png"));
  }
  const auto r = Hrl(D("train {d}/t.yaml --out {d}/run --threads 1"), "", 120);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "run" / "manifest.json"));
  EXPECT_FALSE(fs::exists(FolderLock::LockFileOf(dir_ / "run")));
  EXPECT_EQ(FolderLock::LockFileOf(dir_ / "run"), dir_ / ".run.hrl.lock");
}

// A multi-file result is written into a staging folder and swapped in whole
// (StagedFolder, core/staged_folder.h; used by render, replay and latent
// sweep): unfinished, the old result stays as it was and the staging folder
// goes; one left by a killed process is removed by the next writer.
TEST_F(HostileInput, MultiFileOutputsAreStaged) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "old_a.txt") << "old a";
  std::ofstream(out / "old_b.txt") << "old b";
  auto staging_left = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.path().filename().string().rfind(".out.staging.", 0) == 0;
    return n;
  };
  {
    StagedFolder staged(out);
    std::ofstream(staged.dir() / "new_a.txt") << "new a";
    // Not committed (an error half-way): the old result is untouched.
  }
  EXPECT_EQ(Read(out / "old_a.txt"), "old a");
  EXPECT_FALSE(fs::exists(out / "new_a.txt"));
  EXPECT_EQ(staging_left(), 0);
  {
    StagedFolder staged(out);
    std::ofstream(staged.dir() / "new_a.txt") << "new a";
    staged.Commit();
  }
  EXPECT_EQ(Read(out / "new_a.txt"), "new a");
  EXPECT_FALSE(fs::exists(out / "old_a.txt"));  // whole, never mixed
  EXPECT_FALSE(fs::exists(out / "old_b.txt"));
  EXPECT_EQ(staging_left(), 0);
  // A first result: a plain rename; a file in the way is refused.
  {
    StagedFolder staged(dir_ / "fresh");
    std::ofstream(staged.dir() / "x") << "x";
    staged.Commit();
  }
  EXPECT_EQ(Read(dir_ / "fresh" / "x"), "x");
  std::ofstream(dir_ / "file") << "f";
  EXPECT_THROW(StagedFolder(dir_ / "file"), InputError);
  // A staging folder of a process of this host that no longer runs is
  // removed by the next writer.
  const std::string host = TemporaryNamePrefix(out).substr(std::string("out.tmp.").size());
  int dead = 0;
  for (int pid = 4194301; pid > 4000000 && !dead; --pid)
    if (::kill(pid, 0) != 0 && errno == ESRCH) dead = pid;
  ASSERT_GT(dead, 0);
  const fs::path stale = dir_ / (".out.staging." + host + std::to_string(dead));
  fs::create_directories(stale);
  { StagedFolder staged(out); }
  EXPECT_FALSE(fs::exists(stale));

  // Through the program: a render stopped by SIGTERM leaves either the old
  // frames or all the new ones, and no staging folder after the next run.
  if (!HasAnalysis()) return;
  ASSERT_EQ(Hrl(D("policy init --method flat --out {d}/flat.json")).status, 0);
  ASSERT_EQ(Hrl(D("eval --policy {d}/flat.json --path " + Source("paths/path1.yaml") +
                  " --time-limit 3 --trajectory {d}/traj.csv"))
                .status,
            0);
  const std::string render = "render --replay {d}/traj.csv --path " + Source("paths/path1.yaml") +
                             " --out {d}/frames --fps 60 --width 64 --height 48 --frames";
  ASSERT_EQ(Hrl(D(render + " --composite 0")).status, 0);
  std::vector<std::string> first;
  for (const auto& e : fs::directory_iterator(dir_ / "frames")) first.push_back(e.path().filename().string());
  std::sort(first.begin(), first.end());
  ASSERT_GT(first.size(), 20u);
  const std::string frame0 = Read(dir_ / "frames" / first[0]);
  // Stopped after 1 s, with a composite added so the new result differs.
  Hrl(D(render + " --composite 3"), "", 1);  // timeout sends SIGTERM after 1 s
  std::vector<std::string> now;
  for (const auto& e : fs::directory_iterator(dir_ / "frames")) now.push_back(e.path().filename().string());
  std::sort(now.begin(), now.end());
  if (fs::exists(dir_ / "frames" / "composite.png")) {
    EXPECT_EQ(now.size(), first.size() + 1);  // all of the new result
  } else {
    EXPECT_EQ(now, first);  // all of the old one
    EXPECT_EQ(Read(dir_ / "frames" / first[0]), frame0);
  }
  ASSERT_EQ(Hrl(D(render + " --composite 0")).status, 0);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".staging."), std::string::npos) << e.path();

  // A figure in several formats is one output (SaveFigureFiles): its PDF
  // refused (a folder in its place) leaves the PNG as it was.
  Write("fig.png", "old figure");
  fs::create_directories(dir_ / "fig.pdf");
  const auto fig = Hrl(D("figure path --panel " + Source("paths/path1.yaml") + " --out {d}/fig.png --out {d}/fig.pdf"));
  EXPECT_EQ(fig.status, 2) << fig.err;
  EXPECT_THAT(fig.err, HasSubstr("fig.pdf"));
  EXPECT_EQ(Read(dir_ / "fig.png"), "old figure");
  fs::remove(dir_ / "fig.pdf");
  const auto fig2 =
      Hrl(D("figure path --panel " + Source("paths/path1.yaml") + " --out {d}/fig.png --out {d}/fig.pdf"));
  EXPECT_EQ(fig2.status, 0) << fig2.err;
  EXPECT_NE(Read(dir_ / "fig.png"), "old figure");
  EXPECT_TRUE(fs::is_regular_file(dir_ / "fig.pdf"));
}

// The video is a file of the output folder: a path out of it is refused; a
// link or folder in the old result's place is replaced with the result, the
// link's target untouched.
TEST_F(HostileInput, TheVideoFollowsTheOutputRules) {
  if (!HasAnalysis()) GTEST_SKIP() << "built without the analysis tools";
  CleanTrajectory();
  const std::string render = "render --replay {d}/clean.csv --path " + Source("paths/path1.yaml") +
                             " --out {d}/frames --fps 10 --width 64 --height 48 --no-frames";
  RunTable({
      {"a video up and out", render + " --video ../x.mp4", 2, "--video: '../x.mp4' must be a file name inside --out"},
      {"an absolute video path", render + " --video {d}/x.mp4", 2, "must be a file name inside --out"},
      {"a video in a subfolder", render + " --video a/x.mp4", 2, "must be a file name inside --out"},
  });
  EXPECT_FALSE(fs::exists(dir_ / "x.mp4"));
  fs::create_directories(dir_ / "frames");
  std::ofstream(dir_ / "target") << "keep";
  fs::create_symlink(dir_ / "target", dir_ / "frames" / "v.avi");
  const auto r = Hrl(D(render + " --video v.avi"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Read(dir_ / "target"), "keep");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir_ / "frames" / "v.avi")));
  fs::remove(dir_ / "frames" / "v.avi");
  fs::create_directories(dir_ / "frames" / "v.avi");
  const auto r2 = Hrl(D(render + " --video v.avi"));
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "frames" / "v.avi"));
}

// Checks that came too late: a marker layout's positions are bounded when it
// is read (kMaxMarkerOffsetM), so a 1e300 m layout is one line before any
// solver runs.
TEST_F(HostileInput, ALayoutIsCheckedWhenRead) {
  if (!HasAnalysis()) GTEST_SKIP() << "built without the analysis tools";
  const std::string sample = Source("analysis/replay/samples/synthetic_run");
  std::string layout = Read(sample + "/layout.yaml");
  const std::string first = "[0.15, 0.05, 0.05]";
  ASSERT_NE(layout.find(first), std::string::npos);
  layout.replace(layout.find(first), first.size(), "[1e300, 0.05, 0.05]");
  Write("layout.yaml", layout);
  RunTable({{"a layout at 1e300 m", "log show " + sample + "/mocap.csv --layout {d}/layout.yaml", 2,
             "{d}/layout.yaml:6: markers[0].position: 1e+300 m is beyond 2 m of the body frame's origin"},
            {"a replay with it",
             "replay --robot-log " + sample + "/robot_log.pb --mocap " + sample +
                 "/mocap.csv --layout {d}/layout.yaml --policy " + sample + "/policy.json --path " +
                 Source("paths/bend_left.yaml") + " --out {d}/r",
             2, "m is beyond 2 m of the body frame's origin"}});
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

// Checks come before the work, and the work scales with the input: an
// output path the file system cannot hold (with the staging, lock and
// temporary names beside it) is refused when the flag is read
// (OutputPathCheck, attached by RegisterAll to every output flag) or when a
// batch plans its run folders (RunDir), before anything trains or runs; a
// long capture aligns in time linear in its length (the offset search looks
// only at the frames within the robot log's span).
TEST_F(HostileInput, ChecksComeBeforeTheWorkAndTheWorkScales) {
  const std::string long_name(300, 'a');
  std::vector<Case> cases = {
      {"eval --trajectory with a 300-byte name",
       "eval --policy {d}/flat.json --path " + Source("paths/path1.yaml") + " --trajectory {d}/" + long_name + ".csv",
       2, "--trajectory: its name 'aaaa",
       [&] { ASSERT_EQ(Hrl("policy init --method flat --out " + (dir_ / "flat.json").string()).status, 0); }},
      {"train --out with a 300-byte name", "train {d}/t.yaml --out {d}/" + long_name, 2, "at most 160 per name",
       [&] {
         Write("t.yaml", "name: t\nmethod: flat\npath: " + Source("paths/path1.yaml") + "\nmax_iterations: 1\n");
       }},
      {"batch --results with a 300-byte name",
       "batch " + Source("bench/experiments/smoke.yaml") + " --results {d}/" + long_name + " --dry-run", 2,
       "--results: its name", nullptr, std::string(HRLQ_SOURCE_DIR)},
      {"an experiment's results_dir with a 300-byte name", "batch {d}/e.yaml --dry-run", 2,
       "run folder s/N2_b1_lr0.02_nu0.03/seed1: its name 'aaaa",
       [&] {
         Write("e.yaml", "experiment: e\nresults_dir: " + (dir_ / long_name).string() +
                             "\nseeds: [1]\ndefaults:\n  max_iterations: 1\n  ars: {num_directions: 2, "
                             "top_directions: 1, step_size: 0.02, noise_std: 0.03}\nstages:\n  - name: s\n    "
                             "method: flat\n    path: " +
                             Source("paths/path1.yaml") + "\n");
       }},
  };
  // An output file that names a folder is refused when the flag is read,
  // not after the work (before: hrl sysid fitted for seconds, then failed
  // on --sim-out).
  fs::create_directories(dir_ / "a_folder");
  cases.push_back({"eval --trajectory naming a folder",
                   "eval --policy {d}/flat.json --path " + Source("paths/path1.yaml") + " --trajectory {d}/a_folder", 2,
                   "a_folder: is a directory"});
  cases.push_back({"policy init --out naming a folder", "policy init --method flat --out {d}/a_folder", 2,
                   "a_folder: is a directory"});
  if (HasAnalysis())
    cases.push_back({"sysid --sim-out naming a folder",
                     "sysid --robot-log " + Source("analysis/replay/samples/synthetic_run/robot_log.pb") +
                         " --params strength --fit-end 0.6 --test-end 0.9 --sim-out {d}/a_folder",
                     2, "--sim-out: {d}/a_folder: is a directory"});
  RunTable(cases, 30);
  std::error_code ec;  // the name is too long to ask about: nothing may be there
  EXPECT_FALSE(fs::exists(dir_ / long_name, ec));
  if (!HasAnalysis()) return;
  // A capture of 400,000 rows (the sample's motion repeated, 35 minutes of
  // capture clock) against the sample's 15 s robot log: before, the offset
  // search visited every frame for every candidate offset (10^5 rows 3.7 s,
  // 4 x 10^5 rows 31.9 s and growing quadratically); now about 5 s, well
  // within the 20 s this case is given (a bound on stalling, not a speed
  // target: that is bench/).
  const std::string sample = Source("analysis/replay/samples/synthetic_run");
  std::istringstream in(Read(sample + "/mocap.csv"));
  std::string header, line;
  std::vector<std::pair<double, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#' || line.rfind("time", 0) == 0) {
      header += line + "\n";
      continue;
    }
    const size_t comma = line.find(',');
    rows.push_back({std::stod(line.substr(0, comma)), line.substr(comma)});
  }
  ASSERT_GT(rows.size(), 1000u);
  const double span = rows.back().first - rows.front().first + 0.01;
  std::string capture = header;
  for (size_t k = 0; k < 400000; ++k)
    capture += fmt::format("{:.6f}{}\n", rows[k % rows.size()].first + static_cast<double>(k / rows.size()) * span,
                           rows[k % rows.size()].second);
  Write("long_capture.csv", capture);
  const auto r = Hrl(D("replay --robot-log " + sample + "/robot_log.pb --mocap {d}/long_capture.csv --layout " +
                       sample + "/layout.yaml --policy " + sample + "/policy.json --path " +
                       Source("paths/bend_left.yaml") + " --sim-runs 1 --out {d}/long_replay"),
                     "", 20 * kSanitizerSlowdown);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "long_replay"));
}

// The smaller ones: a capture with a UTF-8 byte-order mark is read as a
// capture; a control character from a file is never echoed into the error
// line (main prints \xNN).
TEST_F(HostileInput, SmallerOnes) {
  if (!HasAnalysis()) GTEST_SKIP() << "built without the analysis tools";
  const std::string sample = Source("analysis/replay/samples/synthetic_run");
  Write("bom.csv", "\xEF\xBB\xBF" + Read(sample + "/mocap.csv"));
  const auto bom = Hrl(D("log show {d}/bom.csv"));
  EXPECT_EQ(bom.status, 0) << bom.err;
  EXPECT_THAT(bom.out, HasSubstr("motion capture"));
  std::string commands = "t";
  for (const auto& n : MotorColumnNames()) commands += "," + n;
  Write("nul.csv", commands + "\n0,1,2,3,4,5,6,7,8\n1," + std::string("1\0\x1b[2J", 6) + ",2,3,4,5,6,7,8\n");
  const auto nul = Hrl(D("sim --commands {d}/nul.csv --out {d}/s.csv"));
  EXPECT_EQ(nul.status, 2) << nul.err;
  EXPECT_EQ(Lines(nul.err), 1) << nul.err;
  for (char c : nul.err) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << static_cast<int>(c);

  // Missing folders on an output's path are created (README: as mkdir -p);
  // a file where a folder should be is reported, naming the output.
  EXPECT_EQ(Hrl(D("policy init --method flat --out {d}/new/policies/flat.json")).status, 0);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "new/policies/flat.json"));
  const auto traj = Hrl(D("eval --policy {d}/new/policies/flat.json --path " + Source("paths/path1.yaml") +
                          " --time-limit 0.1 --trajectory {d}/new/trajectories/t.csv"));
  EXPECT_EQ(traj.status, 0) << traj.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "new/trajectories/t.csv"));
  const auto fig = Hrl(D("figure path --panel " + Source("paths/path1.yaml") + " --out {d}/new/figures/p.png"));
  EXPECT_EQ(fig.status, 0) << fig.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "new/figures/p.png"));
  Write("in_the_way", "a file");
  RunTable({{"a file where the output's folder should be", "policy init --method flat --out {d}/in_the_way/flat.json",
             2, "{d}/in_the_way/flat.json"}});

  // A jump in time between neighbouring valid steps is a gap (it was
  // "gaps: 0": only invalid steps made one).
  Write("jump.pb", RobotLogAt({{0, 0}, {0, 10000000}, {0, 20000000}, {0, 30000000}, {3000, 0}, {3000, 10000000}}));
  const auto jump = Hrl(D("log show {d}/jump.pb"));
  EXPECT_EQ(jump.status, 0) << jump.err;
  EXPECT_THAT(jump.out, HasSubstr("gaps: 1 ("));
  EXPECT_THAT(jump.out, HasSubstr("before step 4: 2999.970 s between valid steps"));

  // A replay file's segment offset that moves the start off the path names
  // the file, the line and the field.
  std::string replay = Read(sample + "/replay.yaml");
  const std::string offset = "offset_m: [0.4, 0.0]";
  ASSERT_NE(replay.find(offset), std::string::npos);
  replay.replace(replay.find(offset), offset.size(), "offset_m: [40.0, 0.0]");
  replay = std::regex_replace(replay, std::regex("(robot_log|mocap|layout|policy): ([a-z_]+\\.[a-z]+)"),
                              "$1: " + sample + "/$2");
  replay = std::regex_replace(replay, std::regex("path: \\S+"), "path: " + Source("paths/bend_left.yaml"));
  Write("replay.yaml", replay);
  RunTable({{"a replay file's offset off the path", "replay --replay-file {d}/replay.yaml --out {d}/r", 2,
             "{d}/replay.yaml:15: segments[1].offset_m: the shifted start"}});
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

// Every float flag of every command refuses NaN, infinity and a number that
// overflows a double, whatever the command's other flags: the flags come from
// the program's own help (every subcommand, recursively), so a new float flag
// is tested without being listed here. RegisterAll also refuses to start if
// one lacks the shared checks (cli/flag_checks.h, FloatFlagWithoutCheck).
TEST_F(HostileInput, EveryFloatFlagRefusesNanAndInfinity) {
  struct Flag {
    std::string command, name;
    int values = 1;
  };
  std::vector<Flag> flags;
  std::vector<std::string> todo = {""};
  const std::regex option(R"(^\s+(?:-\w,)?(--[\w-]+)\s+FLOAT\b.*?(?:x (\d+))?\s*$)");
  while (!todo.empty()) {
    const std::string cmd = todo.back();
    todo.pop_back();
    const auto help = Hrl(cmd + " --help");
    ASSERT_EQ(help.status, 0) << cmd << ": " << help.err;
    std::istringstream in(help.out);
    bool subcommands = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("Subcommands:", 0) == 0) {
        subcommands = true;
        continue;
      }
      if (line.empty() || line[0] != ' ') subcommands = false;
      std::smatch m;
      if (subcommands && std::regex_search(line, m, std::regex(R"(^  (\S+))")))
        todo.push_back(cmd.empty() ? m[1].str() : cmd + " " + m[1].str());
      else if (std::regex_search(line, m, option))
        flags.push_back({cmd, m[1].str(), m[2].matched ? std::stoi(m[2].str()) : 1});
    }
  }
  // The enumeration found the flags it must (not a vacuous pass).
  auto has = [&](const std::string& cmd, const std::string& name) {
    return std::any_of(flags.begin(), flags.end(), [&](const Flag& f) { return f.command == cmd && f.name == name; });
  };
  EXPECT_TRUE(has("eval", "--time-limit"));
  EXPECT_TRUE(has("path unicycle", "--step-size"));
  if (HasAnalysis()) {
    EXPECT_TRUE(has("render", "--fps"));
    EXPECT_TRUE(has("emulate-hardware", "--clock-offset"));
    EXPECT_TRUE(has("emulate-hardware", "--frame-shift"));
    EXPECT_GE(flags.size(), 30u);
  }
  // NaN and infinity for every flag; -inf and an overflowing number for the
  // first (the same shared check, which every float flag carries: above).
  for (size_t i = 0; i < flags.size(); ++i)
    for (const std::string& v :
         i == 0 ? std::vector<std::string>{"nan", "inf", "-inf", "1e999"} : std::vector<std::string>{"nan", "inf"}) {
      const Flag& f = flags[i];
      std::string args = f.command + " " + f.name;
      for (int k = 0; k < f.values; ++k) args += " " + v;
      SCOPED_TRACE("hrl " + args);
      const auto r = Hrl(args, "", 30);
      EXPECT_EQ(r.status, 2) << r.err;
      EXPECT_EQ(Lines(r.err), 1) << r.err;
      EXPECT_THAT(r.err, HasSubstr(f.name)) << r.err;
      EXPECT_THAT(r.err, HasSubstr("'" + v + "'")) << r.err;
    }
}

}  // namespace
}  // namespace hrlq
