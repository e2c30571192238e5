// hrl compare: moved values, lost claims, and bad input (one line, exit 2).
#include "compare/compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "testing/temp_dir.h"

namespace hrlq::compare {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const char* kSummaryHeader =
    "path,method,stage,setting,n_seeds,n_reached_goal,n_never_reached_goal,steps_to_goal_median,"
    "steps_to_goal_q1,"
    "steps_to_goal_q3,steps_to_goal_min,steps_to_goal_max,final_eval_return_mean,final_eval_return_"
    "se,"
    "final_eval_progress_mean\n";
const char* kRatiosHeader =
    "path,latent_stage,other_stage,other_method,steps_ratio_of_medians,steps_ratio_min,steps_ratio_"
    "max,"
    "latent_reached,latent_seeds,other_reached,other_seeds\n";
const char* kCurvesHeader = "method,stage,env_steps,mean_eval_return,se_eval_return,mean_eval_progress,n_seeds\n";

void Write(const fs::path& f, const std::string& text) {
  fs::create_directories(f.parent_path());
  std::ofstream(f) << text;
}

std::string ReadText(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string SummaryRowText(const std::string& path, const std::string& method, int reached, const std::string& median,
                           double ret, double se) {
  std::ostringstream s;
  s << path << "," << method << "," << method << "_" << path << ",N8_b4_lr0.015_nu0.03,5," << reached << ","
    << 5 - reached << "," << median << ",1,inf,1,inf," << ret << "," << se << ",0.5\n";
  return s.str();
}

// An experiment folder: flat, expert and latent on path1 and path2, each
// reaching the goal in `reached[i]` of 5 seeds; latent vs others on path2 with
// `ratio`; path1's latent curve at `latent_curve` + the step index.
fs::path Folder(const std::string& name, const std::array<int, 3>& reached1, double ratio, double latent_curve,
                double latent_se = 0.1) {
  const fs::path d = hrlq::testing::TempDir() / name;
  fs::remove_all(d);
  std::string summary = kSummaryHeader;
  summary +=
      "expert_pretrain,expert,expert_pretrain,N8_b4_lr0.015_nu0.03,5,NaN,NaN,NaN,NaN,NaN,NaN,NaN,"
      "200,70,1\n";
  summary += SummaryRowText("path1", "flat", reached1[0], "9e5", 2.0, 0.2);
  summary += SummaryRowText("path1", "expert", reached1[1], "8e5", 2.1, 0.2);
  summary += SummaryRowText("path1", "latent", reached1[2], "5e5", 2.5, 0.2);
  summary += SummaryRowText("path2", "flat", 1, "inf", 1.5, 0.1);
  summary += SummaryRowText("path2", "expert", 2, "inf", 1.6, 0.1);
  summary += SummaryRowText("path2", "latent", 4, "3e5", 3.0, 0.1);
  Write(d / "summary.csv", summary);
  std::ostringstream ratios;
  ratios << kRatiosHeader << "path2,latent_path2,flat_path2,flat," << ratio << ",0,inf,4,5,1,5\n"
         << "path2,latent_path2,expert_path2,expert," << ratio << ",0,0.9,4,5,2,5\n";
  Write(d / "ratios.csv", ratios.str());
  std::ostringstream curves;
  curves << kCurvesHeader;
  for (int i = 0; i < 4; ++i) curves << "flat,flat_path1," << 1000 * (i + 1) << "," << 1 + 0.1 * i << ",0.05,0.4,5\n";
  for (int i = 0; i < 4; ++i)
    curves << "latent,latent_path1," << 1000 * (i + 1) + 500 << "," << latent_curve + i << "," << latent_se
           << ",0.4,5\n";
  Write(d / "curves_path1.csv", curves.str());
  return d;
}

const Change* Find(const std::vector<Change>& v, const std::string& kind, const std::string& stage) {
  for (const Change& c : v)
    if (c.kind == kind && c.stage == stage) return &c;
  return nullptr;
}

TEST(Compare, SameFolderMovesNothingAndKeepsEveryClaim) {
  const fs::path d = Folder("same", {5, 4, 5}, 0.4, 1.0);
  const Results r = LoadResults(d);
  for (const Change& c : CompareResults(r, r)) EXPECT_FALSE(c.moved) << c.kind << " " << c.stage << ": " << c.detail;
  const Report rep = MakeReport(r, r, {});
  EXPECT_EQ(rep.exit_code, 0) << rep.text;
  EXPECT_THAT(rep.text, Not(HasSubstr("MOVED")));
  EXPECT_THAT(rep.text, HasSubstr("claim1 path1: reference holds, new holds"));
  EXPECT_THAT(rep.text, HasSubstr("claim2 path2: reference holds, new holds"));
}

TEST(Compare, CurveMovesOnlyBeyondTheCombinedStandardError) {
  const Results ref = LoadResults(Folder("ref_curve", {5, 5, 5}, 0.4, 1.0, 0.1));
  // sqrt(0.1^2 + 0.1^2) = 0.141: +0.1 is within, +0.2 beyond.
  const Results within = LoadResults(Folder("within", {5, 5, 5}, 0.4, 1.1, 0.1));
  const Results beyond = LoadResults(Folder("beyond", {5, 5, 5}, 0.4, 1.2, 0.1));
  // The changes are kept: Find points into them.
  const auto within_changes = CompareResults(within, ref);
  const Change* w = Find(within_changes, "curve", "latent_path1");
  ASSERT_NE(w, nullptr);
  EXPECT_FALSE(w->moved) << w->detail;
  const auto changes = CompareResults(beyond, ref);
  const Change* b = Find(changes, "curve", "latent_path1");
  ASSERT_NE(b, nullptr);
  EXPECT_TRUE(b->moved) << b->detail;
  EXPECT_THAT(b->detail, HasSubstr("4 of 4 common points beyond"));
  EXPECT_FALSE(Find(changes, "curve", "flat_path1")->moved);
}

TEST(Compare, AnotherSelectedSettingIsReported) {
  const fs::path ref_dir = Folder("ref_setting", {5, 5, 5}, 0.4, 1.0);
  const fs::path new_dir = Folder("new_setting", {5, 5, 5}, 0.4, 1.0);
  std::string summary = ReadText(new_dir / "summary.csv");
  const std::string from = "latent_path1,N8_b4_lr0.015_nu0.03";
  ASSERT_NE(summary.find(from), std::string::npos);
  summary.replace(summary.find(from), from.size(), "latent_path1,N8_b4_lr0.015_nu0.03_k2");
  Write(new_dir / "summary.csv", summary);
  const auto changes = CompareResults(LoadResults(new_dir), LoadResults(ref_dir));
  const Change* c = Find(changes, "selected_setting", "latent_path1");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->moved);
  EXPECT_EQ(c->detail, "N8_b4_lr0.015_nu0.03 -> N8_b4_lr0.015_nu0.03_k2");
  EXPECT_EQ(Find(changes, "selected_setting", "flat_path1"), nullptr);
}

TEST(Compare, ShorterNewCurveIsComparedWhereBothExist) {
  const fs::path ref_dir = Folder("ref_long", {5, 5, 5}, 0.4, 1.0);
  const fs::path new_dir = Folder("new_short", {5, 5, 5}, 0.4, 1.0);
  // Drop the last two latent points of the new curves: 2 common points left.
  std::string text = kCurvesHeader;
  text += "latent,latent_path1,1500,1,0.1,0.4,5\nlatent,latent_path1,2500,2,0.1,0.4,5\n";
  Write(new_dir / "curves_path1.csv", text);
  const auto changes = CompareResults(LoadResults(new_dir), LoadResults(ref_dir));
  const Change* c = Find(changes, "curve", "latent_path1");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->moved) << c->detail;
  EXPECT_THAT(c->detail, HasSubstr("0 of 2 common points"));
  EXPECT_THAT(c->detail, HasSubstr("the new curve ends at 2500"));
  // flat_path1 is only in the reference now.
  const Change* f = Find(changes, "curve", "flat_path1");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->detail, "only in the reference");
}

TEST(Compare, ClaimThatHeldAndNoLongerHoldsExitsOne) {
  const Results ref = LoadResults(Folder("ref_claim", {5, 4, 5}, 0.4, 1.0));
  const Results lost1 = LoadResults(Folder("lost1", {3, 4, 5}, 0.4, 1.0));  // flat 3/5 < 4/5
  const Report r1 = MakeReport(lost1, ref, {});
  EXPECT_EQ(r1.exit_code, 1) << r1.text;
  EXPECT_THAT(r1.text, HasSubstr("LOST   claim1 path1"));
  EXPECT_THAT(r1.text, HasSubstr("MOVED  path1 flat_path1 reached_goal: 5/5 -> 3/5"));
  EXPECT_THAT(r1.text, Not(HasSubstr("selected_setting")));
  // The other way round, the claim is gained: not a failure.
  const Report r2 = MakeReport(ref, lost1, {});
  EXPECT_EQ(r2.exit_code, 0) << r2.text;
  EXPECT_THAT(r2.text, HasSubstr("GAINED claim1 path1"));
  // Claim 2: a ratio above one half, or no ratio (neither reached), fails.
  for (const double ratio : {0.6, std::nan("")}) {
    const Results lost2 = LoadResults(Folder("lost2", {5, 4, 5}, ratio, 1.0));
    const Report r = MakeReport(lost2, ref, {});
    EXPECT_EQ(r.exit_code, 1) << r.text;
    EXPECT_THAT(r.text, HasSubstr("LOST   claim2 path2"));
  }
  // 0: only the other method never reached the goal, so the latent one is faster.
  const auto claims = EvaluateClaims(LoadResults(Folder("zero", {5, 4, 5}, 0, 1.0)), {});
  ASSERT_EQ(claims.size(), 2u);
  EXPECT_TRUE(claims[1].holds) << claims[1].evidence;
}

TEST(Compare, ClaimsOfOneFolderWithTheirNumbers) {
  const Report rep = ClaimsReport(LoadResults(Folder("alone", {5, 3, 5}, 0.4, 1.0)), {});
  EXPECT_EQ(rep.exit_code, 0);
  EXPECT_THAT(rep.text, HasSubstr("fails         claim1 path1"));
  EXPECT_THAT(rep.text, HasSubstr("expert_path1 3/5"));
  EXPECT_THAT(rep.text, HasSubstr("holds         claim2 path2"));
  EXPECT_THAT(rep.text, HasSubstr("vs flat_path2: ratio of medians 0.4 (range over seed pairs 0 - inf"));
}

TEST(Compare, ClaimOneNeedsEveryMethodAndTheTrainPathIsAnOption) {
  const fs::path d = Folder("two_methods", {5, 5, 5}, 0.4, 1.0);
  std::string summary = kSummaryHeader;
  summary += SummaryRowText("path1", "flat", 5, "9e5", 2.0, 0.2);
  summary += SummaryRowText("path1", "latent", 5, "5e5", 2.5, 0.2);
  Write(d / "summary.csv", summary);
  const auto claims = EvaluateClaims(LoadResults(d), {});
  ASSERT_FALSE(claims.empty());
  EXPECT_FALSE(claims[0].evaluable);
  EXPECT_FALSE(claims[0].holds);
  // With path2 as the training path, claim 1 is about path2 (flat 1/5: fails).
  const auto other = EvaluateClaims(LoadResults(Folder("p2", {5, 5, 5}, 0.4, 1.0)), {.train_path = "path2"});
  EXPECT_EQ(other[0].id, "claim1 path2");
  EXPECT_TRUE(other[0].evaluable);
  EXPECT_FALSE(other[0].holds);
  EXPECT_EQ(other[1].id, "claim2 path1");
}

TEST(Compare, InfinityIsNeverAndBadCellsNameFileLineAndColumn) {
  const fs::path d = Folder("cells", {5, 5, 5}, 0.4, 1.0);
  const Results r = LoadResults(d);
  EXPECT_TRUE(std::isinf(r.summary[4].steps_to_goal_median)) << r.summary[4].stage;
  EXPECT_TRUE(std::isnan(r.summary[0].n_reached_goal));
  EXPECT_TRUE(std::isinf(r.ratios[0].steps_ratio_max));

  auto expect_error = [&](const std::string& file, const std::string& text, const std::string& field, int line,
                          const std::string& problem) {
    Write(d / file, text);
    try {
      LoadResults(d);
      ADD_FAILURE() << file << " accepted:\n" << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), (d / file).string());
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_THAT(e.problem(), HasSubstr(problem));
    }
  };
  expect_error("summary.csv", std::string(kSummaryHeader) + SummaryRowText("path1", "flat", 5, "never", 2, 0.2),
               "steps_to_goal_median", 2, "not a number: 'never'");
  expect_error("summary.csv", std::string(kSummaryHeader) + SummaryRowText("path1", "flat", 6, "1", 2, 0.2),
               "n_reached_goal", 2, "6 seeds reached the goal of 5");
  expect_error("summary.csv",
               std::string(kSummaryHeader) + SummaryRowText("path1", "flat", 5, "1", 2, 0.2) +
                   SummaryRowText("path1", "flat", 5, "1", 2, 0.2),
               "stage", 3, "appears twice");
  expect_error("summary.csv", "path,method,stage,setting,n_seeds\npath1,flat,f,s,5\n", "n_reached_goal", 1,
               "missing column");
  Folder("cells", {5, 5, 5}, 0.4, 1.0);
  expect_error("ratios.csv", std::string(kRatiosHeader) + "path2,l,f,flat,0.5,0,1,2.5,5,1,5\n", "latent_reached", 2,
               "expected a count");
  Folder("cells", {5, 5, 5}, 0.4, 1.0);
  expect_error("curves_path1.csv", std::string(kCurvesHeader) + "flat,f,2000,1,0.1,0.4,5\nflat,f,1000,1,0.1,0.4,5\n",
               "env_steps", 3, "increase");
}

std::pair<int, std::string> Hrl(const std::string& args, const std::string& tag) {
  const fs::path out = hrlq::testing::TempDir() / (tag + ".out"), err = hrlq::testing::TempDir() / (tag + ".err");
  const int rc =
      std::system((std::string(HRLQ_HRL_BINARY) + " " + args + " > " + out.string() + " 2> " + err.string()).c_str());
  std::ifstream e(err);
  std::stringstream ss;
  ss << e.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

TEST(CmdCompare, ExitStatusZeroOneTwoAndTheReportFile) {
  const fs::path ref = Folder("cli_ref", {5, 4, 5}, 0.4, 1.0), same = Folder("cli_same", {5, 4, 5}, 0.4, 1.0),
                 lost = Folder("cli_lost", {5, 2, 5}, 0.4, 1.0);
  const fs::path report = hrlq::testing::TempDir() / "report.txt";
  fs::remove(report);
  auto [rc0, err0] = Hrl("compare " + same.string() + " " + ref.string() + " --out " + report.string(), "c0");
  EXPECT_EQ(rc0, 0) << err0;
  std::ifstream in(report);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("0 claim(s) that held in the reference no longer hold"));
  EXPECT_EQ(Hrl("compare " + lost.string() + " " + ref.string(), "c1").first, 1);
  // A missing folder, a folder without summary.csv: one line naming it, exit 2.
  auto [rc2, err2] = Hrl("compare " + (ref / "nope").string() + " " + ref.string(), "c2");
  EXPECT_EQ(rc2, 2);
  EXPECT_THAT(err2, HasSubstr((ref / "nope").string() + ": no such folder"));
  EXPECT_EQ(std::count(err2.begin(), err2.end(), '\n'), 1) << err2;
  const fs::path empty = hrlq::testing::TempDir() / "cli_empty";
  fs::create_directories(empty);
  auto [rc3, err3] = Hrl("compare " + ref.string() + " " + empty.string(), "c3");
  EXPECT_EQ(rc3, 2);
  EXPECT_THAT(err3, HasSubstr((empty / "summary.csv").string()));
  // --out that is a folder: refused before anything is read or written.
  auto [rc4, err4] = Hrl("compare " + ref.string() + " " + ref.string() + " --out " + empty.string(), "c4");
  EXPECT_EQ(rc4, 2);
  EXPECT_THAT(err4, HasSubstr(empty.string()));
}

}  // namespace
}  // namespace hrlq::compare
