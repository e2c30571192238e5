#include "core/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "temp_dir_test.h"

namespace hrlq {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

class AtomicFile : public testing::TempDirTest {
 protected:
  // Names of temporaries (".tmp." in the name) in `dir`.
  static std::vector<std::string> Temporaries(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path().filename().string());
    return out;
  }
};

TEST_F(AtomicFile, ReplacesARegularFileOrNothing) {
  const fs::path p = dir_ / "sub" / "out.txt";
  WriteFileAtomic(p, "one");
  EXPECT_EQ(Read(p), "one");
  WriteFileAtomic(p, "two");
  EXPECT_EQ(Read(p), "two");
  EXPECT_TRUE(Temporaries(p.parent_path()).empty());
}

// Every target that is not a regular file, and every output that cannot be
// written: an InputError naming the path as given (never the temporary),
// the thing there left as it was, no temporary left behind.
TEST_F(AtomicFile, RefusesWhatIsNotARegularFileAndNamesTheUsersPath) {
  const fs::path elsewhere = dir_ / "elsewhere.txt";
  std::ofstream(elsewhere) << "keep";
  fs::create_directories(dir_ / "a_dir");
  ASSERT_EQ(::mkfifo((dir_ / "a_fifo").c_str(), 0600), 0);
  fs::create_symlink(elsewhere, dir_ / "a_link");
  std::ofstream(dir_ / "a_file") << "x";
  struct Case {
    std::string path;
    std::string problem;
    std::function<bool()> unchanged;
  };
  const std::vector<Case> cases = {
      {"", "empty", [] { return true; }},
      {(dir_ / "a_dir").string(), "is a directory", [&] { return fs::is_directory(dir_ / "a_dir"); }},
      {(dir_ / "a_dir/").string(), "names a folder", [&] { return fs::is_directory(dir_ / "a_dir"); }},
      {(dir_ / "a_fifo").string(), "is a FIFO", [&] { return fs::is_fifo(dir_ / "a_fifo"); }},
      {(dir_ / "a_link").string(), "is a symbolic link",
       [&] { return fs::is_symlink(dir_ / "a_link") && Read(elsewhere) == "keep"; }},
      {(dir_ / "a_file" / "x.txt").string(), "cannot create its folder", [&] { return Read(dir_ / "a_file") == "x"; }},
      {"/proc/hrlq_test_output.txt", "cannot create a file in /proc", [] { return true; }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    try {
      WriteFileAtomic(c.path, "new");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), c.path.empty() ? "''" : c.path);
      EXPECT_THAT(e.problem(), HasSubstr(c.problem));
      EXPECT_THAT(std::string(e.what()), ::testing::Not(HasSubstr(".tmp.")));
    }
    EXPECT_TRUE(c.unchanged());
    EXPECT_TRUE(Temporaries(dir_).empty());
  }
  // A device is refused by the check every writer makes first (not written:
  // a regression here must not replace the machine's /dev/null).
  try {
    CheckOutputPath("/dev/null");
    ADD_FAILURE() << "no error for /dev/null";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/null: is a device; an output replaces only a regular file");
  }
}

TEST_F(AtomicFile, SigtermRemovesOpenTemporaries) {
  for (int sig : {SIGTERM, SIGINT}) {
    struct sigaction now {};
    ::sigaction(sig, nullptr, &now);
    if (now.sa_handler == SIG_IGN) continue;  // a background job ignores SIGINT; so does the writer then
    const fs::path p = dir_ / "out.txt";
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      AtomicOutputFile f(p);
      f.stream() << "partial";
      f.stream().flush();
      ::raise(sig);
      ::_exit(0);  // not reached: the default action ends the process
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "the signal still ends the process";
    EXPECT_TRUE(Temporaries(dir_).empty()) << "signal " << sig;
    EXPECT_FALSE(fs::exists(p));
  }
}

TEST_F(AtomicFile, TheNextWriteRemovesTemporariesOfDeadProcessesOnly) {
  const fs::path p = dir_ / "out.txt";
  const pid_t dead = ::fork();
  ASSERT_GE(dead, 0);
  if (dead == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);
  const std::string prefix = TemporaryNamePrefix(p);
  const std::string stale = prefix + std::to_string(dead) + ".0";
  const std::string alive = prefix + std::to_string(::getppid()) + ".0";  // our parent is running
  const std::string other_host = "out.txt.tmp.some-other-host." + std::to_string(dead) + ".0";
  const std::string other_file =
      "other.txt.tmp." + prefix.substr(std::string("out.txt.tmp.").size()) + std::to_string(dead) + ".0";
  for (const auto& n : {stale, alive, other_host, other_file}) std::ofstream(dir_ / n) << "left";
  WriteFileAtomic(p, "new");
  EXPECT_EQ(Read(p), "new");
  EXPECT_FALSE(fs::exists(dir_ / stale)) << "a dead process's temporary is removed";
  EXPECT_TRUE(fs::exists(dir_ / alive)) << "a live process's temporary is kept";
  EXPECT_TRUE(fs::exists(dir_ / other_host)) << "another host's processes are not ours to judge";
  EXPECT_TRUE(fs::exists(dir_ / other_file)) << "only this target's temporaries";
}

TEST_F(AtomicFile, ReadingADirectorySaysSo) {
  try {
    ReadFileOrThrow(dir_);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "is a directory, not a file");
  }
  try {
    ReadFileOrThrow(dir_ / "absent");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "cannot open file");
  }
}

}  // namespace
}  // namespace hrlq
