#pragma once
// The project's strict JSON reader and writer: the JSON twin of YamlFields
// (io/yaml_fields.h), for the files the suite writes as JSON (policies,
// control/policy_io; ARS checkpoints, learn/ars_checkpoint). The same rules:
// every problem is one InputError naming the file and the dotted field path
// ("low_level.weights.values[3]"); a missing field, a value of the wrong type,
// a non-finite number, an integer out of range, a repeated key and (where the
// caller asks) an unknown key are errors, the last one with "did you mean".
//
// JsonReader walks a parsed document; JsonReadFields and JsonWriteFields are
// the visitors of an option struct's one field list (VisitPmtgOptions,
// VisitArsOptions), so a struct's fields are listed once for YAML and JSON
// alike. Templates over the JSON type: policies keep their fields in the
// order written (nlohmann::ordered_json), checkpoints sorted (nlohmann::json).
#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/checks.h"
#include "core/error.h"
#include "io/yaml_fields.h"

namespace hrlq {

inline std::string JoinField(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

template <class Json>
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw InputError(source_, 0, field, problem);
  }

  const Json& Field(const Json& object, const std::string& path, const char* key) const {
    const std::string full = JoinField(path, key);
    if (!object.is_object()) Fail(path, fmt::format("expected an object, found {}", object.type_name()));
    known_.insert({&object, key});
    const auto it = object.find(key);
    if (it == object.end()) Fail(full, "missing field");
    return *it;
  }

  // A key that may be present without being read (a reader of part of a file).
  void Allow(const Json& object, const std::string& key) const { allowed_.insert({&object, key}); }

  // After reading: every key of every object read must have been asked for;
  // an unknown key is a typo or a file of another program, as in the YAML
  // readers.
  void CheckNoUnknownKeys(const Json& object, const std::string& path) const {
    if (!object.is_object()) return;
    for (auto it = object.begin(); it != object.end(); ++it) {
      const bool read = known_.count({&object, it.key()}) > 0;
      if (!read && !allowed_.count({&object, it.key()})) {
        std::vector<std::string> known;
        for (const auto& [o, k] : known_)
          if (o == &object) known.push_back(k);
        Fail(JoinField(path, it.key()), UnknownFieldMessage(it.key(), known));
      }
      if (read && it->is_object()) CheckNoUnknownKeys(*it, JoinField(path, it.key()));
    }
  }

  const Json& Object(const Json& parent, const std::string& path, const char* key) const {
    const Json& v = Field(parent, path, key);
    if (!v.is_object()) Fail(JoinField(path, key), fmt::format("expected an object, found {}", v.type_name()));
    return v;
  }

  double Number(const Json& v, const std::string& field) const {
    if (v.is_null()) Fail(field, "expected a number, found null (NaN and missing values are not allowed)");
    if (!v.is_number()) Fail(field, fmt::format("expected a number, found {}", v.type_name()));
    const double d = v.template get<double>();
    if (!std::isfinite(d)) Fail(field, fmt::format("{} is not finite", d));
    return d;
  }
  double Number(const Json& parent, const std::string& path, const char* key) const {
    return Number(Field(parent, path, key), JoinField(path, key));
  }

  // A number that may be NaN or infinite, spelled "nan", "inf", "-inf" (JSON
  // has no such numbers): how a checkpoint keeps statistics exactly.
  double NumberOrNonFinite(const Json& v, const std::string& field) const {
    if (v.is_string()) {
      const auto& s = v.template get_ref<const std::string&>();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
    }
    if (!v.is_number()) Fail(field, fmt::format("expected a number, found {}", Describe(v)));
    return v.template get<double>();
  }

  int64_t Integer(const Json& v, const std::string& field, int64_t min = std::numeric_limits<int64_t>::min(),
                  int64_t max = std::numeric_limits<int64_t>::max()) const {
    if (!v.is_number_integer())
      Fail(field, fmt::format("expected an integer, found {}",
                              v.is_number() ? fmt::format("{}", v.template get<double>()) : v.type_name()));
    if (v.is_number_unsigned() && v.template get<uint64_t>() > uint64_t{INT64_MAX})
      Fail(field, fmt::format("integer out of range: {}", v.dump()));
    const int64_t i = v.template get<int64_t>();
    if (i < min || i > max) Fail(field, fmt::format("integer out of range: {}", v.dump()));
    return i;
  }
  int64_t Integer(const Json& parent, const std::string& path, const char* key) const {
    return Integer(Field(parent, path, key), JoinField(path, key));
  }

  uint64_t Unsigned(const Json& v, const std::string& field) const {
    if (!v.is_number_integer())
      Fail(field, fmt::format("expected an integer, found {}",
                              v.is_number() ? fmt::format("{}", v.template get<double>()) : v.type_name()));
    if (!v.is_number_unsigned()) Fail(field, "expected an integer >= 0");
    return v.template get<uint64_t>();
  }

  bool Bool(const Json& v, const std::string& field) const {
    if (!v.is_boolean()) Fail(field, fmt::format("expected true or false, found {}", Describe(v)));
    return v.template get<bool>();
  }

  std::string String(const Json& v, const std::string& field) const {
    if (!v.is_string()) Fail(field, fmt::format("expected a string, found {}", v.type_name()));
    return v.template get<std::string>();
  }
  std::string String(const Json& parent, const std::string& path, const char* key) const {
    return String(Field(parent, path, key), JoinField(path, key));
  }

  // An array of exactly `expected` finite numbers (any length with -1).
  // `what` overrides the count message (used for weights, "expected 16 x 20
  // = 320 values").
  Eigen::VectorXd Numbers(const Json& v, const std::string& field, int expected, const std::string& what = "") const {
    if (!v.is_array()) Fail(field, fmt::format("expected an array, found {}", v.type_name()));
    if (expected >= 0 && static_cast<int64_t>(v.size()) != expected)
      Fail(field,
           fmt::format("expected {} values, found {}", what.empty() ? fmt::format("{}", expected) : what, v.size()));
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i)
      out[static_cast<Eigen::Index>(i)] = Number(v[i], fmt::format("{}[{}]", field, i));
    return out;
  }
  // As Numbers, of any length, NaN and infinities allowed (NumberOrNonFinite).
  Eigen::VectorXd NumbersOrNonFinite(const Json& v, const std::string& field) const {
    if (!v.is_array()) Fail(field, fmt::format("expected an array, found {}", v.type_name()));
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i)
      out[static_cast<Eigen::Index>(i)] = NumberOrNonFinite(v[i], fmt::format("{}[{}]", field, i));
    return out;
  }

  void ExpectInt(int64_t found, int64_t expected, const std::string& field, const std::string& because) const {
    if (found != expected) Fail(field, fmt::format("expected {}{}, found {}", expected, because, found));
  }

  const std::string& source() const { return source_; }

 private:
  // A scalar as the file spells it (a string in quotes), anything else by its type.
  static std::string Describe(const Json& v) { return v.is_primitive() ? v.dump() : std::string(v.type_name()); }
  std::string source_;
  mutable std::set<std::pair<const Json*, std::string>> known_;    // read
  mutable std::set<std::pair<const Json*, std::string>> allowed_;  // may be there, unread
};

// Parses a JSON document, refusing what the YAML readers refuse too: a key
// repeated in an object (nlohmann would keep the last silently) and control
// characters in keys and strings (a NUL garbles messages). `what` names the
// expected content for an empty file ("a JSON policy"). Errors: one
// InputError with the line of a syntax error.
inline constexpr int kMaxJsonDepth = 32;  // objects and arrays inside one another

template <class Json>
Json ParseStrictJson(const std::string& text, const std::string& source, const std::string& what) {
  struct Check {
    const std::string& source;
    std::vector<std::pair<std::string, std::set<std::string>>> objects;  // path, keys so far
    std::string last_key;
    void Text(const std::string& s) const {
      const int at = FirstControlCharacter(s);
      if (at >= 0)
        throw InputError(source, 0, last_key,
                         fmt::format("control character (code {}) in '{}'", static_cast<int>(s[at]), s.substr(0, at)));
    }
    bool operator()(int depth, nlohmann::json::parse_event_t event, Json& parsed) {
      using E = nlohmann::json::parse_event_t;
      // Nesting is bounded before it costs anything: each level copies the
      // field path of the one above (quadratic in the depth), and the
      // project's files nest 5 levels at most.
      if ((event == E::object_start || event == E::array_start) && depth >= kMaxJsonDepth)
        throw InputError(source, 0, last_key, fmt::format("nested deeper than {} levels", kMaxJsonDepth));
      if (event == E::object_start) {
        objects.push_back({last_key, {}});
      } else if (event == E::object_end) {
        objects.pop_back();
      } else if (event == E::key) {
        auto& [where, keys] = objects.back();
        const std::string key = parsed.template get<std::string>();
        last_key = JoinField(where, key);
        if (!keys.insert(key).second) throw InputError(source, 0, last_key, "repeated field");
        Text(key);
      } else if (event == E::value && parsed.is_string()) {
        Text(parsed.template get_ref<const std::string&>());
      }
      return true;
    }
  };
  try {
    Check check{source, {}, {}};
    return Json::parse(text, std::ref(check));
  } catch (const typename Json::parse_error& e) {
    // Keep nlohmann's description, drop its "[json.exception...] parse error
    // at line L, column C: " prefix: the position is reported here.
    std::string message = e.what();
    const auto col = message.find("column ");
    if (col != std::string::npos) {
      const auto colon = message.find(": ", col);
      if (colon != std::string::npos) message = message.substr(colon + 2);
    }
    const size_t byte = std::min<size_t>(e.byte, text.size() + 1);
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + (byte > 0 ? byte - 1 : 0), '\n'));
    const std::string problem =
        text.empty() ? "empty file, expected " + what : fmt::format("invalid JSON at byte {}: {}", e.byte, message);
    throw InputError(source, line, "", problem);
  } catch (const typename Json::exception& e) {
    // E.g. out_of_range.406, "number overflow parsing '1e999'": the number
    // would be infinite.
    std::string message = e.what();
    const auto bracket = message.find("] ");
    if (bracket != std::string::npos) message = message.substr(bracket + 2);
    throw InputError(source, 0, "", "invalid JSON: " + message);
  }
}

// Reading visitor: every field must be present (a file the suite wrote).
template <class Json>
class JsonReadFields {
 public:
  JsonReadFields(const JsonReader<Json>& r, const Json& object, std::string path)
      : r_(r), object_(object), path_(std::move(path)) {}
  void Field(const char* key, double* v) { *v = r_.Number(object_, path_, key); }
  void Field(const char* key, int* v) {
    *v = static_cast<int>(r_.Integer(r_.Field(object_, path_, key), JoinField(path_, key),
                                     std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  }
  void Field(const char* key, int64_t* v) { *v = r_.Integer(object_, path_, key); }
  void Field(const char* key, uint64_t* v) { *v = r_.Unsigned(r_.Field(object_, path_, key), JoinField(path_, key)); }
  void Field(const char* key, bool* v) { *v = r_.Bool(r_.Field(object_, path_, key), JoinField(path_, key)); }
  void Field(const char* key, Eigen::Vector4d* v) {
    *v = r_.Numbers(r_.Field(object_, path_, key), JoinField(path_, key), 4);
  }
  // A field added to a format after its first files: absent = the default.
  void FieldWithDefault(const char* key, double* v, double default_value) {
    if (object_.contains(key))
      Field(key, v);
    else
      *v = default_value;
  }
  template <class E>
  void Enum(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names) {
    const Json& j = r_.Field(object_, path_, key);
    std::string all;
    for (const auto& [name, e] : names) {
      if (j.is_string() && j.template get_ref<const std::string&>() == name) {
        *v = e;
        return;
      }
      all += (all.empty() ? "" : ", ") + name;
    }
    r_.Fail(JoinField(path_, key), fmt::format("unknown value {} (expected one of: {})", j.dump(), all));
  }
  // An enum added to a format after its first files: absent = the default.
  template <class E>
  void EnumWithDefault(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names, E default_value) {
    if (object_.contains(key))
      Enum(key, v, names);
    else
      *v = default_value;
  }
  void Section(const char* key, const std::function<void(JsonReadFields&)>& visit) {
    JsonReadFields sub(r_, r_.Object(object_, path_, key), JoinField(path_, key));
    visit(sub);
  }

 private:
  const JsonReader<Json>& r_;
  const Json& object_;
  std::string path_;
};

// Writing visitor. Numbers are written in their shortest round-trip form.
template <class Json>
class JsonWriteFields {
 public:
  explicit JsonWriteFields(Json* out) : out_(out) {}
  template <class T>
  void Field(const char* key, T* v) {
    (*out_)[key] = *v;
  }
  void Field(const char* key, Eigen::Vector4d* v) {
    Json a = Json::array();
    for (int i = 0; i < 4; ++i) a.push_back((*v)[i]);
    (*out_)[key] = a;
  }
  // Written only when it is not the default (files that do not use a field
  // added later keep their bytes).
  void FieldWithDefault(const char* key, double* v, double default_value) {
    if (*v != default_value) Field(key, v);
  }
  template <class E>
  void Enum(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names) {
    for (const auto& [name, e] : names)
      if (e == *v) (*out_)[key] = name;
  }
  template <class E>
  void EnumWithDefault(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names, E default_value) {
    if (*v != default_value) Enum(key, v, names);
  }
  void Section(const char* key, const std::function<void(JsonWriteFields&)>& visit) {
    Json sub = Json::object();
    JsonWriteFields w(&sub);
    visit(w);
    (*out_)[key] = sub;
  }

 private:
  Json* out_;
};

}  // namespace hrlq
