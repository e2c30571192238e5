// One libFuzzer executable per target: compiled with HRLQ_FUZZ_TARGET set to
// the target's name (tests/fuzz/CMakeLists.txt). InputError is accepted;
// every other exception escapes to std::terminate, which libFuzzer reports
// as a crash with the input that caused it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "fuzz_targets.h"

namespace {
const hrlq::fuzz::FuzzTarget* target = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  target = hrlq::fuzz::FindFuzzTarget(HRLQ_FUZZ_TARGET);
  if (target == nullptr) {
    std::fprintf(stderr, "no fuzz target %s\n", HRLQ_FUZZ_TARGET);
    std::exit(1);
  }
  // Experiments name path and policy files relative to the repository root
  // (bench/experiments/*.yaml), as `hrl batch` run from there reads them.
  if (::chdir(HRLQ_SOURCE_DIR) != 0) std::perror(HRLQ_SOURCE_DIR);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  try {
    target->run(input);
  } catch (const hrlq::InputError&) {
  }
  return 0;
}
