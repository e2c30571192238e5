#pragma once
// Atomic file output: write to a temporary file next to the target, then rename.
// A crash or an error never leaves a partial file in place of a good one.
//
// Only a regular file (or nothing) is ever replaced: a directory, device,
// FIFO, socket or symbolic link at the target is refused with an InputError
// naming the path the user gave. Every failure to write an output (no such
// folder, no permission, disk full) is an InputError naming that path and the
// reason, never the temporary's name. Temporaries are named
// <name>.tmp.<host>.<pid>.<n>; SIGINT and SIGTERM remove the ones open at the
// time, and a write removes those of its target left by dead processes of the
// same host (SIGKILL, power loss).
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace hrlq {

// Throws InputError(path, 0, "", why) if `path` cannot be an output file:
// empty, or something other than a regular file is there. Nothing is written.
void CheckOutputPath(const std::filesystem::path& path);

// "<name>.tmp.<host>.": how this host's temporaries for `path` begin.
std::string TemporaryNamePrefix(const std::filesystem::path& path);

// Creates the output folder `dir` (and its parents) if needed; an
// InputError naming `dir` and the reason if it cannot be (a file is in the
// way, no permission, an empty name).
void CreateOutputFolder(const std::filesystem::path& dir);

// Writes `contents` to `path` atomically; creates parent directories.
// Throws InputError on failure (the old file, if any, is untouched).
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
  // Flushes, closes, renames over the target. Throws InputError on failure.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  int slot_ = -1;  // in the signal handler's registry of open temporaries
  bool committed_ = false;
};

// Removes every temporary of an AtomicOutputFile open now (what SIGINT and
// SIGTERM do): for a process about to end without unwinding (a failed check,
// std::terminate). Async-signal-safe.
void RemoveOpenTemporaries();

// Reads a whole file; throws InputError(path, 0, "", why) if it is absent,
// a directory or unreadable.
std::string ReadFileOrThrow(const std::filesystem::path& path);

}  // namespace hrlq
