#include "learn/ars_checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "bit_equality.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/random.h"
#include "temp_dir_test.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;

using hrlq::testing::SameBits;

class ArsCheckpointTest : public testing::TempDirTest {
 protected:
  std::string LoadError(const fs::path& path) {
    try {
      LoadArsCheckpoint(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

ArsState TrickyState() {
  // Random bit patterns (all exponents) plus the edge cases of JSON numbers.
  Rng rng(42);
  Eigen::VectorXd params(40);
  for (int i = 0; i < 30; ++i) {
    uint64_t bits = rng.NextU64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    params[i] = std::isfinite(v) ? v : rng.Normal();
  }
  params.tail(10) << -0.0, 0.1, 1.0 / 3.0, std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::max(), -std::numeric_limits<double>::min(), 1e300, std::nextafter(1.0, 2.0),
      HUGE_VAL, -HUGE_VAL;
  ArsState s;
  s.params = params;
  s.obs_stats.Set(123456789012, Eigen::Vector3d(0.1, -2.5e-7, 3.0), Eigen::Vector3d(1e9, 0.2, 7.0 / 9.0));
  s.iteration = 17;
  s.env_steps = (int64_t{1} << 40) + 3;
  s.episodes = 544;
  s.eval_env_steps = 9;
  s.eval_episodes = 3;
  return s;
}

TEST_F(ArsCheckpointTest, StateAndOptionsRoundTripBitForBit) {
  ArsCheckpoint c;
  c.state = TrickyState();
  c.options.version = ArsVersion::kV1;
  c.options.use_top_directions = false;
  c.options.step_size = 0.1 + 0.2;
  c.options.noise_std = 1.0 / 7.0;
  c.options.num_directions = 5;
  c.options.top_directions = 99;
  c.options.seed = 0xfedcba9876543210ULL;
  c.options.eval_episodes = 0;
  c.options.pair_shares_episode_seed = false;
  SaveArsCheckpoint(dir_ / "sub" / "c.json", c);
  const ArsCheckpoint back = LoadArsCheckpoint(dir_ / "sub" / "c.json");
  EXPECT_TRUE(SameBits(back.state.params, c.state.params));
  EXPECT_EQ(back.state.obs_stats.count(), c.state.obs_stats.count());
  EXPECT_TRUE(SameBits(back.state.obs_stats.mean(), c.state.obs_stats.mean()));
  EXPECT_TRUE(SameBits(back.state.obs_stats.m2(), c.state.obs_stats.m2()));
  EXPECT_EQ(back.state.iteration, 17);
  EXPECT_EQ(back.state.env_steps, c.state.env_steps);
  EXPECT_EQ(back.state.episodes, 544);
  EXPECT_EQ(back.state.eval_env_steps, 9);
  EXPECT_EQ(back.state.eval_episodes, 3);
  EXPECT_EQ(ArsOptionsToJson(back.options), ArsOptionsToJson(c.options));
  EXPECT_EQ(back.options.seed, 0xfedcba9876543210ULL);
  EXPECT_EQ(back.options.step_size, 0.1 + 0.2);
  // No temporary left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "sub")) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST_F(ArsCheckpointTest, NanSurvivesAsNan) {
  ArsState s = TrickyState();
  s.params[0] = std::nan("");
  const ArsState back = ArsStateFromJson(ArsStateToJson(s), "mem");
  EXPECT_TRUE(std::isnan(back.params[0]));
}

// Checkpoints of the study runs (results/reference/study_budget, kept in
// tests/data/old_checkpoints/ since reference results hold no checkpoints)
// were written before the options went through the shared visitor: read
// and written again, they must come out byte for byte (the format did not
// change).
TEST_F(ArsCheckpointTest, CommittedCheckpointsReadAndWriteBackByteForByte) {
  const fs::path runs = fs::path(HRLQ_SOURCE_DIR) / "tests/data/old_checkpoints";
  int checked = 0;
  for (const auto& e : fs::recursive_directory_iterator(runs)) {
    if (e.path().extension() != ".json") continue;
    const ArsCheckpoint c = LoadArsCheckpoint(e.path());
    SaveArsCheckpoint(dir_ / "again.json", c);
    EXPECT_EQ(ReadFileOrThrow(dir_ / "again.json"), ReadFileOrThrow(e.path())) << e.path();
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST_F(ArsCheckpointTest, RepeatedKeysAreRefused) {
  ArsCheckpoint c;
  c.state.params = Eigen::Vector2d(1, 2);
  c.state.obs_stats = RunningStats(0);
  SaveArsCheckpoint(dir_ / "good.json", c);
  std::string text = ReadFileOrThrow(dir_ / "good.json");
  // A second "iteration" key in state: nlohmann alone would keep the last.
  const size_t at = text.find("\"iteration\": 0");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"iteration\": 7,\n  ");
  const fs::path twice = Write("twice.json", text);
  EXPECT_EQ(LoadError(twice), twice.string() + ": state.iteration: repeated field");
}

TEST_F(ArsCheckpointTest, ErrorsNameTheFileAndTheField) {
  EXPECT_EQ(LoadError(dir_ / "absent.json"), (dir_ / "absent.json").string() + ": cannot open file");
  const fs::path bad = Write("bad.json", "{\"format\": ");
  EXPECT_NE(LoadError(bad).find(bad.string() + ":1: invalid JSON"), std::string::npos) << LoadError(bad);
  const fs::path foreign = Write("foreign.json", R"({"format": "something-else", "format_version": 1})");
  EXPECT_EQ(LoadError(foreign),
            foreign.string() + ": format: expected \"hrlq-ars-checkpoint\", found \"something-else\"");

  ArsCheckpoint c;
  c.state.params = Eigen::Vector2d(1, 2);
  c.state.obs_stats = RunningStats(0);
  SaveArsCheckpoint(dir_ / "good.json", c);
  const std::string good = ReadFileOrThrow(dir_ / "good.json");
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return Write("edited.json", text);
  };
  const fs::path p1 = edited("\"iteration\"", "\"iterations\"");
  EXPECT_EQ(LoadError(p1), p1.string() + ": state.iteration: missing field");
  const fs::path p2 = edited("\"params\": [", "\"params\": [\"x\", ");
  EXPECT_EQ(LoadError(p2), p2.string() + ": state.params[0]: expected a number, found \"x\"");
  const fs::path p3 = edited("\"num_directions\": 16", "\"num_directions\": 0");
  EXPECT_EQ(LoadError(p3), p3.string() + ": options: num_directions: must be in [1, 10000], got 0");
  const fs::path p4 = edited("\"version\": \"V2\"", "\"version\": 2");
  EXPECT_EQ(LoadError(p4), p4.string() + ": options.version: unknown value 2 (expected one of: V1, V2)");
  const fs::path p5 = edited("\"seed\": 1", "\"seed\": -1");
  EXPECT_EQ(LoadError(p5), p5.string() + ": options.seed: expected an integer >= 0");
  const fs::path p6 = edited("\"eval_episodes\": 1", "\"eval_episodes\": 4294967296");
  EXPECT_EQ(LoadError(p6), p6.string() + ": options.eval_episodes: integer out of range: 4294967296");
}

}  // namespace
}  // namespace hrlq
