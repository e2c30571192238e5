#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace hrlq {
namespace {
std::string FormatInputError(const std::string& source, int line, const std::string& field,
                             const std::string& problem) {
  std::string s = source;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!field.empty()) s += field + ": ";
  s += problem;
  // Keep it one line whatever the caller passed.
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}
}  // namespace

InputError::InputError(std::string source, int line, std::string field, std::string problem)
    : std::runtime_error(FormatInputError(source, line, field, problem)),
      source_(std::move(source)),
      line_(line),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

FieldProblem SplitFieldProblem(const std::string& message) {
  const auto colon = message.find(": ");
  if (colon == std::string::npos) return {"", message};
  return {message.substr(0, colon), message.substr(colon + 2)};
}

InputError FieldError(std::string source, int line, const std::string& message, const std::string& field_prefix) {
  FieldProblem p = SplitFieldProblem(message);
  std::string field = field_prefix + p.field;
  if (p.field.empty() && !field.empty() && field.back() == '.') field.pop_back();
  return InputError(std::move(source), line, std::move(field), std::move(p.problem));
}

namespace {
const char* g_exit_program = nullptr;  // set by ExitOnCheckFailure
void (*g_exit_cleanup)() = nullptr;
}  // namespace

void ExitOnCheckFailure(const char* program, void (*cleanup)()) {
  g_exit_program = program;
  g_exit_cleanup = cleanup;
}

void CheckFailed(const char* expr, const char* file, int line, const std::string& msg) {
  std::string text = msg;
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  if (g_exit_program) {
    std::fprintf(stderr, "%s: internal error: check failed at %s:%d: %s: %s (please report it)\n", g_exit_program, file,
                 line, expr, text.c_str());
    std::fflush(stderr);
    if (g_exit_cleanup) g_exit_cleanup();
    std::_Exit(kExitInternalError);
  }
  std::fprintf(stderr, "hrlq: internal check failed at %s:%d: %s: %s\n", file, line, expr, text.c_str());
  std::abort();
}

}  // namespace hrlq
