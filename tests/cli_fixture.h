#pragma once
// A test fixture that runs the real `hrl` program (HRLQ_HRL_BINARY) as a user
// would, in a fresh temporary directory per test (TempDirTest).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "temp_dir_test.h"

namespace hrlq::testing {

struct HrlRun {
  int status = -1;  // exit status, -1 if killed
  std::string out, err;
};

class CliTest : public TempDirTest {
 protected:
  static std::string Source(const std::string& relative) { return std::string(HRLQ_SOURCE_DIR) + "/" + relative; }
  // Runs `hrl <args>` (args are passed to the shell as written), in `cwd`
  // if given; with `timeout_s`, killed after that long (status 124); `env`:
  // variable assignments for the command ("NAME=value ...").
  HrlRun Hrl(const std::string& args, const std::string& cwd = "", int timeout_s = 0,
             const std::string& env = "") const {
    const auto out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = (cwd.empty() ? std::string() : "cd '" + cwd + "' && ") +
                            (env.empty() ? std::string() : env + " ") +
                            (timeout_s > 0 ? "timeout " + std::to_string(timeout_s) + " " : std::string()) + "'" +
                            HRLQ_HRL_BINARY + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int raw = std::system(cmd.c_str());
    HrlRun r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = Read(out);
    r.err = Read(err);
    return r;
  }
  static int Lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
  }
};

}  // namespace hrlq::testing
