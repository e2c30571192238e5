#pragma once
// The test binary fails any test that logs a warning through spdlog
// (tests/test_main.cc): warnings are data. A test that means to provoke one
// holds an ExpectWarnings for the span; the warnings logged meanwhile are
// collected here instead, for the test to check.
#include <string>
#include <vector>

namespace hrlq::testing {

class ExpectWarnings {
 public:
  ExpectWarnings();
  ~ExpectWarnings();
  ExpectWarnings(const ExpectWarnings&) = delete;
  ExpectWarnings& operator=(const ExpectWarnings&) = delete;
  // The messages of the warnings (and errors) logged since construction.
  std::vector<std::string> messages() const;
};

}  // namespace hrlq::testing
