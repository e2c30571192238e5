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
#include <utility>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using hrlq::testing::HrlRun;
using PathCli = hrlq::testing::CliTest;

TEST_F(PathCli, ShippedPathsPass) {
  for (const char* name : {"path1", "path2", "path3", "path1_lr", "path1_l75", "bend_left", "s_right_left"}) {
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

// --sweep: the curvature band of a sweep's commands that do not fall, and
// whether the goal is reachable within it; bad sweeps fail before any work.
TEST_F(PathCli, SweepBandVerdict) {
  const std::string header =
      "set,index,u,v,latent_0,forward_m,left_m,heading_change_rad,path_length_m,mean_speed_mps,turning_rate_radps,"
      "fell_fraction\n";
  // Curvatures -0.6 .. +0.7 1/m (and a fall at 5 1/m, left out): both ways,
  // at 0.3-0.4 m/s.
  const std::string both = Write("both.csv", header +
                                                 "slice,0,-1,0,-1,1,0,-1.2,2,0.3,-0.2,0\n"
                                                 "slice,1,0,0,0,2,0,0,2,0.4,0,0\n"
                                                 "slice,2,1,0,1,1,0,1.4,2,0.3,0.23,0\n"
                                                 "slice,3,1,0,1,1,0,10,2,0.3,1.6,1\n");
  // Left only, 0.35 .. 0.5 1/m: path 2 begins with a right turn.
  const std::string left = Write("left.csv", header +
                                                 "slice,0,-1,0,-1,1,0,0.7,2,0.3,0.1,0\n"
                                                 "slice,1,1,0,1,1,0,1.0,2,0.3,0.2,0\n");
  const std::string path2 = std::string(HRLQ_SOURCE_DIR) + "/paths/path2.yaml";
  const HrlRun r = Hrl("path check '" + path2 + "' --sweep '" + both + "' --sweep '" + left + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("turn_demand: both ways "));
  EXPECT_THAT(r.out, HasSubstr("both.csv: curvature -0.600 .. +0.700 1/m over 3 commands (1 fall); over its steady "
                               "commands, fastest route "));
  EXPECT_THAT(r.out, HasSubstr("of the 20 s limit: reachable\n"));
  EXPECT_THAT(r.out, HasSubstr("left.csv: curvature +0.350 .. +0.500 1/m over 2 commands (0 fall); over its steady "
                               "commands, no route: unreachable\n"));

  // --csv: the same verdicts, one row per sweep; every command fallen is
  // its own verdict; without --sweep it is refused and nothing is written.
  const std::string fallen = Write("fallen.csv", header + "slice,0,-1,0,-1,1,0,0.7,2,0.3,0.1,1\n");
  const std::string table = (dir_ / "routes.csv").string();
  const HrlRun c = Hrl("path check '" + path2 + "' --sweep '" + both + "' --sweep '" + left + "' --sweep '" + fallen +
                       "' --csv '" + table + "'");
  ASSERT_EQ(c.status, 0) << c.err;
  const std::string rows = Read(table);
  EXPECT_THAT(rows, StartsWith("path,sweep,commands,fallen,curvature_min_per_m,curvature_max_per_m,fastest_route_s,"
                               "time_limit_s,verdict\n"));
  EXPECT_THAT(rows, ::testing::ContainsRegex("\npath2,[^,]*both.csv,4,1,-0.6[0-9]*,0.7[0-9]*,[0-9.]+,20,reachable\n"));
  EXPECT_THAT(rows, ::testing::ContainsRegex("\npath2,[^,]*left.csv,2,0,0.35[0-9]*,0.5[0-9]*,inf,20,no_route\n"));
  EXPECT_THAT(rows, HasSubstr("fallen.csv,1,1,NaN,NaN,NaN,20,all_fall\n"));
  const std::string nothing = (dir_ / "nothing.csv").string();
  const HrlRun bare = Hrl("path check '" + path2 + "' --csv '" + nothing + "'");
  EXPECT_EQ(bare.status, 2);
  EXPECT_THAT(bare.err, HasSubstr("--csv: needs at least one --sweep"));
  EXPECT_FALSE(fs::exists(nothing));

  const std::string missing = Write("missing.csv", "set,index,path_length_m,fell_fraction\nslice,0,1,0\n");
  const std::string negative = Write("negative.csv", header + "slice,0,-1,0,-1,1,0,0.7,-2,0.3,0.1,0\n");
  for (const auto& [file, expect] : {std::pair{missing, ":1: heading_change_rad: missing column"},
                                     std::pair{negative, ":2: path_length_m: -2 is negative"}}) {
    const HrlRun bad = Hrl("path check '" + path2 + "' --sweep '" + file + "'");
    EXPECT_EQ(bad.status, 2) << bad.err;
    EXPECT_EQ(Lines(bad.err), 1) << bad.err;
    EXPECT_THAT(bad.err, HasSubstr(file + expect));
    EXPECT_EQ(bad.out, "");
  }
}

// `hrl path generate` writes the profile's path file after validating it; a
// bad segment or a path that would not load writes nothing and keeps what was
// there.
TEST_F(PathCli, GenerateWritesOnlyAValidPath) {
  const std::string file = (dir_ / "made.yaml").string();
  const std::string profile =
      "--segment straight:0.3 --segment left:75:0.9:0.4 --segment straight:0.6 --segment right:65:1.2:0.4 "
      "--segment straight:1.2";
  const HrlRun ok = Hrl("path generate " + profile + " --description 'seventy-five: \"a\" #1' --out '" + file + "'");
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("29 control points, centreline 5.500 m, turning left 78.5 deg, right 68.3 deg"));
  const HrlRun check = Hrl("path check '" + file + "'");
  ASSERT_EQ(check.status, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("name: made\n"));  // the file's stem
  EXPECT_THAT(check.out, HasSubstr("description: seventy-five: \"a\" #1\n"));
  // The same geometry as the shipped candidate path 1, made the same way.
  const HrlRun shipped = Hrl("path check '" + Source("paths/path1_l75.yaml") + "'");
  auto geometry = [](const std::string& out) { return out.substr(out.find("length_m:")); };
  EXPECT_EQ(geometry(check.out), geometry(shipped.out));
  const std::string before = Read(file);
  struct Case {
    std::string args, expect;
  } bad[] = {
      {"--segment straight:1 --segment left:45:1:1",
       "hrl: error: --segment: 'left:45:1:1': the two ramps alone turn 57.3 degrees, more than the turn's 45"},
      {"--segment straight:x", "hrl: error: --segment: 'straight:x': the length must be a number"},
      {"--segment straight:1000 --segment left:360:0.0005:0",
       "hrl: error: --segment: the profile is 13566 m long; at most 10000 m"},
      // A radius of 0.2 m folds a region 0.55 m wide.
      // The error is the profile's; the file it would have been is named as not written.
      {"--segment straight:1 --segment left:90:5:0",
       "hrl: error: --segment: the path these segments make is not valid ("},
  };
  for (const auto& c : bad) {
    const HrlRun r = Hrl("path generate " + c.args + " --out '" + file + "'");
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, StartsWith(c.expect)) << c.args;
    if (c.expect.find("not valid") != std::string::npos) {
      EXPECT_THAT(r.err, HasSubstr("; nothing was written to " + file + "\n")) << r.err;
    }
    EXPECT_EQ(Read(file), before) << c.args;
  }
  EXPECT_EQ(Hrl("path generate --out '" + file + "'").status, 2);  // --segment is required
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
