#include "core/csv.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace hrlq
