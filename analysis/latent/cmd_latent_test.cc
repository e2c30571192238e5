// hrl latent sweep: bad input is one line naming the file or flag, exit 2, no output.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "testing/temp_dir.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::pair<int, std::string> Hrl(const std::string& args) {
  const fs::path err = hrlq::testing::TempDir() / "hrlq_cmd_latent_test.err";
  const int rc = std::system((std::string(HRLQ_HRL_BINARY) + " " + args + " > /dev/null 2> " + err.string()).c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

fs::path Dir() {
  const fs::path d = hrlq::testing::TempDir() / "hrlq_cmd_latent_test";
  fs::create_directories(d);
  return d;
}

// The expert's steering input is a 1-D command: the sweep runs it as one row
// of inputs -1 .. 1 (how the expert baseline's turning rates per input are
// measured in the learning-budget work).
TEST(CmdLatent, ExpertPolicySweepsItsSteeringInput) {
  const fs::path ex = Dir() / "expert.json", out = Dir() / "expert_out";
  ASSERT_EQ(Hrl("policy init --method expert --out " + ex.string()).first, 0);
  fs::remove_all(out);
  auto [rc, err] =
      Hrl("latent sweep --policy " + ex.string() + " --grid 3 --steps 20 --starts 1 --out " + out.string());
  ASSERT_EQ(rc, 0) << err;
  std::ifstream f(out / "sweep.csv");
  std::string header, line;
  std::getline(f, header);
  EXPECT_NE(header.find("latent_0"), std::string::npos) << header;
  EXPECT_EQ(header.find("latent_1"), std::string::npos) << header;
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_TRUE(fs::exists(out / "summary.txt"));
  EXPECT_TRUE(fs::exists(out / "sweep_slice.png"));
}

TEST(CmdLatent, FlatPolicyAxisPastKAndMissingRuns) {
  const fs::path flat = Dir() / "flat.json", lat = Dir() / "lat.json", out = Dir() / "out";
  ASSERT_EQ(Hrl("policy init --method flat --out " + flat.string()).first, 0);
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + lat.string()).first, 0);
  fs::remove_all(out);
  auto [rc, err] = Hrl("latent sweep --policy " + flat.string() + " --out " + out.string());
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("flat.json"), std::string::npos) << err;
  EXPECT_NE(err.find("latent or expert policy"), std::string::npos) << err;
  std::tie(rc, err) = Hrl("latent sweep --policy " + lat.string() + " --axes 0,2 --out " + out.string());
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("axis 2 is past"), std::string::npos) << err;
  fs::create_directories(Dir() / "stage");
  std::tie(rc, err) = Hrl("latent sweep --runs " + (Dir() / "stage").string() + " --out " + out.string());
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("no seed<k>/policy.json"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CmdLatent, SmallSweepWritesItsFiles) {
  const fs::path lat = Dir() / "lat.json", out = Dir() / "small";
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + lat.string()).first, 0);
  fs::remove_all(out);
  const auto [rc, err] =
      Hrl("latent sweep --policy " + lat.string() + " --grid 2 --steps 20 --starts 1 --out " + out.string());
  ASSERT_EQ(rc, 0) << err;
  for (const char* f : {"sweep.csv", "tracks.csv", "summary.csv", "summary.txt", "sweep_slice.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

// --label names the low level in the titles and the printed summary; a
// blank one is refused before anything is written.
TEST(CmdLatent, LabelNamesTheLowLevel) {
  const fs::path lat = Dir() / "lat_label.json", out = Dir() / "labelled", log = Dir() / "labelled.out";
  ASSERT_EQ(Hrl("policy init --method latent --latent-dim 2 --out " + lat.string()).first, 0);
  fs::remove_all(out);
  const std::string args = "latent sweep --policy " + lat.string() + " --grid 2 --steps 20 --starts 1 --out ";
  auto [rc, err] = Hrl(args + out.string() + " --label '  '");
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("--label: must not be blank"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(std::system((std::string(HRLQ_HRL_BINARY) + " " + args + out.string() + " --label 'coupled, path 1' > " +
                         log.string() + " 2>&1")
                            .c_str()),
            0);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("coupled, path 1: latent policy, k = 2"), std::string::npos) << ss.str();
  EXPECT_TRUE(fs::exists(out / "sweep_slice.png"));
}

}  // namespace
