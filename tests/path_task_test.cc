#include "task/path_task.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/random.h"
#include "task/path_io.h"

namespace hrlq {
namespace {

std::shared_ptr<const Path> Path1() { return LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml"); }

std::shared_ptr<const Path> Straight(double length_m = 4, double width_m = 0.5) {
  PathSpec s;
  s.kind = CentrelineKind::kPolyline;
  s.points = {{0, 0}, {length_m, 0}};
  s.width_m = width_m;
  return Path::Create(s);
}

TEST(PathTask, DefaultOptionsAreValidAndOverridesApply) {
  std::string error;
  EXPECT_TRUE(PathTaskOptions{}.IsValid(&error)) << error;
  auto path = Path1();
  PathTask plain(path);
  EXPECT_EQ(plain.goal_radius_m(), path->goal_radius_m());
  EXPECT_EQ(plain.time_limit_s(), path->time_limit_s());
  PathTaskOptions o;
  o.goal_radius_m = 0.1;
  o.time_limit_s = 5;
  PathTask custom(path, o);
  EXPECT_EQ(custom.goal_radius_m(), 0.1);
  EXPECT_EQ(custom.time_limit_s(), 5);
  o.time_limit_s = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("time_limit_s"), std::string::npos);
  EXPECT_THROW(PathTask(path, o), InputError);
  o.time_limit_s.reset();
  o.goal_radius_m = std::nan("");
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("goal_radius_m"), std::string::npos);
}

TEST(PathTask, TerminationNamesRoundTrip) {
  for (Termination t : {Termination::kRunning, Termination::kLeftPath, Termination::kFell, Termination::kGoal,
                        Termination::kTimeLimit, Termination::kNoProgress})
    EXPECT_EQ(TerminationFromString(ToString(t)), t);
  EXPECT_STREQ(ToString(Termination::kNoProgress), "no_progress");
  EXPECT_STREQ(ToString(Termination::kLeftPath), "left_path");
  EXPECT_FALSE(TerminationFromString("left path").has_value());
}

// A noisy walk along the path: the sum of the rewards telescopes to the
// change of distance to the goal; progress never decreases.
TEST(PathTask, RewardsSumToTheChangeInGoalDistanceAndProgressIsMonotone) {
  auto path = Path1();
  for (uint64_t episode = 0; episode < 5; ++episode) {
    Rng rng(DeriveSeed(11, {episode}));
    PathTask task(path);
    task.Reset(path->start().xy);
    const Eigen::Vector2d start = path->start().xy;
    // Walking back to the start keeps the robot on the start cap's line, which
    // counts as inside.
    double s = 0, lateral = 0, sum = 0, time = 0, last_progress = task.progress();
    Eigen::Vector2d x = start;
    int steps = 0;
    while (!task.done() && steps < 3000) {
      s = std::max(0.0, s + rng.Uniform(-0.002, 0.005));
      lateral = std::clamp(lateral + rng.Uniform(-0.004, 0.004), -0.2, 0.2);
      const double h = path->HeadingAt(s);
      x = path->PointAt(s) + lateral * Eigen::Vector2d(-std::sin(h), std::cos(h));
      time += 0.006;
      const PathTaskStep st = task.Step(x, false, time);
      sum += st.reward;
      ++steps;
      EXPECT_GE(task.progress(), last_progress);
      EXPECT_LE(task.progress(), 1.0);
      EXPECT_GE(task.along_path_m(), 0.0);
      last_progress = task.progress();
    }
    const double expected = (start - path->goal()).norm() - (x - path->goal()).norm();
    EXPECT_NEAR(sum, expected, 1e-12);
    EXPECT_NEAR(task.episode_return(), expected, 1e-12);
    EXPECT_EQ(task.state().steps, steps);
    EXPECT_GT(task.progress(), 0.3);  // the walk made headway
    EXPECT_NEAR(task.along_path_m(), task.progress() * path->Length() - task.state().start_s_m, 1e-12);
  }
}

TEST(PathTask, EachTerminationReason) {
  auto path = Straight(4, 0.5);  // goal (4, 0), goal radius 0.25, time limit 20 s
  PathTask task(path);

  task.Reset({0.1, 0});
  auto st = task.Step({0.2, 0.1}, false, 0.006);
  EXPECT_FALSE(st.done);
  EXPECT_EQ(st.termination, Termination::kRunning);
  EXPECT_NEAR(st.reward, 3.9 - std::hypot(3.8, 0.1), 1e-15);
  st = task.Step({0.3, 0.26}, false, 0.012);  // beyond half the width
  EXPECT_TRUE(st.done);
  EXPECT_EQ(st.termination, Termination::kLeftPath);
  EXPECT_EQ(task.termination(), Termination::kLeftPath);

  task.Reset({0.1, 0});
  st = task.Step({-0.01, 0}, false, 0.006);  // behind the start cap
  EXPECT_EQ(st.termination, Termination::kLeftPath);

  task.Reset({0.1, 0});
  st = task.Step({0.2, 0}, true, 0.006);
  EXPECT_EQ(st.termination, Termination::kFell);
  task.Reset({0.1, 0});
  st = task.Step({0.2, 0.4}, true, 0.006);  // fell and left: the fall is the reason
  EXPECT_EQ(st.termination, Termination::kFell);

  task.Reset({3.5, 0});
  st = task.Step({3.76, 0}, false, 0.006);
  EXPECT_EQ(st.termination, Termination::kGoal);
  EXPECT_NEAR(task.progress(), 0.94, 1e-12);
  task.Reset({3.7, 0});
  st = task.Step({4.1, 0}, false, 0.006);  // past the end cap but within the goal radius
  EXPECT_EQ(st.termination, Termination::kGoal);

  task.Reset({1, 0});
  double time = 0;
  int steps = 0;
  do {
    time += 0.006;
    ++steps;
    st = task.Step({1, 0}, false, time);
  } while (!st.done);
  EXPECT_EQ(st.termination, Termination::kTimeLimit);
  // 20 s at 6 ms is 3333.3 steps: the first step at or after 20 s ends it.
  EXPECT_EQ(steps, 3334);
  EXPECT_EQ(task.episode_return(), 0.0);
}

// The optional no-progress rule: off by default (the paper's rule); on, an
// episode ends when the best arc length has not grown by no_progress_m for
// no_progress_s, and steps that make progress restart the clock.
TEST(PathTask, NoProgressEndsAStalledEpisodeOnlyWhenAsked) {
  auto path = Straight(10);
  auto run = [&](const PathTaskOptions& o, auto position_at) {
    PathTask task(path, o);
    task.Reset({1, 0});
    double time = 0;
    PathTaskStep st;
    do {
      time += 0.006;
      st = task.Step(position_at(time), false, time);
    } while (!st.done);
    return std::make_pair(st.termination, task.state().time_s);
  };
  auto standing = [](double) { return Eigen::Vector2d(1, 0); };
  PathTaskOptions off;
  EXPECT_EQ(run(off, standing).first, Termination::kTimeLimit);
  PathTaskOptions on;
  on.no_progress_s = 2;
  on.no_progress_m = 0.1;
  auto [t, when] = run(on, standing);
  EXPECT_EQ(t, Termination::kNoProgress);
  EXPECT_NEAR(when, 2.0, 0.006 + 1e-9);
  // Walking at 0.1 m/s, then standing from t = 5 s: progress marks at every
  // 0.1 m (about each second), so the episode ends 2 s after the last mark
  // (5.0-5.03 s: each mark can be late by one 0.6 mm step).
  auto walk_then_stand = [](double time) { return Eigen::Vector2d(1 + 0.1 * std::min(time, 5.05), 0); };
  std::tie(t, when) = run(on, walk_then_stand);
  EXPECT_EQ(t, Termination::kNoProgress);
  EXPECT_NEAR(when, 7.0, 0.05);
  // Creeping at 0.04 m/s is not progress at 0.1 m per 2 s.
  auto creep = [](double time) { return Eigen::Vector2d(1 + 0.04 * time, 0); };
  std::tie(t, when) = run(on, creep);
  EXPECT_EQ(t, Termination::kNoProgress);
  EXPECT_NEAR(when, 2.0, 0.01);
  // Walking back and forth does not count: only the best arc length.
  auto pace = [](double time) { return Eigen::Vector2d(1 + 0.3 * std::sin(time), 0); };
  std::tie(t, when) = run(on, pace);
  EXPECT_EQ(t, Termination::kNoProgress);
  EXPECT_LT(when, 6.0);
  // A steady walk reaches the time limit.
  auto walk = [](double time) { return Eigen::Vector2d(1 + 0.2 * time, 0); };
  EXPECT_EQ(run(on, walk).first, Termination::kTimeLimit);
  // Validation.
  std::string error;
  PathTaskOptions bad = on;
  bad.no_progress_s = -1;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("no_progress_s"), std::string::npos);
  bad = on;
  bad.no_progress_m = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("no_progress_m"), std::string::npos);
}

TEST(PathTask, ResetStartsAFreshEpisode) {
  auto path = Straight();
  PathTask task(path);
  task.Reset({1, 0});
  task.Step({2, 0}, false, 0.1);
  EXPECT_NEAR(task.progress(), 0.5, 1e-15);
  EXPECT_NEAR(task.along_path_m(), 1.0, 1e-15);
  task.Step({1.5, 0}, false, 0.2);  // walking back keeps the best progress
  EXPECT_NEAR(task.progress(), 0.5, 1e-15);
  EXPECT_NEAR(task.state().projection.s_m, 1.5, 1e-15);
  task.Reset({0.5, 0});
  EXPECT_EQ(task.state().steps, 0);
  EXPECT_EQ(task.episode_return(), 0.0);
  EXPECT_NEAR(task.progress(), 0.125, 1e-15);
  EXPECT_EQ(task.along_path_m(), 0.0);
  EXPECT_FALSE(task.done());
}

TEST(PathTaskDeathTest, StepAfterTheEndAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto path = Straight();
  PathTask task(path);
  task.Reset({1, 0});
  task.Step({1, 1}, false, 0.1);
  ASSERT_TRUE(task.done());
  EXPECT_DEATH(task.Step({1, 0}, false, 0.2), "after the episode ended");
}

}  // namespace
}  // namespace hrlq
