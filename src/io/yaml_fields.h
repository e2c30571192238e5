#pragma once
// The project's one strict field reader: YAML mappings into option structs.
// Every key must be known (an unknown one is named with the closest known
// spelling, "did you mean"), none repeated, every value of the right type
// (a quoted "0.02" is a string, not a number) and finite, and every error is
// one InputError naming the file, the line and the dotted field path.
// Writing goes through the same field list, so a resolved config can be saved
// next to a run's results and read back (Drake's one-visitor idea). The path
// reader (task/path_io) and the policy JSON reader (control/policy_io) use its
// number rules and messages too.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "core/error.h"

namespace hrlq {

// A visitor over a struct's fields. Read mode fills the fields from a YAML
// mapping; write mode emits them.
class YamlFields {
 public:
  // Reading from `node` (a mapping; may be null = all defaults).
  YamlFields(const YAML::Node& node, std::string source, std::string prefix);
  // Writing into `out`.
  explicit YamlFields(YAML::Node* out);

  void Field(const char* key, double* v);
  void Field(const char* key, int* v);
  void Field(const char* key, int64_t* v);
  void Field(const char* key, uint64_t* v);
  void Field(const char* key, bool* v);
  void Field(const char* key, std::string* v);
  void Field(const char* key, std::vector<double>* v);
  void Field(const char* key, std::vector<int>* v);
  void Field(const char* key, std::vector<std::string>* v);
  // An enumeration stored as a string.
  template <class E>
  void Enum(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names);
  // Raw access for fields with their own reader/writer: Raw() marks the key
  // as known and returns its node (null if absent); Put() writes a node.
  YAML::Node Raw(const char* key);
  void Put(const char* key, const YAML::Node& node);
  // A nested mapping handled by `visit`.
  void Section(const char* key, const std::function<void(YamlFields&)>& visit);

  // Reading: declares the mapping's keys before any value is read, so that
  // an unknown key (a typo of a required one) is reported before the
  // required one is missed: throws for an unknown key and then for the first
  // absent `required` key ("missing required field", at the mapping's line).
  void Keys(const std::vector<std::string>& required, const std::vector<std::string>& optional);
  // Whether the mapping has `key` (reading; false when writing). A key asked
  // about is known to the unknown-field message even when absent, so that a
  // field read only when present (e.g. `if (f.Has("x")) f.Field("x", ...)`)
  // is still suggested for a misspelling of it.
  bool Has(const char* key) const;

  // Reading: throws InputError for keys not visited. Call after all Field()s.
  void Finish();

  bool reading() const { return out_ == nullptr; }
  const std::string& source() const { return source_; }
  // Error helpers for validation done by the caller.
  [[noreturn]] void Fail(const char* key, const std::string& problem) const;
  int LineOf(const char* key) const;  // 1-based; the mapping's line if absent

 private:
  YAML::Node Get(const char* key);
  template <class T>
  void PlainField(const char* key, T* v, const char* expected);
  template <class T, class Decode>
  void ListField(const char* key, std::vector<T>* v, const char* list_of, Decode decode);
  std::string Path(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  YAML::Node node_;
  YAML::Node* out_ = nullptr;
  std::string source_;
  std::string prefix_;
  std::vector<std::string> seen_;
  mutable std::vector<std::string> asked_;  // keys Has() was asked about
};

// A struct written as a mapping through its visitor (the same function that
// reads it): WriteYamlFields(options, VisitSimOptions).
template <class T, class Visit>
YAML::Node WriteYamlFields(const T& value, Visit visit) {
  YAML::Node out(YAML::NodeType::Map);
  YamlFields f(&out);
  T copy = value;  // visitors take a pointer: they read into it as well
  visit(f, &copy);
  return out;
}

// The reader's rules, for readers that walk their own nodes (lists of points,
// JSON objects):
// A number from a YAML scalar: plain or tagged !!float / !!int, finite, in
// range; "expected a number, got the string \"0.5\"" for a quoted one.
double YamlNumber(const YAML::Node& v, const std::string& source, int line, const std::string& field);
// "the string \"x\"", "'x'", "a list", "a mapping", "no value".
std::string DescribeYaml(const YAML::Node& n);
// "unknown field (did you mean 'width_m'?); known fields: a, b" (the
// suggestion only for a close spelling).
std::string UnknownFieldMessage(const std::string& key, const std::vector<std::string>& known);
// Throws InputError for the first key repeated in a mapping anywhere in `n`
// ("repeated field (first on line 3)"): yaml-cpp keeps both and lookups see
// the first. LoadYamlString runs it on every file.
void CheckNoRepeatedKeys(const YAML::Node& n, const std::string& source, const std::string& path = "");

// What no YAML file of the project may hold, checked on the parser's events
// before any tree is built: aliases (*name; their expansion is exponential,
// "billion laughs"), more than one document (the rest would be silently
// ignored), control characters in a scalar (a NUL in a quoted name) and
// nesting deeper than kMaxYamlDepth (yaml-cpp builds its tree recursively).
// Every YAML entry point calls it. Throws InputError naming the file and line.
inline constexpr int kMaxYamlDepth = 32;
void CheckYamlText(const std::string& text, const std::string& source);

// One line for a YAML parse error: "file:line: YAML syntax error: ...".
// Both call CheckYamlText first and CheckNoRepeatedKeys after.
YAML::Node LoadYamlFile(const std::string& path);
YAML::Node LoadYamlString(const std::string& text, const std::string& source);

template <class E>
void YamlFields::Enum(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names) {
  if (!reading()) {
    for (const auto& [n, e] : names)
      if (e == *v) (*out_)[key] = n;
    return;
  }
  YAML::Node n = Get(key);
  if (!n) return;
  std::string s;
  Field(key, &s);
  std::string all;
  for (const auto& [name, e] : names) {
    if (name == s) {
      *v = e;
      return;
    }
    all += (all.empty() ? "" : ", ") + name;
  }
  Fail(key, "unknown value '" + s + "' (expected one of: " + all + ")");
}

}  // namespace hrlq
