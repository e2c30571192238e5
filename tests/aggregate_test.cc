// Aggregation of final runs: summary statistics, latent-vs-other ratios and
// the CSV / Markdown files.
#include "study/aggregate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/atomic_file.h"

namespace hrlq {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A seed that first reaches the goal at `success_at` (0: never), final return `final_return`.
LearningCurve Seed(double success_at, double final_return) {
  LearningCurve c;
  for (int i = 1; i <= 4; ++i) {
    const double steps = 100.0 * i;
    c.env_steps.push_back(steps);
    c.eval_return.push_back(i == 4 ? final_return : i);
    c.eval_progress.push_back(0.25 * i);
    c.eval_success.push_back(success_at > 0 && steps >= success_at ? 1 : 0);
  }
  return c;
}

StageRuns Runs(const std::string& stage, const std::string& method, std::vector<LearningCurve> curves) {
  StageRuns r;
  r.stage = stage;
  r.method = *ParseMethod(method);
  r.group = "path2";
  r.setting = "N8_b4";
  for (size_t i = 0; i < curves.size(); ++i) r.seeds.push_back(i + 1);
  r.curves = std::move(curves);
  return r;
}

TEST(Aggregate, SummaryCountsNeverReachedSeedsAsInfinite) {
  const StageSummary s = SummariseStage(Runs("flat_path2", "flat", {Seed(200, 5), Seed(400, 7), Seed(0, 9)}));
  EXPECT_EQ(s.n_seeds, 3);
  EXPECT_EQ(s.n_reached, 2);
  EXPECT_EQ(s.steps, (std::vector<double>{200, 400, kInf}));
  EXPECT_EQ(s.steps_median, 400);
  EXPECT_EQ(s.steps_min, 200);
  EXPECT_EQ(s.steps_q1, 300);
  EXPECT_EQ(s.steps_max, kInf);
  EXPECT_EQ(s.final_eval_return_mean, 7);
  EXPECT_DOUBLE_EQ(s.final_eval_return_se, 2 / std::sqrt(3.0));  // sample std 2
  EXPECT_EQ(s.final_eval_progress_mean, 1);
}

TEST(Aggregate, NanEvaluationsLeaveTheMeanUndefined) {
  LearningCurve none = Seed(0, 1);
  for (double& r : none.eval_return) r = kNaN;
  const StageSummary s = SummariseStage(Runs("x", "flat", {Seed(100, 2), none}));
  EXPECT_TRUE(std::isnan(s.final_eval_return_mean));
  EXPECT_TRUE(std::isnan(s.final_eval_progress_mean));
  EXPECT_EQ(s.n_reached, 1);
}

TEST(Aggregate, LatentRatiosPerPath) {
  std::vector<StageSummary> s = {
      SummariseStage(Runs("latent_path2", "latent", {Seed(100, 1), Seed(200, 1), Seed(300, 1)})),
      SummariseStage(Runs("flat_path2", "flat", {Seed(400, 1), Seed(0, 1), Seed(0, 1)})),
      SummariseStage(Runs("expert_path2", "expert", {Seed(200, 1), Seed(400, 1), Seed(400, 1)})),
  };
  StageRuns other_path = Runs("flat_path1", "flat", {Seed(100, 1)});
  other_path.group = "path1";
  s.push_back(SummariseStage(other_path));
  const std::vector<StepsRatio> r = LatentStepsRatios(s);
  ASSERT_EQ(r.size(), 2u);  // path1 has no latent stage
  EXPECT_EQ(r[0].other_stage, "flat_path2");
  EXPECT_EQ(r[0].ratio_of_medians, 0);  // 200 / inf: the flat median never came
  EXPECT_EQ(r[0].ratio_min, 0);
  EXPECT_EQ(r[0].ratio_max, 300.0 / 400);
  EXPECT_EQ(r[0].other_reached, 1);
  EXPECT_EQ(r[1].other_stage, "expert_path2");
  EXPECT_EQ(r[1].ratio_of_medians, 0.5);  // 200 / 400
  EXPECT_EQ(r[1].ratio_min, 100.0 / 400);
  EXPECT_EQ(r[1].ratio_max, 300.0 / 200);
  // Both never: undefined.
  const auto both = LatentStepsRatios(
      {SummariseStage(Runs("l", "latent", {Seed(0, 1)})), SummariseStage(Runs("f", "flat", {Seed(0, 1)}))});
  ASSERT_EQ(both.size(), 1u);
  EXPECT_TRUE(std::isnan(both[0].ratio_of_medians));
  EXPECT_TRUE(std::isnan(both[0].ratio_min));
}

// A run that reached the goal once and whose final policy no longer does:
// counted in n_reached, not in n_final_reached.
TEST(Aggregate, FinalPolicySuccessIsTheLastEvaluations) {
  LearningCurve lost = Seed(200, 5);
  lost.eval_success.back() = 0;  // reached at 200 and 300, not at the end
  const StageSummary s = SummariseStage(Runs("latent_path1", "latent", {Seed(200, 5), lost, Seed(0, 1)}));
  EXPECT_EQ(s.n_reached, 2);
  EXPECT_EQ(s.n_final_reached, 1);
  EXPECT_THAT(SummaryMarkdown("x", {s}, {}, {}), HasSubstr("| 2/3 | 1/3 |"));
  EXPECT_THAT(SummaryCsv({s}), HasSubstr(",1\n"));
}

TEST(Aggregate, FilesWithNanAndInf) {
  const std::vector<StageRuns> runs = {Runs("latent_path2", "latent", {Seed(200, 3)}),
                                       Runs("flat_path2", "flat", {Seed(0, 1), Seed(0, 3)})};
  const std::string curves = CurvesCsv(runs);
  EXPECT_THAT(
      curves,
      HasSubstr("method,stage,env_steps,mean_eval_return,se_eval_return,mean_eval_progress,n_seeds,n_held_at_goal\n"
                "latent,latent_path2,100,1,NaN,0.25,1,0\n"));
  EXPECT_THAT(curves, HasSubstr("flat,flat_path2,400,2,1,1,2,0\n"));
  std::vector<StageSummary> sums;
  for (const auto& r : runs) sums.push_back(SummariseStage(r));
  const std::string summary = SummaryCsv(sums);
  EXPECT_THAT(summary, HasSubstr("path2,flat,flat_path2,N8_b4,2,0,2,inf,inf,inf,inf,inf,2,1,1,0\n"));
  EXPECT_THAT(summary, HasSubstr("path2,latent,latent_path2,N8_b4,1,1,0,200,200,200,200,200,3,NaN,1,1\n"));
  StageRuns pre = Runs("expert_pretrain", "expert", {Seed(100, 1)});
  pre.group = "expert_pretrain";
  pre.has_goal = false;
  EXPECT_THAT(SummaryCsv({SummariseStage(pre)}),
              HasSubstr("expert_pretrain,expert,expert_pretrain,N8_b4,1,NaN,NaN,NaN,"));
  EXPECT_THAT(RatiosCsv(LatentStepsRatios(sums)), HasSubstr("path2,latent_path2,flat_path2,flat,0,0,0,1,1,0,2\n"));

  const fs::path dir = fs::temp_directory_path() / ("hrlq_aggregate_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto files = WriteAggregates(dir, "exp", runs, {"latent_path1 (final runs not all finished)"});
  EXPECT_EQ(files.size(), 4u);  // curves_path2.csv, summary.csv, ratios.csv, summary.md
  EXPECT_EQ(ReadFileOrThrow(dir / "curves_path2.csv"), curves);
  const std::string md = ReadFileOrThrow(dir / "summary.md");
  EXPECT_THAT(md, HasSubstr("| path2 | flat | flat_path2 | `N8_b4` | 2 | 0/2 | 0/2 | never |"));
  EXPECT_THAT(md, HasSubstr("Not included (final runs not all finished): latent_path1"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hrlq
