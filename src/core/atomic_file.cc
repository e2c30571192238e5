#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {
fs::path TempPathFor(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  std::string name = path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                     std::to_string(counter.fetch_add(1));
  return path.parent_path() / name;
}
void EnsureParent(const fs::path& path) {
  if (path.has_parent_path() && !path.parent_path().empty()) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec)
      throw std::runtime_error("cannot create directory " + path.parent_path().string() + ": " +
                               ec.message());
  }
}
}  // namespace

AtomicOutputFile::AtomicOutputFile(fs::path path) : path_(std::move(path)) {
  EnsureParent(path_);
  tmp_ = TempPathFor(path_);
  out_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_)
    throw std::runtime_error("cannot write " + tmp_.string() + ": " + std::strerror(errno));
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicOutputFile::Commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) throw std::runtime_error("write failed for " + path_.string());
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename onto " + path_.string() + ": " + ec.message());
  committed_ = true;
}

void WriteFileAtomic(const fs::path& path, std::string_view contents) {
  AtomicOutputFile f(path);
  f.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  f.Commit();
}

std::string ReadFileOrThrow(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace hrlq
