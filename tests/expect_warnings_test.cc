#include "expect_warnings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>

namespace hrlq::testing {
namespace {
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Run only by WarningFixture.FailsATestThatWarns, in a child process: a test
// that warns without expecting it.
TEST(WarningFixture, DISABLED_WarnsUnexpectedly) { spdlog::warn("deliberate warning {}", 42); }

TEST(WarningFixture, FailsATestThatWarns) {
  std::array<char, 4096> self{};
  const ssize_t n = readlink("/proc/self/exe", self.data(), self.size() - 1);
  ASSERT_GT(n, 0);
  const std::string cmd = std::string(self.data(), n) +
                          " --gtest_also_run_disabled_tests"
                          " --gtest_filter=WarningFixture.DISABLED_WarnsUnexpectedly 2>&1";
  FILE* child = popen(cmd.c_str(), "r");
  ASSERT_NE(child, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  for (size_t got; (got = fread(buf.data(), 1, buf.size(), child)) > 0;) out.append(buf.data(), got);
  const int status = pclose(child);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_NE(WEXITSTATUS(status), 0) << out;
  EXPECT_THAT(out, HasSubstr("warning logged: deliberate warning 42"));
  EXPECT_THAT(out, HasSubstr("[  FAILED  ] WarningFixture.DISABLED_WarnsUnexpectedly"));
}

TEST(WarningFixture, ExpectedWarningsAreCollectedNotFailed) {
  {
    const ExpectWarnings expect;
    spdlog::info("not collected: below warning level");
    spdlog::warn("first");
    spdlog::error("second");
    EXPECT_THAT(expect.messages(), ElementsAre("first", "second"));
  }
  const ExpectWarnings again;
  EXPECT_TRUE(again.messages().empty()) << "each ExpectWarnings starts empty";
}

}  // namespace
}  // namespace hrlq::testing
