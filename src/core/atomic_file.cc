#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <sstream>

#include "core/error.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {

// --- Temporaries removed on SIGINT / SIGTERM ---
// A fixed table the handler can walk without locks or allocation: a slot is
// free (0), being filled (1) or holds the path of an open temporary (2).
constexpr int kSlots = 64;
constexpr size_t kSlotPath = 4096;
struct TempSlot {
  std::atomic<int> state{0};
  char path[kSlotPath];
};
std::array<TempSlot, kSlots> g_slots;
struct sigaction g_previous[2];
constexpr int kSignals[2] = {SIGINT, SIGTERM};

void UnlinkOpenTemporaries() {
  for (auto& s : g_slots)
    if (s.state.load() == 2) ::unlink(s.path);
}

extern "C" void RemoveTemporariesAndReraise(int sig) {
  UnlinkOpenTemporaries();
  // Hand the signal on as if we had never been here: the previous handler
  // (or the default action, which ends the process).
  for (int i = 0; i < 2; ++i)
    if (kSignals[i] == sig) ::sigaction(sig, &g_previous[i], nullptr);
  ::raise(sig);
}

void InstallHandlersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int i = 0; i < 2; ++i) {
      struct sigaction old {};
      ::sigaction(kSignals[i], nullptr, &old);
      // An ignored signal stays ignored (nohup, a shell's background job):
      // the process goes on and still needs its temporaries.
      if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) continue;
      g_previous[i] = old;
      struct sigaction sa {};
      sa.sa_handler = RemoveTemporariesAndReraise;
      sigemptyset(&sa.sa_mask);
      ::sigaction(kSignals[i], &sa, nullptr);
    }
  });
}

int RegisterTemporary(const fs::path& tmp) {
  InstallHandlersOnce();
  const std::string s = tmp.string();
  if (s.size() + 1 > kSlotPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;  // table full: this one is only cleaned by a later write
}

void UnregisterTemporary(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

// --- Naming and stale temporaries ---
const std::string& HostTag() {
  static const std::string tag = [] {
    char host[256] = {0};
    if (::gethostname(host, sizeof host - 1) != 0) return std::string("host");
    std::string h;
    for (const char* c = host; *c && *c != '.'; ++c)
      h += std::isalnum(static_cast<unsigned char>(*c)) || *c == '-' ? *c : '_';
    return h.empty() ? std::string("host") : h;
  }();
  return tag;
}

fs::path TempPathFor(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name =
      TemporaryNamePrefix(path) + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  return path.parent_path() / name;
}

bool AllDigits(std::string_view s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos; }

// Removes <name>.tmp.<this host>.<pid>.<n> of processes that no longer exist
// (left by SIGKILL or a crash). Best effort: errors are ignored.
void RemoveStaleTemporaries(const fs::path& path) {
  const std::string prefix = TemporaryNamePrefix(path);
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string_view rest = std::string_view(f).substr(prefix.size());
    const size_t dot = rest.find('.');
    if (dot == std::string_view::npos || !AllDigits(rest.substr(0, dot)) || !AllDigits(rest.substr(dot + 1))) continue;
    long pid = 0;
    std::from_chars(rest.data(), rest.data() + dot, pid);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

[[noreturn]] void OutputFail(const fs::path& path, const std::string& why) {
  throw InputError(path.string(), 0, "", why);
}

void EnsureParent(const fs::path& path) {
  if (!path.has_parent_path() || path.parent_path().empty()) return;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) OutputFail(path, "cannot create its folder " + path.parent_path().string() + ": " + ec.message());
}
}  // namespace

void RemoveOpenTemporaries() { UnlinkOpenTemporaries(); }

std::string TemporaryNamePrefix(const fs::path& path) { return path.filename().string() + ".tmp." + HostTag() + "."; }

void CreateOutputFolder(const fs::path& dir) {
  if (dir.empty()) throw InputError("''", 0, "", "the output folder name is empty");
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  if (fs::exists(dir, ec)) OutputFail(dir, "is not a folder");
  fs::create_directories(dir, ec);
  if (ec) {
    // Name the part of the path that is in the way, if it is not a folder.
    for (fs::path p = dir.parent_path(); !p.empty() && p != p.parent_path(); p = p.parent_path())
      if (fs::exists(p, ec) && !fs::is_directory(p, ec))
        OutputFail(dir, "cannot create it: " + p.string() + " is not a folder");
    fs::create_directories(dir, ec);
    if (ec) OutputFail(dir, "cannot create it: " + ec.message());
  }
}

void CheckOutputPath(const fs::path& path) {
  if (path.empty()) throw InputError("''", 0, "", "the output file name is empty");
  if (!path.has_filename()) OutputFail(path, "names a folder, not a file");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  // A missing or non-folder parent is reported when its folder is made.
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
    OutputFail(path, "cannot write: " + ec.message());
  const char* what = nullptr;
  switch (st.type()) {
    case fs::file_type::not_found:
    case fs::file_type::regular: return;
    case fs::file_type::directory: what = "is a directory"; break;
    case fs::file_type::symlink: what = "is a symbolic link (give the file it points to)"; break;
    case fs::file_type::block:
    case fs::file_type::character: what = "is a device"; break;
    case fs::file_type::fifo: what = "is a FIFO"; break;
    case fs::file_type::socket: what = "is a socket"; break;
    default: what = "is not a regular file"; break;
  }
  OutputFail(path, std::string(what) + "; an output replaces only a regular file");
}

AtomicOutputFile::AtomicOutputFile(fs::path path) : path_(std::move(path)) {
  CheckOutputPath(path_);
  EnsureParent(path_);
  RemoveStaleTemporaries(path_);
  tmp_ = TempPathFor(path_);
  slot_ = RegisterTemporary(tmp_);
  out_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    const int err = errno;
    UnregisterTemporary(slot_);
    slot_ = -1;
    const fs::path parent = path_.parent_path().empty() ? fs::path(".") : path_.parent_path();
    OutputFail(path_, "cannot create a file in " + parent.string() + ": " + std::strerror(err));
  }
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
  UnregisterTemporary(slot_);
}

void AtomicOutputFile::Close() {
  if (closed_) return;
  errno = 0;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  closed_ = true;
  if (!ok || out_.fail())
    OutputFail(path_, std::string("write failed: ") + (errno ? std::strerror(errno) : "I/O error"));
}

void AtomicOutputFile::Commit() {
  Close();
  CheckOutputPath(path_);  // what is there now, not at the start
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) OutputFail(path_, "cannot replace: " + ec.message());
  committed_ = true;
  UnregisterTemporary(slot_);
  slot_ = -1;
}

void WriteFileAtomic(const fs::path& path, std::string_view contents) { WriteFilesAtomic({{path, contents}}); }

void WriteFilesAtomic(const std::vector<std::pair<fs::path, std::string_view>>& files) {
  std::vector<std::unique_ptr<AtomicOutputFile>> staged;
  for (const auto& [path, contents] : files) {
    staged.push_back(std::make_unique<AtomicOutputFile>(path));
    AtomicOutputFile& f = *staged.back();
    f.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
    // A write of 1 KiB or more goes straight to the file: its errno (a full
    // disk) is known only now, not in Close().
    if (!f.stream()) OutputFail(path, std::string("write failed: ") + std::strerror(errno));
    f.Close();
    CheckOutputPath(path);
  }
  // Every temporary is complete: only renames are left.
  for (auto& f : staged) f->Commit();
}

const char* InputKindName(InputKind kind) {
  switch (kind) {
    case InputKind::kConfig: return "config file";
    case InputKind::kPolicy: return "policy or checkpoint file";
    case InputKind::kTable: return "CSV file";
    case InputKind::kRobotLog: return "robot log";
    case InputKind::kUrdf: return "robot description";
    case InputKind::kOwnOutput: return "output file";
  }
  return "file";
}

uint64_t InputSizeCap(InputKind kind) {
  constexpr uint64_t kMiB = uint64_t{1} << 20;
  switch (kind) {
    case InputKind::kConfig: return 4 * kMiB;
    case InputKind::kPolicy: return 16 * kMiB;
    case InputKind::kTable: return 256 * kMiB;
    case InputKind::kRobotLog: return 256 * kMiB;
    case InputKind::kUrdf: return 16 * kMiB;
    case InputKind::kOwnOutput: return 1024 * kMiB;
  }
  return 0;
}

std::string ReadFileOrThrow(const fs::path& path, InputKind kind) {
  const std::string name = path.string();
  // O_NONBLOCK: opening a FIFO without a writer returns at once (it is then
  // refused below) instead of waiting for one; no effect on a regular file.
  const int fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError(name, 0, "", "cannot open file");
    throw InputError(name, 0, "", std::string("cannot open file: ") + std::strerror(err));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  // HRLQ_TRACE_INPUTS set: every input opened, one line on stderr (which
  // files a command reads, and how often).
  static const bool trace = std::getenv("HRLQ_TRACE_INPUTS") != nullptr;
  if (trace) std::fprintf(stderr, "hrlq: read %s (%s)\n", name.c_str(), std::string(InputKindName(kind)).c_str());
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(name, 0, "", std::string("cannot read file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(name, 0, "", "is a directory, not a file");
  if (!S_ISREG(st.st_mode)) {
    const char* what = S_ISFIFO(st.st_mode)                         ? "a FIFO"
                       : S_ISSOCK(st.st_mode)                       ? "a socket"
                       : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                                                                    : "not a regular file";
    throw InputError(name, 0, "", std::string("is ") + what + "; an input must be a regular file");
  }
  const uint64_t cap = InputSizeCap(kind);
  auto too_large = [&](uint64_t bytes, bool at_least) {
    return InputError(name, 0, "",
                      std::string(at_least ? "more than " : "") + std::to_string(bytes) + " bytes; a " +
                          InputKindName(kind) + " may have at most " + std::to_string(cap) + " bytes");
  };
  if (static_cast<uint64_t>(st.st_size) > cap) throw too_large(static_cast<uint64_t>(st.st_size), false);
  // Read at most cap + 1 bytes, whatever the size said (a file may grow).
  std::string out;
  out.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(name, 0, "", std::string("cannot read file: ") + std::strerror(errno));
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
    if (out.size() > cap) throw too_large(cap, true);
  }
  return out;
}

std::string ReadFileOrThrow(const fs::path& path) { return ReadFileOrThrow(path, InputKind::kOwnOutput); }

}  // namespace hrlq
