// The `hrl policy` subcommands, run as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "cli_fixture.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;

// Runs `hrl <args>`; keeps stdout and stderr in out_ and err_.
class PolicyCli : public hrlq::testing::CliTest {
 protected:
  int Hrl(const std::string& args) {
    const hrlq::testing::HrlRun r = CliTest::Hrl(args);
    out_ = r.out;
    err_ = r.err;
    return r.status;
  }
  std::string out_, err_;
};

TEST_F(PolicyCli, InitWritesALoadableZeroPolicy) {
  struct Case {
    std::string flags;
    PolicyMethod method;
    int command_dim, parameters;
  };
  for (const Case& c : {Case{"--method latent", PolicyMethod::kLatent, 4, 276},
                        Case{"--method latent --latent-dim 2", PolicyMethod::kLatent, 2, 236},
                        Case{"--method expert", PolicyMethod::kExpert, 1, 216},
                        Case{"--method flat --low-level-bias", PolicyMethod::kFlat, 0, 272},
                        Case{"--method expert --high-level-input path", PolicyMethod::kExpert, 1, 216}}) {
    const std::string file = Path("p.json");
    ASSERT_EQ(Hrl("policy init " + c.flags + " --out " + file), 0) << c.flags << ": " << err_;
    const HierarchicalPolicy p = LoadPolicy(file);
    EXPECT_EQ(p.method(), c.method);
    EXPECT_EQ(p.spec().CommandDim(), c.command_dim);
    EXPECT_EQ(p.NumParameters(), c.parameters) << c.flags;
    EXPECT_EQ(p.GetParameters(), Eigen::VectorXd::Zero(c.parameters));
    EXPECT_EQ(p.normalisation().mean, Eigen::VectorXd::Zero(16));
    EXPECT_EQ(p.normalisation().std, Eigen::VectorXd::Ones(16));

    ASSERT_EQ(Hrl("policy show " + file), 0) << err_;
    EXPECT_NE(out_.find(std::string(MethodName(c.method)) + " policy"), std::string::npos) << out_;
    EXPECT_NE(out_.find("parameters: " + std::to_string(c.parameters)), std::string::npos) << out_;
    const bool path_frame = c.flags.find("--high-level-input path") != std::string::npos;
    EXPECT_EQ(p.spec().high_level_input, path_frame ? HighLevelInput::kPathFrame : HighLevelInput::kPose) << c.flags;
    EXPECT_EQ(out_.find("high level sees the path frame") != std::string::npos, path_frame) << out_;
  }
}

TEST_F(PolicyCli, BadFlagsExitTwoAndWriteNothing) {
  const std::string file = Path("never.json");
  const std::pair<std::string, std::string> cases[] = {
      {"--method hrl", "--method: unknown method 'hrl' (expected flat, expert or latent)"},
      {"--method latent --latent-dim 0", "--latent-dim: 0 is not in [1, 16]"},
      {"--method latent --latent-dim 17", "--latent-dim: 17 is not in [1, 16]"},
      {"--method flat --latent-dim 4", "--latent-dim: applies only to --method latent, not flat"},
      {"--method flat --high-level-bias", "--high-level-bias: a flat policy has no high level"},
      {"--method latent --latent-dim four", ""},         // CLI11's own message
      {"--method latent --high-level-input world", ""},  // CLI11's own message
  };
  for (const auto& [flags, message] : cases) {
    EXPECT_EQ(Hrl("policy init " + flags + " --out " + file), 2) << flags;
    if (!message.empty()) {
      EXPECT_EQ(err_, "hrl: error: " + message + "\n");
    }
    EXPECT_FALSE(fs::exists(file)) << flags;
  }
  EXPECT_EQ(Hrl("policy init --method latent"), 2);  // --out is required
  EXPECT_EQ(Hrl("policy init --method latent --out " + dir_.string()), 2);
  // Refused when the flag is read (OutputFileCheck), naming it.
  EXPECT_EQ(err_, "hrl: error: --out: " + dir_.string() +
                      ": is a directory; an output replaces only a regular file (see --help)\n");
}

TEST_F(PolicyCli, ShowReportsACorruptFileOnOneLine) {
  const std::string file = Path("p.json");
  ASSERT_EQ(Hrl("policy init --method expert --out " + file), 0);
  const std::string text = ReadFileOrThrow(file);
  WriteFileAtomic(file, text.substr(0, text.size() - 10));
  EXPECT_EQ(Hrl("policy show " + file), 2);
  EXPECT_EQ(err_.rfind("hrl: error: " + file + ":", 0), 0u) << err_;
  EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
  EXPECT_EQ(Hrl("policy show " + Path("absent.json")), 2);
}

}  // namespace
}  // namespace hrlq
