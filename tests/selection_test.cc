// Hyper-parameter selection: the rules, their tie-breaks and the records.
#include "study/selection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace hrlq {
namespace {

using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SettingScores Setting(const std::string& id, int index, std::vector<double> scores, std::vector<double> finals = {}) {
  SettingScores s;
  s.setting_id = id;
  s.index = index;
  s.values = {{"ars.step_size", id}};
  for (size_t i = 0; i < scores.size(); ++i)
    s.seeds.push_back({i + 1, scores[i], finals.empty() ? scores[i] : finals[i]});
  return s;
}

SelectionRule Rule(SelectionMetric by) {
  SelectionRule r;
  r.by = by;
  return r;
}

TEST(Selection, HighestMeanWins) {
  const Selection s = SelectSetting("st", Rule(SelectionMetric::kFinalEvalReturn),
                                    {Setting("a", 0, {1, 3}), Setting("b", 1, {4, 2.5}), Setting("c", 2, {0, 1})});
  EXPECT_EQ(s.Winner().setting_id, "b");
  EXPECT_EQ(s.settings[1].mean, 3.25);
  EXPECT_EQ(s.settings[0].rank, 2);
  EXPECT_EQ(s.settings[1].rank, 1);
  EXPECT_EQ(s.settings[2].rank, 3);
  EXPECT_THAT(s.reason, HasSubstr("b is best by final_eval_return"));
  EXPECT_THAT(s.reason, HasSubstr("runner-up a"));
}

TEST(Selection, TiesGoToTheFirstInGridOrder) {
  // Listed out of grid order: index decides, not position.
  const Selection s =
      SelectSetting("st", Rule(SelectionMetric::kAreaUnderCurve),
                    {Setting("late", 3, {2, 2}), Setting("early", 1, {1, 3}), Setting("low", 0, {0, 0})});
  EXPECT_EQ(s.Winner().setting_id, "early");
  EXPECT_THAT(s.reason, HasSubstr("early ties with late"));
  EXPECT_THAT(s.reason, HasSubstr("first in grid order"));
}

TEST(Selection, MissingScoresRankLast) {
  const Selection s = SelectSetting("st", Rule(SelectionMetric::kFinalEvalReturn),
                                    {Setting("nan", 0, {100, kNaN}), Setting("ok", 1, {-5, -6})});
  EXPECT_EQ(s.Winner().setting_id, "ok");
  EXPECT_TRUE(std::isnan(s.settings[0].mean));
}

TEST(Selection, StepsToSuccessCountsSeedsThenStepsThenReturn) {
  const SelectionRule rule = Rule(SelectionMetric::kStepsToSuccess);
  // More seeds reaching the goal beats fewer steps.
  Selection s = SelectSetting("st", rule, {Setting("fast1", 0, {100, kInf}), Setting("slow2", 1, {900, 800})});
  EXPECT_EQ(s.Winner().setting_id, "slow2");
  EXPECT_EQ(s.settings[0].reached, 1);
  EXPECT_EQ(s.settings[0].mean, 100);  // over the seeds that reached it
  // Same count: fewer mean steps.
  s = SelectSetting("st", rule, {Setting("a", 0, {500, 700}), Setting("b", 1, {550, 600})});
  EXPECT_EQ(s.Winner().setting_id, "b");
  // Nobody reached the goal: the final return decides.
  s = SelectSetting("st", rule, {Setting("a", 0, {kInf, kInf}, {1, 1}), Setting("b", 1, {kInf, kInf}, {2, 2})});
  EXPECT_EQ(s.Winner().setting_id, "b");
  EXPECT_THAT(s.reason, HasSubstr("reached the goal on 0/2 sweep seeds"));
}

TEST(Selection, RunScoreFollowsTheRule) {
  LearningCurve c;
  c.env_steps = {10, 30};
  c.eval_return = {1, 3};
  c.eval_progress = {0, 0};
  c.eval_success = {0, 1};
  EXPECT_EQ(RunScore(Rule(SelectionMetric::kFinalEvalReturn), c), 3);
  EXPECT_DOUBLE_EQ(RunScore(Rule(SelectionMetric::kAreaUnderCurve), c), (10 * 1 + 20 * 3) / 30.0);
  EXPECT_EQ(RunScore(Rule(SelectionMetric::kStepsToSuccess), c), 30);
  SelectionRule two = Rule(SelectionMetric::kFinalEvalReturn);
  two.last_evals = 2;
  EXPECT_EQ(RunScore(two, c), 2);
}

TEST(Selection, RecordsSayWhichWonAndWhy) {
  Selection s = SelectSetting("latent_path1", Rule(SelectionMetric::kFinalEvalReturn),
                              {Setting("a", 0, {1, kNaN}), Setting("b", 1, {2, 3})});
  s.skipped.push_back({"ars.num_directions=2, ars.top_directions=4", "ars.top_directions: too big"});
  const auto j = nlohmann::json::parse(SelectionJson(s));
  EXPECT_EQ(j["stage"], "latent_path1");
  EXPECT_EQ(j["winner"], "b");
  EXPECT_EQ(j["rule"]["by"], "final_eval_return");
  EXPECT_EQ(j["settings"].size(), 2u);
  EXPECT_TRUE(j["settings"][0]["mean"].is_null());  // NaN
  EXPECT_TRUE(j["settings"][0]["seeds"][1]["score"].is_null());
  EXPECT_EQ(j["settings"][1]["mean"], 2.5);
  EXPECT_EQ(j["settings"][1]["rank"], 1);
  EXPECT_EQ(j["skipped"][0]["reason"], "ars.top_directions: too big");
  const std::string md = SelectionMarkdown(s);
  EXPECT_THAT(md, HasSubstr("**Winner: `b`**"));
  EXPECT_THAT(md, HasSubstr("| rank | setting | ars.step_size | seed 1 | seed 2 | mean |"));
  EXPECT_THAT(md, HasSubstr("| 1 | `b` | b | 2 | 3 | 2.5 |"));
  EXPECT_THAT(md, HasSubstr("| 2 | `a` | a | 1 | n/a | n/a |"));
  EXPECT_THAT(md, HasSubstr("Left out as invalid"));
}

}  // namespace
}  // namespace hrlq
