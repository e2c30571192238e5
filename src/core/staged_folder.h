#pragma once
// A multi-file result (a render's frames, a replay's tables and figures, a
// sweep's folders) is written into a staging folder beside its output folder
// and swapped in whole when complete: a run stopped or refused half-way
// leaves the old result as it was, never old and new files mixed.
//
//   StagedFolder out(user_out);          // <parent>/.<name>.staging.<host>.<pid>/
//   WriteEverything(out.dir());
//   out.Commit();                        // out.dir()'s content is now user_out
//
// Commit exchanges the two folders in one rename (renameat2 RENAME_EXCHANGE)
// and removes the old one; a first result is a plain rename. Destroyed
// without Commit (an error, an exception), the staging folder is removed;
// one left by a killed process (SIGKILL, SIGTERM) is removed by the next
// StagedFolder of the same output on the same host once its process is gone.
// The output folder's lock (core/folder_lock.h) is taken by the caller.
#include <filesystem>

namespace hrlq {

class StagedFolder {
 public:
  // Refuses (InputError naming `out`) an `out` that is something other than
  // a folder; creates its parent folders and the staging folder.
  explicit StagedFolder(std::filesystem::path out);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& dir() const { return staging_; }  // write here
  const std::filesystem::path& out() const { return out_; }
  // Swaps the staging folder in as `out`; InputError on failure (then `out`
  // is as it was).
  void Commit();

 private:
  std::filesystem::path out_, staging_;
  bool committed_ = false;
};

}  // namespace hrlq
