#include "core/staged_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {
// ".<name>.staging.<host>." : how this host's staging folders of `out` begin.
std::string StagingPrefix(const fs::path& out) {
  // The host tag of the atomic files' temporaries: "<name>.tmp.<host>.".
  const std::string tmp = TemporaryNamePrefix(out);
  const std::string host = tmp.substr(out.filename().string().size() + 5);  // "<host>."
  return "." + out.filename().string() + ".staging." + host;
}

// Removes the staging folders of `out` left by dead processes of this host.
void RemoveStale(const fs::path& out, const std::string& prefix) {
  std::error_code ec;
  for (fs::directory_iterator it(out.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.compare(0, prefix.size(), prefix) != 0) continue;
    long pid = 0;
    const char* b = f.data() + prefix.size();
    const auto [p, e] = std::from_chars(b, f.data() + f.size(), pid);
    if (e != std::errc() || p != f.data() + f.size() || pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}
}  // namespace

StagedFolder::StagedFolder(fs::path out) : out_(std::move(out)) {
  if (out_.empty()) throw InputError("''", 0, "", "the output folder name is empty");
  if (!out_.has_filename()) out_ = out_.parent_path();  // "dir/" -> "dir"
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out_, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(out_.string(), 0, "", "is not a folder (a multi-file output replaces only a folder)");
  const fs::path parent = out_.has_parent_path() ? out_.parent_path() : fs::path(".");
  out_ = parent / out_.filename();
  CreateOutputFolder(parent);
  const std::string prefix = StagingPrefix(out_);
  RemoveStale(out_, prefix);
  staging_ = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  CreateOutputFolder(staging_);
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::Commit() {
  std::error_code ec;
  if (fs::is_directory(out_, ec)) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0)
      throw InputError(out_.string(), 0, "", std::string("cannot replace the folder: ") + std::strerror(errno));
    committed_ = true;
    fs::remove_all(staging_, ec);  // now the old result
  } else {
    fs::rename(staging_, out_, ec);
    if (ec) throw InputError(out_.string(), 0, "", "cannot create the folder: " + ec.message());
    committed_ = true;
  }
}

}  // namespace hrlq
