// Every committed fuzz input through its parser, in the normal ctest: the
// crashes found by `make fuzz` (tests/fuzz/regressions/<target>/, fixed since)
// and the seed corpora (tests/fuzz/corpus.txt). Each must parse or give
// one InputError of one line that names the parser's source; any other
// exception, or a crash, fails the test.
#include <glob.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "fuzz_targets.h"

namespace hrlq::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(HRLQ_SOURCE_DIR) / "tests" / "fuzz";

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<fs::path> Regressions(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = kFuzzDir / "regressions" / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The files of `target`'s globs in corpus.txt.
std::vector<fs::path> Seeds(const std::string& target) {
  std::vector<fs::path> files;
  std::ifstream in(kFuzzDir / "corpus.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string name, pattern;
    if (!(words >> name) || name[0] == '#' || name != target) continue;
    while (words >> pattern) {
      glob_t g{};
      if (::glob((fs::path(HRLQ_SOURCE_DIR) / pattern).c_str(), 0, nullptr, &g) == 0)
        for (size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
      ::globfree(&g);
    }
  }
  return files;
}

// Runs one input; returns "" if the outcome is accepted, else what went wrong.
std::string Check(const FuzzTarget& target, const fs::path& file) {
  try {
    target.run(ReadBytes(file));
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find('\n') != std::string::npos) return "error of several lines: " + what;
    if (what.find(e.source()) != 0) return "error not starting with its source: " + what;
  } catch (const std::exception& e) {
    return std::string("exception other than InputError: ") + e.what();
  }
  return "";
}

std::vector<std::string> TargetNames() {
  std::vector<std::string> names;
  for (const auto* list : {&EngineFuzzTargets(), &LogFuzzTargets()})
    for (const FuzzTarget& t : *list) names.push_back(t.name);
  return names;
}

class FuzzInputs : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzInputs, RegressionsAndSeedsParseOrFailCleanly) {
  const FuzzTarget* target = FindFuzzTarget(GetParam());
  ASSERT_NE(target, nullptr);
  // From the repository root, like the fuzzers: experiments name their path
  // files relative to it (each ctest test is a process of its own).
  fs::current_path(HRLQ_SOURCE_DIR);
  const auto seeds = Seeds(GetParam());
  EXPECT_FALSE(seeds.empty()) << "no seed of " << GetParam() << " in tests/fuzz/corpus.txt";
  for (const fs::path& f : Regressions(GetParam())) EXPECT_EQ(Check(*target, f), "") << f;
  for (const fs::path& f : seeds) EXPECT_EQ(Check(*target, f), "") << f;
}

INSTANTIATE_TEST_SUITE_P(Fuzz, FuzzInputs, ::testing::ValuesIn(TargetNames()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// Every folder of inputs belongs to a target (a renamed target keeps its inputs).
TEST(FuzzInputsFolders, NameTargets) {
  for (const auto& kind : {"regressions", "seeds"}) {
    if (!fs::is_directory(kFuzzDir / kind)) continue;
    for (const auto& e : fs::directory_iterator(kFuzzDir / kind)) {
      const std::string name = e.path().filename().string();
      // The log parsers' targets exist only with the analysis tools.
      if (LogFuzzTargets().empty() &&
          (name == "robot_log" || name == "mocap" || name == "c3d" || name == "marker_layout"))
        continue;
      EXPECT_NE(FindFuzzTarget(name), nullptr) << e.path();
    }
  }
}

}  // namespace
}  // namespace hrlq::fuzz
