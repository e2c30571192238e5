// Runs the real `hrl path check` on good and bad files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "cli_fixture.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using hrlq::testing::HrlRun;
using PathCli = hrlq::testing::CliTest;

TEST_F(PathCli, ShippedPathsPass) {
  for (const char* name : {"path1", "path2"}) {
    const HrlRun r = Hrl(std::string("path check '") + HRLQ_SOURCE_DIR + "/paths/" + name + ".yaml'");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_THAT(r.out, HasSubstr(std::string("name: ") + name + "\n"));
    for (const char* key : {"length_m: ", "width_m: ", "start: x 0.000 m, y 0.000 m, yaw 0.0 deg", "goal: ",
                            "goal_radius_m: ", "time_limit_s: ", "samples: ", "min_radius_m: ", "turning_deg: left "})
      EXPECT_THAT(r.out, HasSubstr(key));
  }
}

TEST_F(PathCli, BadFilesExitWithStatus2AndOneLine) {
  const std::string ok_start = "start: {x: 0, y: 0, yaw_deg: 0}\n";
  struct Case {
    std::string name, text, expect;  // expect: what follows "hrl: error: FILE"
  } cases[] = {
      {"syntax.yaml", "width_m: [0.5\ncentreline: {points: [[0, 0], [1, 0]]}\n" + ok_start, ":2: YAML syntax error"},
      {"unknown.yaml", "width_m: 0.5\nwidth: 1\ncentreline: {points: [[0, 0], [1, 0]]}\n" + ok_start,
       ":2: width: unknown field"},
      {"nan.yaml", "width_m: .nan\ncentreline: {points: [[0, 0], [1, 0]]}\n" + ok_start,
       ":1: width_m: must be a finite number"},
      {"overlap.yaml",
       "width_m: 0.5\ncentreline:\n  points:\n    - [0, 0]\n    - [3, 0]\n    - [3, 2]\n"
       "    - [1, 2]\n    - [1, 0.4]\n" +
           ok_start,
       ":8: centreline.points[4]: the region overlaps itself"},
      {"start.yaml", "width_m: 0.5\ncentreline: {points: [[0, 0], [1, 0]]}\nstart: {x: 0.5, y: 1, yaw_deg: 0}\n",
       ":3: start: (0.500, 1.000) is outside the path region"},
  };
  for (const auto& c : cases) {
    const std::string file = Write(c.name, c.text);
    const HrlRun r = Hrl("path check '" + file + "'");
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << c.name << ": " << r.err;
    EXPECT_THAT(r.err, StartsWith("hrl: error: " + file + c.expect)) << c.name;
    EXPECT_EQ(r.out, "") << c.name;
  }
  const HrlRun missing = Hrl("path check '" + (dir_ / "absent.yaml").string() + "'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(Lines(missing.err), 1) << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("absent.yaml: cannot open file"));
}

TEST_F(PathCli, HelpAndUsage) {
  const HrlRun help = Hrl("path check --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_THAT(help.out, HasSubstr("FILE"));
  EXPECT_THAT(help.out, HasSubstr("paths/README.md"));
  EXPECT_EQ(Hrl("path check").status, 2);  // FILE is required
  EXPECT_EQ(Hrl("path").status, 2);        // a subcommand is required
}

}  // namespace
