#pragma once
// A folder of this test process's own under the system's temporary folder.
// ctest runs every test of a binary as its own process, in parallel, so
// fixed names directly under /tmp collide between tests (one test reading
// the error output another one wrote); names under TempDir() do not.
#include <filesystem>

namespace hrlq::testing {

// temp_directory_path()/hrlq_test_<pid>, created on first use, removed at exit.
const std::filesystem::path& TempDir();

}  // namespace hrlq::testing
