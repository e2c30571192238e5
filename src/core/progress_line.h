#pragma once
// A progress counter on stderr ("render: frame 30/300"): on a terminal one
// line rewritten in place with '\r'; otherwise (a log file, a pipe) a line
// per report, at most about every tenth of the work, so that a log reads
// line by line instead of as one long line.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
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

}  // namespace hrlq
