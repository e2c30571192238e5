#pragma once
// The parsers of user input, one fuzz target each (tests/README.md).
//
// A target feeds its input to the real parser, as the program would read it
// from a file. Success and InputError (a user's mistake, reported in one
// line) are the accepted outcomes: the target lets every other exception
// escape, and a crash, a failed HRLQ_CHECK, a sanitizer report or a hang is
// a finding. The same functions run the committed regression inputs and seed
// corpora in the normal ctest (fuzz_regression_test.cc), so a fixed finding
// stays fixed without clang.
#include <string>
#include <vector>

namespace hrlq::fuzz {

struct FuzzTarget {
  const char* name;  // the folder names under tests/fuzz/{seeds,regressions}/
  // Parses `input`; throws InputError on bad input (the caller accepts it).
  void (*run)(const std::string& input);
};

// The engine's parsers (src/), and the analysis parsers (analysis/logs;
// empty when the analysis tools are not built).
const std::vector<FuzzTarget>& EngineFuzzTargets();
const std::vector<FuzzTarget>& LogFuzzTargets();

// Both lists; nullptr if there is no target of that name.
const FuzzTarget* FindFuzzTarget(const std::string& name);

// Writes `input` to a file of this process's scratch folder and returns its
// path, for parsers that only read files (each call reuses the same name).
std::string ScratchFile(const std::string& name, const std::string& input);

}  // namespace hrlq::fuzz
