#pragma once
// A test fixture that runs the real `hrl` program (HRLQ_HRL_BINARY) as a user
// would, in a fresh temporary directory per test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hrlq::testing {

struct HrlRun {
  int status = -1;  // exit status, -1 if killed
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hrlq_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A file in the test directory; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Read(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static std::string Source(const std::string& relative) { return std::string(HRLQ_SOURCE_DIR) + "/" + relative; }
  // Runs `hrl <args>` (args are passed to the shell as written), in `cwd`
  // if given; with `timeout_s`, killed after that long (status 124).
  HrlRun Hrl(const std::string& args, const std::string& cwd = "", int timeout_s = 0) const {
    const auto out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = (cwd.empty() ? std::string() : "cd '" + cwd + "' && ") +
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

  std::filesystem::path dir_;
};

}  // namespace hrlq::testing
