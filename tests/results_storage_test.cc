// results/README.md's storage policy for the committed reference results:
// at most 25 MB in all and 1 MB per file; no ARS checkpoints, videos, sweep
// tracks or simulated replay trajectories.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "cli_fixture.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;

TEST(ResultsStorage, ReferenceFolderKeepsItsPolicy) {
  const fs::path root = fs::path(HRLQ_SOURCE_DIR) / "results" / "reference";
  ASSERT_TRUE(fs::is_directory(root));
  constexpr uintmax_t kMaxTotal = 25'000'000, kMaxFile = 1'000'000;
  uintmax_t total = 0;
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    const std::string rel = fs::relative(e.path(), root).string();
    ++files;
    total += e.file_size();
    EXPECT_LE(e.file_size(), kMaxFile) << rel;
    EXPECT_NE(name, "checkpoint.json") << rel << ": a finished run needs no checkpoint";
    EXPECT_NE(name, "tracks.csv") << rel << ": sweep tracks are not committed";
    EXPECT_NE(name, "sim_trajectories.csv") << rel;
    for (const char* video : {".mp4", ".avi", ".mkv"})
      EXPECT_NE(e.path().extension().string(), video) << rel << ": videos are not committed (a still is)";
  }
  EXPECT_GT(files, 0);
  EXPECT_LE(total, kMaxTotal) << files << " files";
}

// The committed quick references are the runs of their experiment files:
// `hrl batch --dry-run` over them plans nothing to train. They were trained
// elsewhere (results/quick_v2, then moved) and before the run identity's
// schema, the older one under the experiment name quick and on the v1
// physics: the runs match by identity (learn/run_folder.h), not by the
// names of their files.
using CommittedResults = hrlq::testing::CliTest;
TEST_F(CommittedResults, TheQuickReferencesAreTheRunsOfTheirExperimentFiles) {
  for (const auto& [experiment, folder] : {std::pair{"bench/experiments/quick.yaml", "results/reference/quick_v2"},
                                           std::pair{"bench/experiments/quick_v1.yaml", "results/reference/quick"}}) {
    const auto r = Hrl(std::string("batch ") + experiment + " --results " + folder + " --dry-run", HRLQ_SOURCE_DIR);
    EXPECT_EQ(r.status, 0) << experiment << ": " << r.err;
    EXPECT_THAT(r.out, ::testing::ContainsRegex("total: [0-9]+ runs: [0-9]+ done, 0 partial, 0 to do"))
        << experiment << ":\n"
        << r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0);
  }
}

}  // namespace
}  // namespace hrlq
