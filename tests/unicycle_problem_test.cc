// The paper's high level over an ideal steering low level
// (learn/unicycle_problem.h): the kinematics, the decisions, ARS on it, and
// `hrl path unicycle`.
#include "learn/unicycle_problem.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cli_fixture.h"
#include "core/atomic_file.h"
#include "path_specs.h"

namespace hrlq {
namespace {

using hrlq::testing::Polyline;
using ::testing::HasSubstr;

ObsNormalisation Identity() { return {Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4)}; }

// Zero weights: command 0, so the unicycle walks straight; on a straight
// path it reaches the goal after (length - goal radius) / speed.
TEST(UnicycleProblem, ZeroWeightsWalkStraightToTheGoal) {
  PathSpec spec = Polyline({{-0.3, 0}, {2.0, 0}});
  auto path = Path::Create(spec);
  UnicycleOptions o;
  o.speed_mps = 0.5;
  const UnicycleProblem problem(path, o);
  const UnicycleEpisode e = problem.Run(Eigen::VectorXd::Zero(8), Identity(), true);
  EXPECT_EQ(e.termination, Termination::kGoal);
  EXPECT_TRUE(e.outcome.success);
  // From the start at x = -0.3, the goal disc (radius 0.25) is entered at
  // x = 1.75: 2.05 m, 684 steps of 3 mm; the return is the distance gained.
  EXPECT_EQ(e.outcome.env_steps, 684);
  EXPECT_NEAR(e.outcome.episode_return, 684 * 0.5 * 0.006, 1e-9);
  // Decisions every 400 steps (duration output 0): at steps 0 and 400.
  EXPECT_EQ(e.decisions, 2);
  EXPECT_EQ(e.outcome.obs_stats.count(), e.outcome.env_steps);
}

// The path frame (offset, arc length, heading error) does not change when
// the whole task is turned, the pose does; on a path along +x it is the pose
// with the arc length for x (the centreline begins 0.3 m behind the start).
TEST(UnicycleProblem, ThePathFrameTurnsWithThePath) {
  PathSpec along_x = Polyline({{-0.3, 0}, {2.0, 0}});
  along_x.start.xy = {0, 0};
  PathSpec along_y = Polyline({{0, -0.3}, {0, 2.0}});
  along_y.start = {{0, 0}, 3.14159265358979323846 / 2};
  Eigen::VectorXd w = Eigen::VectorXd::Zero(8);
  w[2] = -0.2;  // a slight left turn at the start (command -0.2 cos of the first input's 3rd entry)
  auto run = [&](const PathSpec& spec, HighLevelInput input) {
    UnicycleOptions o;
    o.input = input;
    return UnicycleProblem(Path::Create(spec), o).Run(w, Identity(), true);
  };
  const UnicycleEpisode px = run(along_x, HighLevelInput::kPose), fx = run(along_x, HighLevelInput::kPathFrame);
  const UnicycleEpisode py = run(along_y, HighLevelInput::kPose), fy = run(along_y, HighLevelInput::kPathFrame);
  // The same episode in the path frame whichever way the path points.
  EXPECT_EQ(fx.outcome.env_steps, fy.outcome.env_steps);
  EXPECT_NEAR(fx.outcome.episode_return, fy.outcome.episode_return, 1e-9);
  EXPECT_EQ(fx.decisions, fy.decisions);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(fx.outcome.obs_stats.mean()[i], fy.outcome.obs_stats.mean()[i], 1e-9) << i;
    EXPECT_NEAR(fx.outcome.obs_stats.m2()[i], fy.outcome.obs_stats.m2()[i], 1e-6) << i;
  }
  // Along +x the path frame is the pose, arc length for x: the same episode.
  EXPECT_EQ(px.outcome.env_steps, fx.outcome.env_steps);
  EXPECT_NEAR(px.outcome.episode_return, fx.outcome.episode_return, 1e-9);
  EXPECT_NEAR(fx.outcome.obs_stats.mean()[1], px.outcome.obs_stats.mean()[0] + 0.3, 1e-9);
  EXPECT_NEAR(fx.outcome.obs_stats.mean()[0], px.outcome.obs_stats.mean()[1], 1e-9);
  EXPECT_GT(fx.outcome.obs_stats.mean()[0], 0.01);  // the left turn drifts it left of the centreline
  for (int i = 2; i < 4; ++i) EXPECT_NEAR(fx.outcome.obs_stats.mean()[i], px.outcome.obs_stats.mean()[i], 1e-9);
  // Along +y the pose is not: its cos yaw starts at 0, not 1, so the same
  // weights steer otherwise.
  EXPECT_GT(std::abs(py.outcome.obs_stats.mean()[2] - px.outcome.obs_stats.mean()[2]), 0.5);
}

// A command held for one duration turns along an arc of radius v / w.
TEST(UnicycleProblem, AHeldCommandFollowsItsArc) {
  PathSpec spec = Polyline({{-1, 0}, {20, 0}}, 10.0);
  spec.time_limit_s = 2.4;  // one decision of 400 steps
  auto path = Path::Create(spec);
  UnicycleOptions o;  // 0.3 m/s, 0.2 rad/s at command 1
  const UnicycleProblem problem(path, o);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(8);
  w[2] = -0.5;  // command = -0.5 cos(yaw) = -0.5 at the start: half a left turn
  const UnicycleEpisode e = problem.Run(w, Identity(), false);
  EXPECT_EQ(e.termination, Termination::kTimeLimit);
  EXPECT_EQ(e.decisions, 1);
  EXPECT_EQ(e.outcome.env_steps, 400);
  const double turn = 0.1 * 2.4, radius = 0.3 / 0.1;  // 0.24 rad left at 0.1 rad/s
  const Eigen::Vector2d start(-1, 0), goal(20, 0);
  const Eigen::Vector2d end = start + Eigen::Vector2d(radius * std::sin(turn), radius * (1 - std::cos(turn)));
  EXPECT_NEAR(e.outcome.episode_return, (goal - start).norm() - (goal - end).norm(), 1e-6);
  // Turning right instead: the mirror image, the same return.
  w[2] = 0.5;
  EXPECT_NEAR(problem.Run(w, Identity(), false).outcome.episode_return, e.outcome.episode_return, 1e-9);
}

// ARS on it is deterministic and independent of the thread count, and finds
// path 2's goal (an S: right, then left) at the defaults.
TEST(UnicycleProblem, ArsReachesPath2DeterministicallyOnAnyThreadCount) {
  const auto path2 = hrlq::testing::ShippedPath("path2.yaml");
  const UnicycleProblem problem(path2, UnicycleOptions{});
  ArsOptions a;
  a.num_directions = 8;
  a.top_directions = 4;
  a.step_size = 0.015;
  a.seed = 3;
  ThreadExecutor one(1), two(2);
  const UnicycleTraining t1 = TrainUnicycle(problem, a, 100, one);
  const UnicycleTraining t2 = TrainUnicycle(problem, a, 100, two);
  ASSERT_GT(t1.goal_iteration, 0) << "best progress " << t1.best_progress;
  EXPECT_EQ(t1.goal_iteration, t2.goal_iteration);
  EXPECT_EQ(t1.goal_env_steps, t2.goal_env_steps);
  // Too slow a turn cannot take path 2's first bend (right demand 0.38 1/m).
  UnicycleOptions slow;
  slow.max_turn_rate_radps = 0.06;  // 0.2 1/m at 0.3 m/s
  const UnicycleTraining never = TrainUnicycle(UnicycleProblem(path2, slow), a, 30, one);
  EXPECT_EQ(never.goal_iteration, -1);
  EXPECT_LT(never.best_progress, 0.9);
}

TEST(UnicycleProblem, InvalidOptionsAreRefused) {
  UnicycleOptions o;
  o.speed_mps = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("speed_mps"));
  o = UnicycleOptions{};
  o.max_turn_rate_radps = NAN;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("max_turn_rate_radps"));
}

using PathUnicycleCli = hrlq::testing::CliTest;

TEST_F(PathUnicycleCli, ReportsEachSeedAndRefusesBadFlags) {
  const std::string path2 = Source("paths/path2.yaml");
  const auto r = Hrl("path unicycle " + path2 + " --seeds 3 --iterations 100");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("seed 3: goal at iteration"));
  EXPECT_THAT(r.out, HasSubstr("reached the goal: 1/1"));
  // Over the path frame path 2 takes about 20 updates (bench/studies/path_grid.md).
  // With --csv, one row per seed says the same as the text.
  const std::string csv = Path("uni.csv");
  const auto frame = Hrl("path unicycle " + path2 + " --seeds 3 4 --iterations 100 --input path --csv " + csv);
  EXPECT_EQ(frame.status, 0) << frame.err;
  EXPECT_THAT(frame.out, HasSubstr("high level over the path frame"));
  EXPECT_THAT(frame.out, HasSubstr("seed 3: goal at iteration"));
  const std::string table = ReadFileOrThrow(csv);
  EXPECT_THAT(table, ::testing::StartsWith("path,input,speed_mps,turn_rate_radps,seed,reached,goal_iteration,"
                                           "goal_env_steps,iterations,best_progress\n"));
  EXPECT_THAT(table, HasSubstr(",path,0.3,0.2,3,1,"));
  EXPECT_THAT(table, HasSubstr(",path,0.3,0.2,4,"));
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 3);
  // A bad flag leaves an existing CSV as it was.
  EXPECT_EQ(Hrl("path unicycle " + path2 + " --speed 0 --csv " + csv).status, 2);
  EXPECT_EQ(ReadFileOrThrow(csv), table);
  struct Bad {
    std::string args, expect;
  } bad[] = {{path2 + " --speed 0", "--speed"},
             {path2 + " --top 9", "top_directions"},
             {path2 + " --seeds 1 -1", "--seeds"},
             {path2 + " --input world", "--input"},
             {path2 + " --csv " + dir_.string(), "is a directory"},
             {"no_such.yaml", "no_such.yaml"}};
  for (const auto& b : bad) {
    const auto r2 = Hrl("path unicycle " + b.args);
    EXPECT_EQ(r2.status, 2) << b.args;
    EXPECT_THAT(r2.err, HasSubstr(b.expect)) << b.args;
  }
}

}  // namespace
}  // namespace hrlq
