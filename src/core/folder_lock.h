#pragma once
// One writer per folder: an advisory lock (flock(2)) on .<folder>.hrl.lock
// beside the folder (outside it: a folder swapped in whole, StagedFolder,
// and a folder not yet created are locked alike), held by the process that writes a run folder (hrl train), a results
// folder (hrl batch) or an output folder (hrl render) for as long as it writes.
//
// A second process that wants the folder gets an InputError naming it:
// "folder in use by process P on host H". The kernel releases the lock when
// its holder ends, however it ends (SIGKILL, a crash): a lock file left
// behind holds a stale name and is taken over by the next writer. The holder
// removes the file when it is done (a taker then checks that the file it
// locked is still the one at the path, so two processes never both hold it).
//
// On a network filesystem: Linux's NFS client (v3 with lockd, v4) turns
// flock into a POSIX lock on the server, so the lock holds across hosts when
// the server supports locking. Where the filesystem refuses locks (ENOLCK,
// EOPNOTSUPP: some FUSE, CIFS or lockd-less NFS mounts) the folder is used
// unlocked, with one warning.
#include <filesystem>

namespace hrlq {

class FolderLock {
 public:
  // Locks `dir` for this process (creating its parent folder if missing, not
  // `dir` itself), or throws InputError naming `dir`.
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // The lock file of a folder: <parent>/.<name>.hrl.lock.
  static std::filesystem::path LockFileOf(const std::filesystem::path& dir);

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace hrlq
