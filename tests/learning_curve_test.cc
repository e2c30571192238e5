// Learning curves from progress.csv: parsing, run scores, statistics over
// seeds, and the common-grid resampling.
#include "learn/learning_curve.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace hrlq {
namespace {

using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

LearningCurve Curve(std::vector<double> steps, std::vector<double> ret, std::vector<double> success = {},
                    std::vector<double> progress = {}) {
  LearningCurve c;
  c.env_steps = steps;
  c.eval_return = ret;
  c.eval_success = success.empty() ? std::vector<double>(steps.size(), 0) : success;
  c.eval_progress = progress.empty() ? ret : progress;
  return c;
}

TEST(LearningCurve, ParsesProgressCsvWithNan) {
  const std::string text =
      "iteration,env_steps,eval_return,eval_progress,eval_success,wall_s\n"
      "1,100,0.5,0.1,0,0.2\n"
      "2,220,nan,nan,nan,0.2\n"
      "3,300,1.5,0.4,1,0.2\n";
  const LearningCurve c = ParseLearningCurve(text, "p.csv");
  ASSERT_EQ(c.env_steps.size(), 3u);
  EXPECT_EQ(c.env_steps[1], 220);
  EXPECT_TRUE(std::isnan(c.eval_return[1]));
  EXPECT_EQ(c.eval_return[2], 1.5);
  EXPECT_EQ(c.eval_success[2], 1);
  EXPECT_EQ(c.final_env_steps(), 300);
}

TEST(LearningCurve, RejectsMalformedFilesWithFileLineAndColumn) {
  auto error = [](const std::string& text) {
    try {
      ParseLearningCurve(text, "p.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("env_steps,eval_return,eval_progress\n1,2,3\n"), "p.csv:1: eval_success: missing column");
  EXPECT_EQ(error("env_steps,eval_return,eval_progress,eval_success\n1,x,3,0\n"),
            "p.csv:2: eval_return: not a number: 'x'");
  EXPECT_EQ(error("env_steps,eval_return,eval_progress,eval_success\nnan,1,3,0\n"),
            "p.csv:2: env_steps: not finite: nan");
  EXPECT_THAT(error("env_steps,eval_return,eval_progress,eval_success\n5,1,3,0\n4,1,3,0\n"),
              HasSubstr("p.csv:3: env_steps: must be >= 0 and non-decreasing"));
  EXPECT_EQ(error("env_steps,eval_return,eval_progress,eval_success\n5,1,3\n"), "p.csv:2: expected 4 cells, found 3");
  EXPECT_EQ(error(""), "p.csv: empty file: no header row");
}

TEST(LearningCurve, RunScores) {
  const LearningCurve c = Curve({100, 300, 400, 1000}, {1, 2, kNaN, 4}, {0, 0, 1, 1});
  EXPECT_EQ(FinalEvalReturn(c, 1), 4);
  EXPECT_EQ(FinalEvalReturn(c, 2), 3);         // 4 and 2: the NaN is skipped
  EXPECT_EQ(FinalEvalReturn(c, 10), 7.0 / 3);  // all finite ones
  // Weights: 100, 200, (100 without evaluation), 600.
  EXPECT_DOUBLE_EQ(AreaUnderCurve(c), (100 * 1 + 200 * 2 + 600 * 4) / 900.0);
  EXPECT_EQ(StepsToSuccess(c), 400);  // the first success, even with a NaN return
  EXPECT_EQ(StepsToSuccess(Curve({1, 2}, {1, 2})), kInf);
  const LearningCurve none = Curve({1, 2}, {kNaN, kNaN}, {kNaN, kNaN});
  EXPECT_TRUE(std::isnan(FinalEvalReturn(none, 1)));
  EXPECT_TRUE(std::isnan(AreaUnderCurve(none)));
  EXPECT_EQ(StepsToSuccess(none), kInf);
  // Several evaluation episodes: a majority must reach the goal (1 of 3 or
  // 1 of 2 is not enough).
  EXPECT_EQ(StepsToSuccess(Curve({100, 200, 300, 400}, {1, 2, 3, 4}, {1.0 / 3, 0.5, 2.0 / 3, 1})), 300);
}

TEST(LearningCurve, MeanStandardErrorQuantile) {
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_EQ(Mean(x), 2.5);
  // Sample std sqrt(5/3), divided by sqrt(4).
  EXPECT_DOUBLE_EQ(StandardError(x), std::sqrt(5.0 / 3.0) / 2.0);
  EXPECT_TRUE(std::isnan(StandardError(std::vector<double>{1})));
  EXPECT_TRUE(std::isnan(Mean(std::vector<double>{})));
  // numpy.quantile([3, 1, 4, 2], q) (linear).
  EXPECT_EQ(Quantile({3, 1, 4, 2}, 0.5), 2.5);
  EXPECT_EQ(Quantile({3, 1, 4, 2}, 0.25), 1.75);
  EXPECT_EQ(Quantile({3, 1, 4, 2}, 1), 4);
  EXPECT_EQ(Quantile({5, 1, 3, 2, 4}, 0.25), 2);
  // Never-reached seeds (+inf) sort last.
  EXPECT_EQ(Quantile({kInf, 1, 2}, 0.5), 2);
  EXPECT_EQ(Quantile({kInf, kInf, 2}, 0.5), kInf);
  EXPECT_EQ(Quantile({kInf, 1, 2}, 0.75), kInf);
  EXPECT_TRUE(std::isnan(Quantile({1, kNaN}, 0.5)));
}

TEST(LearningCurve, AggregateHoldsLastEvaluationOnTheCommonRange) {
  // Seed a evaluates at 100, 200 (NaN), 300, 400; seed b at 150, 250, 350.
  const LearningCurve a = Curve({100, 200, 300, 400}, {1, kNaN, 3, 4});
  const LearningCurve b = Curve({150, 250, 350}, {10, 20, 30});
  const std::vector<CurvePoint> pts = AggregateCurves({a, b});
  // From 150 (both have a value) to 350 (b's last step); 200 is not a grid
  // point (no finite evaluation there).
  std::vector<double> grid;
  for (const auto& p : pts) grid.push_back(p.env_steps);
  EXPECT_EQ(grid, (std::vector<double>{150, 250, 300, 350}));
  const double want[4][2] = {{1, 10}, {1, 20}, {3, 20}, {3, 30}};
  for (size_t i = 0; i < pts.size(); ++i) {
    const double m = (want[i][0] + want[i][1]) / 2;
    EXPECT_DOUBLE_EQ(pts[i].mean_eval_return, m) << i;
    // Two values: sample std = |x - y| / sqrt(2), SE = that / sqrt(2) = |x - y| / 2.
    EXPECT_DOUBLE_EQ(pts[i].se_eval_return, std::abs(want[i][0] - want[i][1]) / 2) << i;
    EXPECT_DOUBLE_EQ(pts[i].mean_eval_progress, m) << i;
    EXPECT_EQ(pts[i].n_seeds, 2);
  }
}

// stop_at_goal: a seed whose last evaluation reached the goal stopped there;
// it holds that evaluation to the end of the seeds still training, instead
// of cutting every seed's curve at its stop. A seed that stopped short of
// the goal (its budget) still ends the range.
TEST(LearningCurve, AggregateHoldsASeedThatStoppedAtTheGoal) {
  const LearningCurve stopped = Curve({100, 200}, {1, 5}, {0, 1});
  const LearningCurve running = Curve({100, 200, 300, 400}, {2, 3, 4, 6});
  const auto pts = AggregateCurves({stopped, running});
  std::vector<double> grid, mean;
  std::vector<int> held;
  for (const auto& p : pts) {
    grid.push_back(p.env_steps);
    mean.push_back(p.mean_eval_return);
    held.push_back(p.n_held_at_goal);
    EXPECT_EQ(p.n_seeds, 2);
  }
  EXPECT_EQ(grid, (std::vector<double>{100, 200, 300, 400}));
  EXPECT_EQ(mean, (std::vector<double>{1.5, 4, 4.5, 5.5}));
  EXPECT_EQ(held, (std::vector<int>{0, 0, 1, 1}));
  // Every seed at the goal: the range runs to the last of them.
  const LearningCurve late = Curve({100, 200, 300}, {2, 3, 7}, {0, 0, 1});
  const auto both = AggregateCurves({stopped, late});
  ASSERT_EQ(both.size(), 3u);
  EXPECT_EQ(both.back().env_steps, 300);
  EXPECT_EQ(both.back().mean_eval_return, 6);
  // A seed that reached the goal once and then lost it ends where it stopped.
  const LearningCurve lost = Curve({100, 200}, {1, 5}, {1, 0});
  EXPECT_EQ(AggregateCurves({lost, running}).back().env_steps, 200);
  // A task without a goal holds nothing: the range ends at the first seed's end.
  EXPECT_EQ(AggregateCurves({stopped, running}, /*has_goal=*/false).back().env_steps, 200);
  EXPECT_TRUE(EndsAtTheGoal(stopped));
  EXPECT_FALSE(EndsAtTheGoal(lost));
  EXPECT_FALSE(EndsAtTheGoal(Curve({}, {})));
}

TEST(LearningCurve, AggregateLeavesOutSeedsWithoutEvaluations) {
  const LearningCurve a = Curve({10, 20}, {1, 2});
  const LearningCurve none = Curve({10, 20, 30}, {kNaN, kNaN, kNaN});
  const auto pts = AggregateCurves({a, none});
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1].n_seeds, 1);
  EXPECT_EQ(pts[1].mean_eval_return, 2);
  EXPECT_TRUE(std::isnan(pts[1].se_eval_return));
  EXPECT_TRUE(AggregateCurves({none}).empty());
  EXPECT_TRUE(AggregateCurves({}).empty());
}

}  // namespace
}  // namespace hrlq
