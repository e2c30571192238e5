#include "core/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "core/checks.h"
#include "core/error.h"

namespace hrlq {
namespace {

TEST(Csv, TextColumnsAreKeptAsText) {
  const std::string text = "method,stage,env_steps,mean\nflat,flat_path1,100,1.5\nlatent,latent_path1,200,NaN\n";
  const CsvTable t = ParseNumericCsv(text, "curves.csv", {"method", "env_steps"}, {"mean"}, {"method", "stage"});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.Text(0, "method"), "flat");
  EXPECT_EQ(t.Text(1, "stage"), "latent_path1");
  EXPECT_EQ(t.rows[1][t.Column("env_steps")], 200);
  EXPECT_TRUE(std::isnan(t.rows[0][t.Column("method")]));
  EXPECT_TRUE(std::isnan(t.rows[1][t.Column("mean")]));
  EXPECT_THROW(t.Text(0, "env_steps"), InputError);
}

TEST(Csv, TextInANumericColumnStaysAnError) {
  const std::string text = "method,env_steps\nflat,abc\n";
  try {
    ParseNumericCsv(text, "curves.csv", {}, {}, {"method"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "env_steps");
  }
}

TEST(CsvWriter, WritesNumbersIntegersAndTextInOneRow) {
  std::ostringstream out;
  CsvWriter w(out, {"method", "env_steps", "mean", "n"});
  w.Row({"latent", 1200.0, 0.1 + 0.2, 5});
  w.Row({"flat", 2400.0, std::nan(""), -3});
  EXPECT_EQ(out.str(), "method,env_steps,mean,n\nlatent,1200,0.30000000000000004,5\nflat,2400,NaN,-3\n");
  // What it writes reads back: text as text, numbers bit for bit, NaN where allowed.
  const CsvTable t = ParseNumericCsv(out.str(), "w.csv", {}, {"mean"}, {"method"});
  EXPECT_EQ(t.Text(0, "method"), "latent");
  EXPECT_EQ(t.rows[0][t.Column("mean")], 0.1 + 0.2);
  EXPECT_TRUE(std::isnan(t.rows[1][t.Column("mean")]));
}

TEST(CsvWriter, NumericRowsSpellNaNAsEveryWriterDoes) {
  std::ostringstream out;
  CsvWriter w(out, {"a", "b", "c"});
  const std::vector<double> row = {1.5, std::nan(""), -std::numeric_limits<double>::infinity()};
  w.Row(row);
  EXPECT_EQ(out.str(), "a,b,c\n1.5,NaN,-inf\n");
  EXPECT_EQ(FormatDouble(std::nan("")), "NaN");
  EXPECT_EQ(FormatDouble(0.015), "0.015");
  // Files written before with "nan" still read.
  EXPECT_TRUE(std::isnan(ParseNumericCsv("a\nnan\n", "old.csv", {}, {"a"}).rows[0][0]));
}

TEST(CsvReader, InfinitiesReadBackOnlyInTheColumnsThatMayHoldThem) {
  std::ostringstream out;
  CsvWriter w(out, {"stage", "steps_to_goal_median", "mean"});
  w.Row({"flat_path1", std::numeric_limits<double>::infinity(), 1.5});
  w.Row({"latent_path1", -std::numeric_limits<double>::infinity(), std::nan("")});
  w.Row({"expert_path1", std::nan(""), 2.0});
  CsvSchema schema;
  schema.text = {"stage"};
  schema.inf_allowed = {"steps_to_goal_median"};
  schema.nan_allowed = {"mean"};
  const CsvTable t = ParseNumericCsv(out.str(), "summary.csv", schema);
  const size_t s = t.Column("steps_to_goal_median");
  EXPECT_EQ(t.rows[0][s], std::numeric_limits<double>::infinity());
  EXPECT_EQ(t.rows[1][s], -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(t.rows[2][s]));  // a column that may be infinite may be missing too
  EXPECT_TRUE(std::isnan(t.rows[1][t.Column("mean")]));
  // NaN allowed is not inf allowed: the same file with "inf" under mean fails,
  // naming the file, the line and the column.
  schema.inf_allowed.clear();
  schema.nan_allowed = {"mean", "steps_to_goal_median"};
  try {
    ParseNumericCsv(out.str(), "summary.csv", schema);
    FAIL() << "inf accepted in a NaN-only column";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "summary.csv");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "steps_to_goal_median");
    EXPECT_EQ(e.problem(), "not finite: inf");
  }
}

TEST(CsvWriter, QuotesTextOnlyWhereAskedOrNeeded) {
  std::ostringstream plain, quoted;
  CsvWriter p(plain, {"name", "x"});
  p.Row({"path 1", 1});
  p.Row({"2 ms, 60 it", 2});
  p.Row({"say \"hi\"", 3});
  EXPECT_EQ(plain.str(), "name,x\npath 1,1\n\"2 ms, 60 it\",2\n\"say \"\"hi\"\"\",3\n");
  CsvWriter q(quoted, {"name", "x"}, CsvWriter::Text::kQuoted);
  q.Row({"reference", 0.5});
  EXPECT_EQ(quoted.str(), "name,x\n\"reference\",0.5\n");
}

TEST(CsvWriter, AppendsWithoutASecondHeader) {
  std::ostringstream out;
  out << "a,b\n1,2\n";
  CsvWriter w(out, {"a", "b"}, CsvWriter::Text::kPlain, /*header_written=*/true);
  w.Row(std::vector<double>{3, 4});
  EXPECT_EQ(out.str(), "a,b\n1,2\n3,4\n");
}

TEST(FormatDuration, RoundsToTheSecondAndNamesTheUnits) {
  EXPECT_EQ(FormatDuration(0), "0s");
  EXPECT_EQ(FormatDuration(59.4), "59s");
  EXPECT_EQ(FormatDuration(59.6), "1m00s");
  EXPECT_EQ(FormatDuration(450), "7m30s");
  EXPECT_EQ(FormatDuration(7500), "2h05m");
  EXPECT_EQ(FormatDuration(-1), "?");
  EXPECT_EQ(FormatDuration(std::nan("")), "?");
}

}  // namespace
}  // namespace hrlq
