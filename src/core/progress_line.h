#pragma once
// A progress counter on stderr ("render: frame 30/300"): on a terminal one
// line rewritten in place with '\r'; otherwise (a log file, a pipe) a line
// per report, at most about every tenth of the work, so that a log reads
// line by line instead of as one long line.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>

namespace hrlq {

class ProgressLine {
 public:
  // `what`: the counter's prefix, e.g. "render: frame"; `total` > 0.
  ProgressLine(std::string what, long total)
      : what_(std::move(what)), total_(std::max(1L, total)), terminal_(::isatty(::fileno(stderr)) == 1) {}

  // `done` of total; `rewrite_every`: on a terminal, report every that many.
  void Report(long done, long rewrite_every = 1) {
    const bool last = done >= total_;
    if (terminal_) {
      if (done % std::max(1L, rewrite_every) != 0 && !last) return;
      fmt::print(stderr, "\r{} {}/{}", what_, done, total_);
      if (last) fmt::print(stderr, "\n");
    } else {
      const long tenth = std::max(1L, total_ / 10);
      if (done / tenth == reported_ / tenth && !last) return;
      if (last && reported_ == total_) return;
      fmt::print(stderr, "{} {}/{}\n", what_, done, total_);
    }
    reported_ = done;
    std::fflush(stderr);
  }

 private:
  std::string what_;
  long total_;
  bool terminal_;
  long reported_ = 0;
};

// Progress lines of a collective command (hrl train, hrl batch): printed by
// the root process only (under MPI one rank speaks), to `sink` when given
// (tests, a batch's runs) or to stdout, flushed so that a log follows the
// work; nothing when quiet.
class RootPrinter {
 public:
  RootPrinter(bool root, bool quiet, std::function<void(const std::string&)> sink = nullptr)
      : on_(root && !quiet), sink_(std::move(sink)) {}
  void operator()(const std::string& line) const {
    if (!on_) return;
    if (sink_)
      sink_(line);
    else
      fmt::print("{}\n", line);
    std::fflush(stdout);
  }

 private:
  bool on_;
  std::function<void(const std::string&)> sink_;
};

}  // namespace hrlq
