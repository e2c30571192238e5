#include "core/checks.h"

#include "core/limits.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace hrlq {

bool FiniteInRange(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

std::string CompactNumber(double x) { return fmt::format("{:.6g}", x); }

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = std::llround(s);
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
}

bool IsFolderName(std::string_view s, std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (s.empty()) return fail("must not be empty");
  if (s == "." || s == "..") return fail(fmt::format("'{}' is not a folder name", s));
  if (s.size() > 100) return fail(fmt::format("is {} characters long; at most 100", s.size()));
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return fail(
          fmt::format("'{}' must be one folder name: letters, digits, '_', '-', '.' (no '/')",
                      FirstControlCharacter(s) >= 0 ? std::string("(contains control characters)") : std::string(s)));
  return true;
}

bool IsOutputPath(std::string_view s, std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (s.empty()) return fail("must not be empty");
  if (FirstControlCharacter(s) >= 0) return fail("contains control characters");
  if (s.size() > static_cast<size_t>(kMaxOutputPathBytes))
    return fail(fmt::format("is {} bytes long; at most {}", s.size(), kMaxOutputPathBytes));
  size_t begin = 0;
  while (begin <= s.size()) {
    const size_t end = std::min(s.find('/', begin), s.size());
    if (end - begin > static_cast<size_t>(kMaxOutputNameBytes))
      return fail(fmt::format("its name '{}...' is {} bytes long; at most {} per name", s.substr(begin, 24),
                              end - begin, kMaxOutputNameBytes));
    begin = end + 1;
  }
  return true;
}

int FirstControlCharacter(std::string_view s) {
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace hrlq
