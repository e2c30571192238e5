#include "core/folder_lock.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"

namespace hrlq {

namespace {
std::string HostName() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0 || !host[0]) return "unknown";
  return host;
}

// "P on host H" from a lock file's text "P H\n"; "another process" if unreadable.
std::string Holder(int fd) {
  char buf[512] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const size_t space = s.find(' ');
  if (s.empty() || space == std::string::npos || FirstControlCharacter(s) >= 0 || s.find('\n') != std::string::npos)
    return "another process";
  return "process " + s.substr(0, space) + " on host " + s.substr(space + 1);
}
}  // namespace

std::filesystem::path FolderLock::LockFileOf(const std::filesystem::path& dir) {
  std::filesystem::path p = std::filesystem::absolute(dir).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "dir/" -> "dir"
  if (p == p.root_path()) return p / ".hrl.lock";
  return p.parent_path() / ("." + p.filename().string() + ".hrl.lock");
}

FolderLock::FolderLock(const std::filesystem::path& dir) : file_(LockFileOf(dir)) {
  if (dir.empty()) throw InputError("''", 0, "", "the output folder name is empty");
  try {
    CreateOutputFolder(file_.parent_path());
  } catch (const InputError&) {
    CreateOutputFolder(dir);  // names `dir` and what is in its way, like any output folder
    throw;
  }
  const std::string name = file_.string();
  for (;;) {
    const int fd = ::open(name.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0)
      throw InputError(dir.string(), 0, "", std::string("cannot create its lock file: ") + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        const std::string holder = Holder(fd);
        ::close(fd);
        throw InputError(dir.string(), 0, "",
                         "folder in use by " + holder + " (one writer per folder: wait for it to end, or stop it)");
      }
      if (err == ENOLCK || err == EOPNOTSUPP) {
        spdlog::warn("{}: the filesystem does not support locks ({}); the folder is used without one", dir.string(),
                     std::strerror(err));
        ::close(fd);
        return;
      }
      ::close(fd);
      throw InputError(dir.string(), 0, "", std::string("cannot lock: ") + std::strerror(err));
    }
    // The previous holder may have removed the file between our open and our
    // lock: then we hold a lock on a file no one else sees; try again.
    struct stat held {
    }, now{};
    if (::fstat(fd, &held) == 0 && ::stat(name.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  const std::string text = std::to_string(::getpid()) + " " + HostName() + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    spdlog::debug("{}: cannot write the lock holder's name", name);
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(file_.c_str());  // while still held: a taker re-checks the path
  ::close(fd_);
}

}  // namespace hrlq
