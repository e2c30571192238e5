#pragma once
// Checks of flag values shared by every subcommand, built on the library's
// FiniteInRange so that a flag and a file field reject the same values.
// CLI11's own Range and PositiveNumber let NaN through (every comparison
// with NaN is false) and print bounds with all their digits.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"

namespace hrlq::cli {

// The name of the validators below: every option of type FLOAT carries one
// (CheckFloatFlags, run on the whole command tree at start-up).
inline constexpr const char* kFiniteCheck = "finite-range";

// A finite number in [lo, hi]; "nan", "inf" and out-of-range values fail.
inline CLI::Validator FiniteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double x = 0;
        const char* b = s.data();
        const char* e = s.data() + s.size();
        if (b != e && *b == '+') ++b;
        const auto [ptr, ec] = std::from_chars(b, e, x);
        if (ec != std::errc() || ptr != e || b == e) return "'" + s + "' is not a number";
        if (!FiniteInRange(x, lo, hi))
          return "'" + s + "' is not in [" + CompactNumber(lo) + ", " + CompactNumber(hi) + "]";
        return "";
      },
      "NUMBER in [" + CompactNumber(lo) + ", " + CompactNumber(hi) + "]", kFiniteCheck);
}

// A positive finite number no larger than hi ((0, hi]).
inline CLI::Validator PositiveAtMost(double hi) {
  return CLI::Validator(
      [hi](std::string& s) -> std::string {
        std::string copy = s;
        const std::string range = FiniteRange(0, hi)(copy);
        if (!range.empty()) return "'" + s + "' is not in (0, " + CompactNumber(hi) + "]";
        double x = 0;
        std::from_chars(s.data() + (s[0] == '+'), s.data() + s.size(), x);
        if (!(x > 0)) return "'" + s + "' is not in (0, " + CompactNumber(hi) + "]";
        return "";
      },
      "NUMBER in (0, " + CompactNumber(hi) + "]", kFiniteCheck);
}

// A seed: an integer in [0, 2^64). CLI11 would wrap "-1" and saturate
// overflows to 2^64 - 1.
inline CLI::Validator SeedValue() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        uint64_t v = 0;
        const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || ptr != s.data() + s.size())
          return "'" + s + "' is not an integer in [0, 2^64)";
        return "";
      },
      "UINT64");
}

// Every option taking a float, in `app` and its subcommands, has a
// FiniteRange or PositiveAtMost check: CLI11's own parsing takes "nan",
// "inf" and 1e309. Returns "hrl render --fps" for the first that has none,
// "" if all have one. RegisterAll fails the program on one.
inline std::string FloatFlagWithoutCheck(const CLI::App& app, const std::string& path = "hrl") {
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_type_name().rfind("FLOAT", 0) != 0) continue;
    bool checked = false;
    try {
      const_cast<CLI::Option*>(o)->get_validator(kFiniteCheck);
      checked = true;
    } catch (const CLI::OptionNotFound&) {
    }
    if (!checked) return path + " " + o->get_name();
  }
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (const std::string s = FloatFlagWithoutCheck(*sub, path + " " + sub->get_name()); !s.empty()) return s;
  return "";
}

// The names of the options that name an output (file or folder); every
// option of these names, in every command, gets OutputPathCheck from
// AttachOutputPathChecks (RegisterAll), so a new output flag of one of these
// names cannot skip it.
inline const std::vector<std::string>& OutputFlagNames() {
  static const std::vector<std::string> names = {"--out",   "--trajectory", "--csv",    "--results",
                                                 "--video", "--log-proto",  "--sim-out"};
  return names;
}

// An output path that the file system can hold with the project's staging,
// lock and temporary names beside it (IsOutputPath, core/checks.h): checked
// when the flag is read, before anything is computed.
inline CLI::Validator OutputPathCheck() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        // Empty is the command's to judge (render --video "": no video).
        std::string why;
        return s.empty() || IsOutputPath(s, &why) ? std::string() : why;
      },
      "", "output-path");
}

// The output flags that always name a file (not a folder, and not a name
// inside another flag's folder, as render's --video): each also gets
// OutputFileCheck. A command's --out that names a file adds the check itself.
inline const std::vector<std::string>& OutputFileFlagNames() {
  static const std::vector<std::string> names = {"--trajectory", "--csv", "--log-proto", "--sim-out"};
  return names;
}

// An output file: nothing but a regular file may be where it goes (a folder,
// a device, a symbolic link are refused, CheckOutputPath in
// core/atomic_file.h), checked when the flag is read, before the work.
inline CLI::Validator OutputFileCheck() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty()) return std::string();
        try {
          CheckOutputPath(s);
        } catch (const InputError& e) {
          return e.what();
        }
        return std::string();
      },
      "", "output-file");
}

// Adds OutputPathCheck to every option named in OutputFlagNames, and
// OutputFileCheck to those in OutputFileFlagNames, in `app` and its
// subcommands.
inline void AttachOutputPathChecks(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    const auto& names = OutputFlagNames();
    const auto& files = OutputFileFlagNames();
    for (const std::string& n : o->get_lnames()) {
      if (std::find(names.begin(), names.end(), "--" + n) != names.end()) o->check(OutputPathCheck());
      if (std::find(files.begin(), files.end(), "--" + n) != files.end()) o->check(OutputFileCheck());
    }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) AttachOutputPathChecks(*sub);
}

}  // namespace hrlq::cli
