#pragma once
// Path files (YAML; the format is documented in paths/README.md). Reading is
// strict: an unknown, missing, repeated or mistyped field, a number that is
// not finite, and every geometric problem Path::TryCreate finds are errors.
// Each error is one InputError "file:line: field: problem".
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "task/path.h"

namespace hrlq {

// Reads and validates a path file. The path's name defaults to the file's
// stem when the file has no `name`.
std::shared_ptr<const Path> LoadPathFile(const std::filesystem::path& file);

// The same from text; `source` names it in errors (and gives the default name).
std::shared_ptr<const Path> ParsePathYaml(std::string_view text, const std::string& source);

}  // namespace hrlq
