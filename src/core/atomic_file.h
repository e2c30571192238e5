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
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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

// Writes several files as one output: every temporary is written and
// closed before the first is renamed over its target, so a failure to write
// any of them (a full disk, a folder in the way) replaces none.
void WriteFilesAtomic(const std::vector<std::pair<std::filesystem::path, std::string_view>>& files);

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
  // Flushes and closes the temporary; throws InputError if the write
  // failed (nothing is replaced). Commit() does it if not done.
  void Close();
  // Flushes, closes, renames over the target. Throws InputError on failure.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  int slot_ = -1;  // in the signal handler's registry of open temporaries
  bool committed_ = false;
  bool closed_ = false;
};

// Removes every temporary of an AtomicOutputFile open now (what SIGINT and
// SIGTERM do): for a process about to end without unwinding (a failed check,
// std::terminate). Async-signal-safe.
void RemoveOpenTemporaries();

// What an input file is, for the cap on its size. Every reader of a user's
// file reads it through ReadFileOrThrow with its kind, so that no input (a
// device, a FIFO, a huge file) is read without a bound:
//
//   kind        files                                                cap
//   kConfig     YAML: paths, experiments, training and sim configs,   4 MiB
//               marker layouts, replay files
//   kPolicy     JSON: policies, ARS checkpoints, manifests            16 MiB
//   kTable      CSV: trajectories, progress, curves, motor commands,  256 MiB
//               motion captures
//   kRobotLog   protobuf robot logs                                   256 MiB
//   kUrdf       robot descriptions                                    16 MiB
//   kOwnOutput  a file this process has just written (a figure)       1 GiB
//
// Each cap is 10-100 times the largest file of its kind the project writes
// or ships (tests/README.md, "Bounded inputs").
enum class InputKind { kConfig, kPolicy, kTable, kRobotLog, kUrdf, kOwnOutput };
const char* InputKindName(InputKind kind);  // "config file", ...
uint64_t InputSizeCap(InputKind kind);      // bytes

// Reads a whole regular file of `kind`; throws InputError(path, 0, "", why)
// if it is absent, unreadable, not a regular file (a directory, device, FIFO
// or socket: refused without reading or blocking; a symbolic link is
// followed) or larger than the kind's cap.
std::string ReadFileOrThrow(const std::filesystem::path& path, InputKind kind);
// A file this process (or a test) has just written: kOwnOutput.
std::string ReadFileOrThrow(const std::filesystem::path& path);

}  // namespace hrlq
