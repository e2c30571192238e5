#include "testing/temp_dir.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace hrlq::testing {

const std::filesystem::path& TempDir() {
  // Never destroyed: the atexit handler below runs after static destructors
  // registered later than it would.
  static const std::filesystem::path* const dir = [] {
    auto* d =
        new std::filesystem::path(std::filesystem::temp_directory_path() / ("hrlq_test_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(TempDir(), ec);
    });
    return d;
  }();
  return *dir;
}

}  // namespace hrlq::testing
