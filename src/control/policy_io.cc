#include "control/policy_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <functional>
#include <set>
#include <tuple>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"
#include "io/yaml_fields.h"

namespace hrlq {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormatName = "hrlq-policy";

std::string Join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// Reads fields of a parsed policy, turning every problem into one InputError
// naming the field's path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw InputError(source_, 0, field, problem);
  }

  const Json& Field(const Json& object, const std::string& path, const char* key) const {
    const std::string full = Join(path, key);
    if (!object.is_object()) Fail(path, fmt::format("expected an object, found {}", object.type_name()));
    known_.insert({&object, key});
    const auto it = object.find(key);
    if (it == object.end()) Fail(full, "missing field");
    return *it;
  }

  // A key that may be present without being read (ParseLowLevel skips the
  // high level).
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
        Fail(Join(path, it.key()), UnknownFieldMessage(it.key(), known));
      }
      if (read && it->is_object()) CheckNoUnknownKeys(*it, Join(path, it.key()));
    }
  }

  const Json& Object(const Json& parent, const std::string& path, const char* key) const {
    const Json& v = Field(parent, path, key);
    if (!v.is_object()) Fail(Join(path, key), fmt::format("expected an object, found {}", v.type_name()));
    return v;
  }

  double Number(const Json& v, const std::string& field) const {
    if (v.is_null()) Fail(field, "expected a number, found null (NaN and missing values are not allowed)");
    if (!v.is_number()) Fail(field, fmt::format("expected a number, found {}", v.type_name()));
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(field, fmt::format("{} is not finite", d));
    return d;
  }
  double Number(const Json& parent, const std::string& path, const char* key) const {
    return Number(Field(parent, path, key), Join(path, key));
  }

  int64_t Integer(const Json& parent, const std::string& path, const char* key) const {
    const Json& v = Field(parent, path, key);
    const std::string field = Join(path, key);
    if (!v.is_number_integer())
      Fail(field, fmt::format("expected an integer, found {}",
                              v.is_number() ? fmt::format("{}", v.get<double>()) : v.type_name()));
    if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t{INT64_MAX})
      Fail(field, "integer out of range");
    return v.get<int64_t>();
  }

  std::string String(const Json& parent, const std::string& path, const char* key) const {
    const Json& v = Field(parent, path, key);
    if (!v.is_string()) Fail(Join(path, key), fmt::format("expected a string, found {}", v.type_name()));
    return v.get<std::string>();
  }

  // An array of exactly `expected` finite numbers. `what` overrides the
  // count message (used for weights, "expected 16 x 20 = 320 values").
  Eigen::VectorXd Numbers(const Json& v, const std::string& field, int expected,
                          const std::string& what = "") const {
    if (!v.is_array()) Fail(field, fmt::format("expected an array, found {}", v.type_name()));
    if (static_cast<int64_t>(v.size()) != expected)
      Fail(field, fmt::format("expected {} values, found {}",
                              what.empty() ? fmt::format("{}", expected) : what, v.size()));
    Eigen::VectorXd out(expected);
    for (int i = 0; i < expected; ++i) out[i] = Number(v[i], fmt::format("{}[{}]", field, i));
    return out;
  }

  void ExpectInt(int64_t found, int64_t expected, const std::string& field,
                 const std::string& because) const {
    if (found != expected)
      Fail(field, fmt::format("expected {}{}, found {}", expected, because, found));
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  mutable std::set<std::pair<const Json*, std::string>> known_;    // read
  mutable std::set<std::pair<const Json*, std::string>> allowed_;  // may be there, unread
};

// nlohmann keeps the last of repeated keys silently; the YAML readers refuse
// them, and so does this: a parse callback sees each object's keys in order.
class RepeatedKeyCheck {
 public:
  explicit RepeatedKeyCheck(const std::string& source) : source_(source) {}
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, Json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) {
      objects_.push_back({last_key_, {}});
    } else if (event == E::object_end) {
      objects_.pop_back();
    } else if (event == E::key) {
      auto& [where, keys] = objects_.back();
      const std::string key = parsed.get<std::string>();
      last_key_ = Join(where, key);
      if (!keys.insert(key).second) throw InputError(source_, 0, last_key_, "repeated field");
      CheckText(key);
    } else if (event == E::value && parsed.is_string()) {
      CheckText(parsed.get_ref<const std::string&>());
    }
    return true;
  }

 private:
  // As in the YAML readers: a NUL or escape in a string garbles messages.
  void CheckText(const std::string& s) const {
    const int at = FirstControlCharacter(s);
    if (at >= 0)
      throw InputError(source_, 0, last_key_,
                       fmt::format("control character (code {}) in '{}'", static_cast<int>(s[at]), s.substr(0, at)));
  }
  const std::string& source_;
  std::vector<std::pair<std::string, std::set<std::string>>> objects_;  // path, keys so far
  std::string last_key_;
};

Json ParseJson(const std::string& text, const std::string& source) {
  try {
    RepeatedKeyCheck check(source);
    return Json::parse(text, std::ref(check));
  } catch (const Json::parse_error& e) {
    // Keep nlohmann's description, drop its "[json.exception...] parse error
    // at line L, column C: " prefix: we report the position ourselves.
    std::string what = e.what();
    const auto col = what.find("column ");
    if (col != std::string::npos) {
      const auto colon = what.find(": ", col);
      if (colon != std::string::npos) what = what.substr(colon + 2);
    }
    const size_t byte = std::min<size_t>(e.byte, text.size() + 1);
    const int line =
        1 + static_cast<int>(std::count(text.begin(), text.begin() + (byte > 0 ? byte - 1 : 0), '\n'));
    const std::string problem =
        text.empty() ? "empty file, expected a JSON policy"
                     : fmt::format("invalid JSON at byte {}: {}", e.byte, what);
    throw InputError(source, line, "", problem);
  } catch (const Json::exception& e) {
    // E.g. out_of_range.406, "number overflow parsing '1e999'": the number
    // would be infinite.
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw InputError(source, 0, "", "invalid JSON: " + what);
  }
}

// The visitors of VisitPmtgOptions over a policy file's JSON: reading
// (strict, through Reader), writing, and listing each leaf as text (to name
// the first setting two policies differ in).
class JsonReadFields {
 public:
  JsonReadFields(const Reader& r, const Json& object, std::string path) : r_(r), object_(object), path_(std::move(path)) {}
  void Field(const char* key, double* v) { *v = r_.Number(object_, path_, key); }
  void Field(const char* key, Eigen::Vector4d* v) {
    *v = r_.Numbers(r_.Field(object_, path_, key), Join(path_, key), 4);
  }
  void Section(const char* key, const std::function<void(JsonReadFields&)>& visit) {
    JsonReadFields sub(r_, r_.Object(object_, path_, key), Join(path_, key));
    visit(sub);
  }

 private:
  const Reader& r_;
  const Json& object_;
  std::string path_;
};

Json Array(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

class JsonWriteFields {
 public:
  explicit JsonWriteFields(Json* out) : out_(out) {}
  void Field(const char* key, double* v) { (*out_)[key] = *v; }
  void Field(const char* key, Eigen::Vector4d* v) { (*out_)[key] = Array(*v); }
  void Section(const char* key, const std::function<void(JsonWriteFields&)>& visit) {
    Json sub = Json::object();
    JsonWriteFields w(&sub);
    visit(w);
    (*out_)[key] = sub;
  }

 private:
  Json* out_;
};

// Each leaf as (dotted name, shortest round-trip text): equal texts mean
// equal doubles.
class TextFields {
 public:
  explicit TextFields(std::string prefix = "") : prefix_(std::move(prefix)) {}
  void Field(const char* key, double* v) { leaves_.emplace_back(Join(prefix_, key), fmt::format("{}", *v)); }
  void Field(const char* key, Eigen::Vector4d* v) {
    leaves_.emplace_back(Join(prefix_, key), fmt::format("[{}, {}, {}, {}]", (*v)[0], (*v)[1], (*v)[2], (*v)[3]));
  }
  void Section(const char* key, const std::function<void(TextFields&)>& visit) {
    TextFields sub(Join(prefix_, key));
    visit(sub);
    leaves_.insert(leaves_.end(), sub.leaves_.begin(), sub.leaves_.end());
  }
  const std::vector<std::pair<std::string, std::string>>& leaves() const { return leaves_; }

 private:
  std::string prefix_;
  std::vector<std::pair<std::string, std::string>> leaves_;
};

PmtgOptions ReadPmtg(const Reader& r, const Json& root) {
  PmtgOptions o;
  JsonReadFields f(r, r.Object(root, "", "pmtg"), "pmtg");
  VisitPmtgOptions(f, &o);
  std::string error;
  if (!o.IsValid(&error)) {
    const auto colon = error.find(": ");
    r.Fail("pmtg." + error.substr(0, colon), error.substr(colon + 2));
  }
  return o;
}

// The header: format, method, dimensions, durations, PMTG. With
// `low_level_only`, the high-level dimensions are not checked.
PolicySpec ReadSpec(const Reader& r, const Json& root, bool low_level_only) {
  if (!root.is_object()) r.Fail("", fmt::format("expected a JSON object, found {}", root.type_name()));
  const std::string format = r.String(root, "", "format");
  if (format != kFormatName)
    r.Fail("format", fmt::format("'{}' is not '{}'", format, kFormatName));
  const int64_t version = r.Integer(root, "", "format_version");
  if (version != kPolicyFormatVersion)
    r.Fail("format_version", fmt::format("{} is not supported (this program reads version {})",
                                         version, kPolicyFormatVersion));
  const std::string method_name = r.String(root, "", "method");
  const auto method = ParseMethod(method_name);
  if (!method)
    r.Fail("method", fmt::format("unknown method '{}' (expected flat, expert or latent)", method_name));

  PolicySpec spec;
  spec.method = *method;
  const Json& dims = r.Object(root, "", "dimensions");
  const int64_t command_dim = r.Integer(dims, "dimensions", "command_dim");
  switch (spec.method) {
    case PolicyMethod::kLatent:
      if (command_dim < 1 || command_dim > kMaxLatentDim)
        r.Fail("dimensions.command_dim",
               fmt::format("{} is not in [1, {}] (the latent dimension)", command_dim, kMaxLatentDim));
      spec.latent_dim = static_cast<int>(command_dim);
      break;
    case PolicyMethod::kExpert:
      r.ExpectInt(command_dim, 1, "dimensions.command_dim", " for method expert");
      break;
    case PolicyMethod::kFlat:
      r.ExpectInt(command_dim, 0, "dimensions.command_dim", " for method flat");
      break;
  }
  const std::string because =
      fmt::format(" for method {} with command_dim {}", method_name, command_dim);
  if (!low_level_only) {
    r.ExpectInt(r.Integer(dims, "dimensions", "high_level_inputs"), spec.HighLevelInputs(),
                "dimensions.high_level_inputs", because);
    r.ExpectInt(r.Integer(dims, "dimensions", "high_level_outputs"), spec.HighLevelOutputs(),
                "dimensions.high_level_outputs", because);
  }
  r.ExpectInt(r.Integer(dims, "dimensions", "low_level_inputs"), spec.LowLevelInputs(),
              "dimensions.low_level_inputs", because);
  r.ExpectInt(r.Integer(dims, "dimensions", "low_level_outputs"), spec.LowLevelOutputs(),
              "dimensions.low_level_outputs", because);

  if (spec.HasHighLevel()) {
    const Json& d = r.Object(root, "", "duration_steps");
    const int64_t lo = r.Integer(d, "duration_steps", "min");
    const int64_t hi = r.Integer(d, "duration_steps", "max");
    if (lo < 1 || lo > INT32_MAX) r.Fail("duration_steps.min", fmt::format("{} must be >= 1", lo));
    if (hi < lo || hi > INT32_MAX)
      r.Fail("duration_steps.max", fmt::format("{} is below min {}", hi, lo));
    spec.min_duration_steps = static_cast<int>(lo);
    spec.max_duration_steps = static_cast<int>(hi);
  }
  spec.pmtg = ReadPmtg(r, root);
  return spec;
}

// One level; its shape comes from the spec. Sets *has_bias from the file.
PolicyLevel ReadLevel(const Reader& r, const Json& root, const char* name, int inputs, int outputs,
                      int normalised, bool* has_bias) {
  const Json& j = r.Object(root, "", name);
  const std::string p = name;

  const Json& norm = r.Object(j, p, "normaliser");
  const std::string np = p + ".normaliser";
  PolicyLevel level;
  level.obs_mean = r.Numbers(r.Field(norm, np, "mean"), np + ".mean", normalised);
  level.obs_std = r.Numbers(r.Field(norm, np, "std"), np + ".std", normalised);
  for (int i = 0; i < normalised; ++i)
    if (!(level.obs_std[i] > 0))
      r.Fail(fmt::format("{}.std[{}]", np, i), fmt::format("{} is not positive", level.obs_std[i]));
  level.obs_count = r.Integer(norm, np, "count");
  if (level.obs_count < 0) r.Fail(np + ".count", fmt::format("{} is negative", level.obs_count));

  const Json& w = r.Object(j, p, "weights");
  const std::string wp = p + ".weights";
  r.ExpectInt(r.Integer(w, wp, "rows"), outputs, wp + ".rows", " (outputs)");
  r.ExpectInt(r.Integer(w, wp, "cols"), inputs, wp + ".cols", " (inputs)");
  const Json& values = r.Field(w, wp, "values");
  if (!values.is_array())
    r.Fail(wp + ".values", fmt::format("expected an array, found {}", values.type_name()));
  if (static_cast<int64_t>(values.size()) != int64_t{outputs} * inputs)
    r.Fail(wp, fmt::format("expected {} x {} = {} values, found {}", outputs, inputs,
                           outputs * inputs, values.size()));
  const Eigen::VectorXd flat = r.Numbers(values, wp + ".values", outputs * inputs);

  const Json& bias = r.Field(j, p, "bias");
  *has_bias = !bias.is_null();
  level.linear = LinearPolicy(inputs, outputs, *has_bias);
  Eigen::VectorXd params(level.linear.NumParameters());
  params.head(flat.size()) = flat;
  if (*has_bias) params.tail(outputs) = r.Numbers(bias, p + ".bias", outputs);
  level.linear.SetParameters(params);
  return level;
}

// --- Writing ---

void CheckFinite(const Eigen::Ref<const Eigen::VectorXd>& v, const std::string& field) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(
          fmt::format("cannot save policy: {}[{}] is {} (not finite)", field, i, v[i]));
}

Json PmtgJson(const PmtgOptions& o) {
  Json j = Json::object();
  JsonWriteFields f(&j);
  PmtgOptions copy = o;
  VisitPmtgOptions(f, &copy);
  return j;
}

Json LevelJson(const PolicyLevel& l, const std::string& name) {
  const LinearPolicy& p = l.linear;
  const Eigen::Map<const Eigen::VectorXd> w(p.weights().data(), p.weights().size());
  CheckFinite(w, name + ".weights.values");
  CheckFinite(l.obs_mean, name + ".normaliser.mean");
  CheckFinite(l.obs_std, name + ".normaliser.std");
  Json j = Json::object();
  Json norm = Json::object();
  norm["mean"] = Array(l.obs_mean);
  norm["std"] = Array(l.obs_std);
  norm["count"] = l.obs_count;
  j["normaliser"] = norm;
  Json weights = Json::object();
  weights["rows"] = p.outputs();
  weights["cols"] = p.inputs();
  weights["values"] = Array(w);
  j["weights"] = weights;
  if (p.has_bias()) {
    CheckFinite(p.bias(), name + ".bias");
    j["bias"] = Array(p.bias());
  } else {
    j["bias"] = nullptr;
  }
  return j;
}

}  // namespace

std::string SerialisePolicy(const HierarchicalPolicy& policy) {
  const PolicySpec& s = policy.spec();
  Json root = Json::object();
  root["format"] = kFormatName;
  root["format_version"] = kPolicyFormatVersion;
  root["method"] = MethodName(s.method);
  Json dims = Json::object();
  dims["command_dim"] = s.CommandDim();
  dims["high_level_inputs"] = s.HighLevelInputs();
  dims["high_level_outputs"] = s.HighLevelOutputs();
  dims["low_level_inputs"] = s.LowLevelInputs();
  dims["low_level_outputs"] = s.LowLevelOutputs();
  dims["parameters"] = policy.NumParameters();
  root["dimensions"] = dims;
  if (s.HasHighLevel()) {
    Json d = Json::object();
    d["min"] = s.min_duration_steps;
    d["max"] = s.max_duration_steps;
    root["duration_steps"] = d;
  }
  root["pmtg"] = PmtgJson(s.pmtg);
  if (s.HasHighLevel()) root["high_level"] = LevelJson(policy.high_level(), "high_level");
  root["low_level"] = LevelJson(policy.low_level(), "low_level");
  // nlohmann writes the shortest decimal that reads back to the same double.
  return root.dump(2) + "\n";
}

void SavePolicy(const HierarchicalPolicy& policy, const std::filesystem::path& path) {
  const std::string text = SerialisePolicy(policy);  // throws before anything is written
  WriteFileAtomic(path, text);
}

HierarchicalPolicy ParsePolicy(const std::string& text, const std::string& source) {
  const Json root = ParseJson(text, source);
  const Reader r(source);
  PolicySpec spec = ReadSpec(r, root, /*low_level_only=*/false);

  if (!spec.HasHighLevel() && root.contains("high_level"))
    r.Fail("high_level", "a flat policy has no high level");
  bool high_bias = false, low_bias = false;
  PolicyLevel high;
  if (spec.HasHighLevel())
    high = ReadLevel(r, root, "high_level", spec.HighLevelInputs(), spec.HighLevelOutputs(),
                     spec.HighLevelNormalisedInputs(), &high_bias);
  PolicyLevel low = ReadLevel(r, root, "low_level", spec.LowLevelInputs(), spec.LowLevelOutputs(),
                              spec.LowLevelNormalisedInputs(), &low_bias);
  spec.high_level_bias = high_bias;
  spec.low_level_bias = low_bias;

  HierarchicalPolicy policy(spec, source);
  const Json& dims = root["dimensions"];
  r.ExpectInt(r.Integer(dims, "dimensions", "parameters"), policy.NumParameters(),
              "dimensions.parameters", " (the weights and biases of both levels)");
  r.CheckNoUnknownKeys(root, "");
  if (spec.HasHighLevel()) policy.SetHighLevel(high);
  policy.SetLowLevel(low);
  return policy;
}

HierarchicalPolicy LoadPolicy(const std::filesystem::path& path) {
  return ParsePolicy(ReadFileOrThrow(path), path.string());
}

TransferableLowLevel ParseLowLevel(const std::string& text, const std::string& source) {
  const Json root = ParseJson(text, source);
  const Reader r(source);
  TransferableLowLevel out;
  out.spec = ReadSpec(r, root, /*low_level_only=*/true);
  if (!out.spec.HasHighLevel())
    r.Fail("method", "a flat policy has no low level to transfer (expected expert or latent)");
  bool bias = false;
  out.level = ReadLevel(r, root, "low_level", out.spec.LowLevelInputs(), out.spec.LowLevelOutputs(),
                        out.spec.LowLevelNormalisedInputs(), &bias);
  out.spec.low_level_bias = bias;
  out.spec.high_level_bias = false;
  // The rest of a hierarchical policy file is there but not needed.
  for (const char* k : {"high_level", "duration_steps"}) r.Allow(root, k);
  if (root.contains("dimensions"))
    for (const char* k : {"high_level_inputs", "high_level_outputs", "parameters"}) r.Allow(root["dimensions"], k);
  r.CheckNoUnknownKeys(root, "");
  out.source = source;
  return out;
}

TransferableLowLevel LoadLowLevel(const std::filesystem::path& path) {
  return ParseLowLevel(ReadFileOrThrow(path), path.string());
}

namespace {
// The first PMTG setting that differs: its name and both values, or false.
bool PmtgDiffers(const PmtgOptions& a, const PmtgOptions& b, std::string* field, std::string* va,
                 std::string* vb) {
  TextFields ta, tb;
  PmtgOptions ca = a, cb = b;
  VisitPmtgOptions(ta, &ca);
  VisitPmtgOptions(tb, &cb);
  for (size_t i = 0; i < ta.leaves().size(); ++i)
    if (ta.leaves()[i].second != tb.leaves()[i].second) {
      *field = ta.leaves()[i].first;
      *va = ta.leaves()[i].second;
      *vb = tb.leaves()[i].second;
      return true;
    }
  return false;
}
}  // namespace

HierarchicalPolicy TransferLowLevel(const TransferableLowLevel& low,
                                    const std::optional<PolicySpec>& spec) {
  const PolicySpec s = spec ? *spec : low.spec;
  const std::string source = low.source.empty() ? "low-level transfer" : low.source;
  auto differ = [&](const std::string& field, const std::string& ours, const std::string& theirs) {
    throw InputError(source, 0, field,
                     fmt::format("the new policy has {}, the transferred low level {}", ours, theirs));
  };
  if (s.method != low.spec.method) differ("method", MethodName(s.method), MethodName(low.spec.method));
  if (s.CommandDim() != low.spec.CommandDim())
    differ("dimensions.command_dim", std::to_string(s.CommandDim()),
           std::to_string(low.spec.CommandDim()));
  if (s.low_level_bias != low.spec.low_level_bias)
    differ("low_level.bias", s.low_level_bias ? "a bias" : "no bias",
           low.spec.low_level_bias ? "a bias" : "no bias");
  std::string field, ours, theirs;
  if (PmtgDiffers(s.pmtg, low.spec.pmtg, &field, &ours, &theirs)) differ("pmtg." + field, ours, theirs);
  HierarchicalPolicy policy(s, source);
  policy.SetLowLevel(low.level);
  return policy;
}

}  // namespace hrlq
