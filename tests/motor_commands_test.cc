#include "sim/motor_commands.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hrlq {
namespace {

std::string Header() {
  std::string h = "t";
  for (const auto& n : MotorColumnNames()) h += "," + n;
  return h + "\n";
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseMotorCommands(text, "cmds.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MotorCommands, ZeroOrderHold) {
  const auto t = ParseMotorCommands(Header() + "0,1,1,1,1,1,1,1,1\n0.5,2,2,2,2,2,2,2,2\n", "c.csv");
  EXPECT_DOUBLE_EQ(t.At(0.0)[0], 1.0);
  EXPECT_DOUBLE_EQ(t.At(0.499)[3], 1.0);
  EXPECT_DOUBLE_EQ(t.At(0.5)[3], 2.0);
  EXPECT_DOUBLE_EQ(t.At(100)[7], 2.0);
  const auto late = ParseMotorCommands(Header() + "1,1,1,1,1,1,1,1,1\n", "c.csv");
  EXPECT_DOUBLE_EQ(late.At(0.5)[0], MinitaurLayout::kResetMotorAngle);  // before the first row
}

TEST(MotorCommands, AlternativeColumnNamesAndExtraColumns) {
  const auto t = ParseMotorCommands("t,m0,m1,m2,m3,m4,m5,m6,m7,note\n0,1,2,3,4,5,6,0,1,9\n", "c.csv");
  EXPECT_DOUBLE_EQ(t.At(0)[4], 5.0);
  std::string h = "t";
  for (const auto& n : MotorColumnNames()) h += "," + n + "_joint";
  EXPECT_DOUBLE_EQ(ParseMotorCommands(h + "\n0,1,2,3,4,5,6,0,1.5\n", "c.csv").At(0)[7], 1.5);
}

TEST(MotorCommands, BadFilesNameFileLineAndColumn) {
  EXPECT_NE(ErrorOf("t,m0\n0,1\n").find("cmds.csv:1: motor_front_leftR: missing motor column"), std::string::npos)
      << ErrorOf("t,m0\n0,1\n");
  EXPECT_NE(ErrorOf(Header() + "0,1,1,1,1,1,1,1,1\n0,1,1,1,1,1,1,1,1\n").find("cmds.csv:3: t: times must increase"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "0,1,1,1,x,1,1,1,1\n").find("cmds.csv:2: motor_back_leftR: not a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "0,1,1,1,nan,1,1,1,1\n").find("cmds.csv:2: motor_back_leftR"), std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "0,90,1,1,1,1,1,1,1\n").find("degrees given?"), std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "-1,1,1,1,1,1,1,1,1\n").find("t: time must be >= 0"), std::string::npos);
  EXPECT_NE(ErrorOf(Header()).find("no command rows"), std::string::npos);
  EXPECT_NE(ErrorOf(Header() + "0,1,1\n").find("expected 9 cells, found 3"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("empty file"), std::string::npos);
}

}  // namespace
}  // namespace hrlq
