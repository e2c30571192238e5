// Without the analysis tools there are no log parsers to fuzz.
#include "fuzz_targets.h"

namespace hrlq::fuzz {

const std::vector<FuzzTarget>& LogFuzzTargets() {
  static const std::vector<FuzzTarget> none;
  return none;
}

}  // namespace hrlq::fuzz
