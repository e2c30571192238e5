// results/README.md's storage policy for the committed reference results:
// at most 25 MB in all and 1 MB per file; no ARS checkpoints, videos, sweep
// tracks or simulated replay trajectories.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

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

}  // namespace
}  // namespace hrlq
