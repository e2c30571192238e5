#pragma once
// Errors in user input (files, configs, flags) versus programmer errors.
//
// An InputError is what a user sees: one line naming the source (file or flag),
// where in it (line, field) and what is wrong. The CLI prints it and exits with
// status kExitInputError. Programmer errors use HRLQ_CHECK, which aborts (in
// the library, its tests and the fuzz targets) or, in the `hrl` program
// (ExitOnCheckFailure), prints one line and exits with kExitInternalError:
// no input may make the program abort.
#include <stdexcept>
#include <string>

namespace hrlq {

inline constexpr int kExitInputError = 2;
// A genuine internal error (a failed HRLQ_CHECK, an unexpected exception).
inline constexpr int kExitInternalError = 1;

class InputError : public std::runtime_error {
 public:
  // source: file path or flag name; line: 1-based, 0 if not applicable;
  // field: the key or column at fault, empty if none.
  InputError(std::string source, int line, std::string field, std::string problem);

  const std::string& source() const { return source_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string source_;
  int line_;
  std::string field_;
  std::string problem_;
};

// What an IsValid(std::string*) reports, "field: problem", read back into
// its two parts: the one place that splits a validation message. A message
// without ": " names no field.
struct FieldProblem {
  std::string field;
  std::string problem;
};
FieldProblem SplitFieldProblem(const std::string& message);
// The InputError of such a message: InputError(source, line, field_prefix +
// field, problem) (a message naming no field: the prefix without its
// trailing '.').
InputError FieldError(std::string source, int line, const std::string& message, const std::string& field_prefix = "");

[[noreturn]] void CheckFailed(const char* expr, const char* file, int line, const std::string& msg);

// From now on a failed HRLQ_CHECK prints "<program>: internal error: ..." (one
// line, naming the source file and line of the check), runs `cleanup` (which
// must be async-signal-safe, e.g. RemoveOpenTemporaries) and exits with
// kExitInternalError instead of aborting. For main() only.
void ExitOnCheckFailure(const char* program, void (*cleanup)());

}  // namespace hrlq

// Programmer-error check, active in every build type.
#define HRLQ_CHECK(cond, msg)                                           \
  do {                                                                  \
    if (!(cond)) ::hrlq::CheckFailed(#cond, __FILE__, __LINE__, (msg)); \
  } while (0)
