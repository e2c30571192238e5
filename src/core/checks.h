#pragma once
// The checks every reader and flag shares, so that a flag, a YAML field and
// a JSON field reject the same things with the same words: finite ranges
// (NaN and infinities fail every range), folder names, compact numbers and
// durations in messages.
#include <string>
#include <string_view>

namespace hrlq {

// x is finite and lo <= x <= hi (NaN and infinities are never in range).
bool FiniteInRange(double x, double lo, double hi);

// Shortest text for a number in a message: "0.1", "1.8e+308", "nan".
std::string CompactNumber(double x);

// A duration for progress lines, rounded to the second: "12s", "7m30s",
// "2h05m"; "?" for a negative or unknown one.
std::string FormatDuration(double seconds);

// A name that becomes one folder (run, experiment, stage): letters, digits,
// '_', '-', '.', at most 100 characters, not "." or "..". On failure, *why
// says what is wrong (for "<field>: <why>").
bool IsFolderName(std::string_view s, std::string* why = nullptr);

// Whether `s` can name an output (file or folder) before anything is
// computed: not empty, no control characters, each '/'-separated component
// at most kMaxOutputNameBytes bytes and the whole at most
// kMaxOutputPathBytes (core/limits.h). On failure, *why says what is wrong.
bool IsOutputPath(std::string_view s, std::string* why = nullptr);

// The first control character (other than tab and newline) in s, or -1: a
// NUL or escape in a name or text field cuts reports short or garbles them.
int FirstControlCharacter(std::string_view s);

}  // namespace hrlq
