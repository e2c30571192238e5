#pragma once
// Atomic file output: write to a temporary file next to the target, then rename.
// A crash or an error never leaves a partial file in place of a good one.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace hrlq {

// Writes `contents` to `path` atomically; creates parent directories.
// Throws std::runtime_error on I/O failure (the old file, if any, is untouched).
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

// A stream that becomes `path` only when Commit() succeeds. If destroyed
// without Commit() (an exception, an early return), the temporary is removed.
class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::filesystem::path path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::filesystem::path& path() const { return path_; }
  // Flushes, closes, renames over the target. Throws on failure.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Reads a whole file; throws InputError(path, 0, "", "cannot read ...") if absent.
std::string ReadFileOrThrow(const std::filesystem::path& path);

}  // namespace hrlq
