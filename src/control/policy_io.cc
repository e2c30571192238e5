#include "control/policy_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <tuple>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"
#include "io/json_fields.h"
#include "io/yaml_fields.h"

namespace hrlq {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormatName = "hrlq-policy";

using Reader = JsonReader<Json>;
using ReadFields = JsonReadFields<Json>;
using WriteFields = JsonWriteFields<Json>;

Json ParseJson(const std::string& text, const std::string& source) {
  return ParseStrictJson<Json>(text, source, "a JSON policy");
}

// The visitors of VisitPmtgOptions over a policy file's JSON: reading
// (strict, through Reader) and writing (io/json_fields.h), and listing each
// leaf as text (to name the first setting two policies differ in).
Json Array(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Each leaf as (dotted name, shortest round-trip text): equal texts mean
// equal doubles.
class TextFields {
 public:
  explicit TextFields(std::string prefix = "") : prefix_(std::move(prefix)) {}
  void Field(const char* key, double* v) { leaves_.emplace_back(JoinField(prefix_, key), fmt::format("{}", *v)); }
  void Field(const char* key, Eigen::Vector4d* v) {
    leaves_.emplace_back(JoinField(prefix_, key), fmt::format("[{}, {}, {}, {}]", (*v)[0], (*v)[1], (*v)[2], (*v)[3]));
  }
  void Field(const char* key, int* v) { leaves_.emplace_back(JoinField(prefix_, key), fmt::format("{}", *v)); }
  void Field(const char* key, bool* v) { leaves_.emplace_back(JoinField(prefix_, key), *v ? "true" : "false"); }
  void FieldWithDefault(const char* key, double* v, double /*default_value*/) { Field(key, v); }
  template <class E>
  void Enum(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names) {
    for (const auto& [name, e] : names)
      if (e == *v) leaves_.emplace_back(JoinField(prefix_, key), name);
  }
  template <class E>
  void EnumWithDefault(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names, E /*default*/) {
    Enum(key, v, names);
  }
  void Section(const char* key, const std::function<void(TextFields&)>& visit) {
    TextFields sub(JoinField(prefix_, key));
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
  ReadFields f(r, r.Object(root, "", "pmtg"), "pmtg");
  VisitPmtgOptions(f, &o);
  std::string error;
  if (!o.IsValid(&error)) {
    const FieldProblem p = SplitFieldProblem(error);
    r.Fail("pmtg." + p.field, p.problem);
  }
  return o;
}

// The header: format, method, dimensions, durations, PMTG. With
// `low_level_only`, the high-level dimensions are not checked.
PolicySpec ReadSpec(const Reader& r, const Json& root, bool low_level_only) {
  if (!root.is_object()) r.Fail("", fmt::format("expected a JSON object, found {}", root.type_name()));
  const std::string format = r.String(root, "", "format");
  if (format != kFormatName) r.Fail("format", fmt::format("'{}' is not '{}'", format, kFormatName));
  const int64_t version = r.Integer(root, "", "format_version");
  if (version != kPolicyFormatVersion)
    r.Fail("format_version",
           fmt::format("{} is not supported (this program reads version {})", version, kPolicyFormatVersion));
  const std::string method_name = r.String(root, "", "method");
  const auto method = ParseMethod(method_name);
  if (!method) r.Fail("method", fmt::format("unknown method '{}' (expected flat, expert or latent)", method_name));

  PolicySpec spec;
  spec.method = *method;
  if (root.contains("high_level_input")) {  // optional (added later): absent = pose
    const std::string input = r.String(root, "", "high_level_input");
    bool known = false;
    for (const auto& [name, value] : HighLevelInputNames())
      if (name == input) {
        spec.high_level_input = value;
        known = true;
      }
    if (!known) r.Fail("high_level_input", fmt::format("unknown input '{}' (expected pose or path)", input));
  }
  if (root.contains("low_level_mirror")) {  // optional (added later): absent = false
    spec.low_level_mirror = r.Bool(r.Field(root, "", "low_level_mirror"), "low_level_mirror");
    if (spec.low_level_mirror && spec.method != PolicyMethod::kExpert)
      r.Fail("low_level_mirror", fmt::format("only an expert low level can be mirrored, not {}", method_name));
  }
  const Json& dims = r.Object(root, "", "dimensions");
  const int64_t command_dim = r.Integer(dims, "dimensions", "command_dim");
  switch (spec.method) {
    case PolicyMethod::kLatent:
      if (command_dim < 1 || command_dim > kMaxLatentDim)
        r.Fail("dimensions.command_dim",
               fmt::format("{} is not in [1, {}] (the latent dimension)", command_dim, kMaxLatentDim));
      spec.latent_dim = static_cast<int>(command_dim);
      break;
    case PolicyMethod::kExpert: r.ExpectInt(command_dim, 1, "dimensions.command_dim", " for method expert"); break;
    case PolicyMethod::kFlat: r.ExpectInt(command_dim, 0, "dimensions.command_dim", " for method flat"); break;
  }
  const std::string because = fmt::format(" for method {} with command_dim {}", method_name, command_dim);
  if (!low_level_only) {
    r.ExpectInt(r.Integer(dims, "dimensions", "high_level_inputs"), spec.HighLevelInputs(),
                "dimensions.high_level_inputs", because);
    r.ExpectInt(r.Integer(dims, "dimensions", "high_level_outputs"), spec.HighLevelOutputs(),
                "dimensions.high_level_outputs", because);
  }
  r.ExpectInt(r.Integer(dims, "dimensions", "low_level_inputs"), spec.LowLevelInputs(), "dimensions.low_level_inputs",
              because);
  r.ExpectInt(r.Integer(dims, "dimensions", "low_level_outputs"), spec.LowLevelOutputs(),
              "dimensions.low_level_outputs", because);

  if (spec.HasHighLevel()) {
    const Json& d = r.Object(root, "", "duration_steps");
    const int64_t lo = r.Integer(d, "duration_steps", "min");
    const int64_t hi = r.Integer(d, "duration_steps", "max");
    if (lo < 1 || lo > INT32_MAX) r.Fail("duration_steps.min", fmt::format("{} must be >= 1", lo));
    if (hi < lo || hi > INT32_MAX) r.Fail("duration_steps.max", fmt::format("{} is below min {}", hi, lo));
    spec.min_duration_steps = static_cast<int>(lo);
    spec.max_duration_steps = static_cast<int>(hi);
  }
  spec.pmtg = ReadPmtg(r, root);
  return spec;
}

// One level; its shape comes from the spec. Sets *has_bias from the file.
PolicyLevel ReadLevel(const Reader& r, const Json& root, const char* name, int inputs, int outputs, int normalised,
                      bool* has_bias) {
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
  if (!values.is_array()) r.Fail(wp + ".values", fmt::format("expected an array, found {}", values.type_name()));
  if (static_cast<int64_t>(values.size()) != int64_t{outputs} * inputs)
    r.Fail(wp, fmt::format("expected {} x {} = {} values, found {}", outputs, inputs, outputs * inputs, values.size()));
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
      throw std::invalid_argument(fmt::format("cannot save policy: {}[{}] is {} (not finite)", field, i, v[i]));
}

Json PmtgJson(const PmtgOptions& o) {
  Json j = Json::object();
  WriteFields f(&j);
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
  if (s.high_level_input != HighLevelInput::kPose) root["high_level_input"] = HighLevelInputName(s.high_level_input);
  if (s.low_level_mirror) root["low_level_mirror"] = true;  // optional (added later): absent = false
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

  if (!spec.HasHighLevel() && root.contains("high_level")) r.Fail("high_level", "a flat policy has no high level");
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
  r.ExpectInt(r.Integer(dims, "dimensions", "parameters"), policy.NumParameters(), "dimensions.parameters",
              " (the weights and biases of both levels)");
  r.CheckNoUnknownKeys(root, "");
  if (spec.HasHighLevel()) policy.SetHighLevel(high);
  policy.SetLowLevel(low);
  return policy;
}

HierarchicalPolicy LoadPolicy(const std::filesystem::path& path) {
  return ParsePolicy(ReadFileOrThrow(path, InputKind::kPolicy), path.string());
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
  return ParseLowLevel(ReadFileOrThrow(path, InputKind::kPolicy), path.string());
}

std::vector<std::pair<std::string, std::string>> PmtgSettings(const PmtgOptions& o) {
  TextFields t;
  PmtgOptions copy = o;
  VisitPmtgOptions(t, &copy);
  return t.leaves();
}

namespace {
// The first PMTG setting that differs: its name and both values, or false.
bool PmtgDiffers(const PmtgOptions& a, const PmtgOptions& b, std::string* field, std::string* va, std::string* vb) {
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

HierarchicalPolicy TransferLowLevel(const TransferableLowLevel& low, const std::optional<PolicySpec>& spec) {
  const PolicySpec s = spec ? *spec : low.spec;
  const std::string source = low.source.empty() ? "low-level transfer" : low.source;
  auto differ = [&](const std::string& field, const std::string& ours, const std::string& theirs) {
    throw InputError(source, 0, field,
                     fmt::format("the new policy has {}, the transferred low level {}", ours, theirs));
  };
  if (s.method != low.spec.method) differ("method", MethodName(s.method), MethodName(low.spec.method));
  if (s.CommandDim() != low.spec.CommandDim())
    differ("dimensions.command_dim", std::to_string(s.CommandDim()), std::to_string(low.spec.CommandDim()));
  if (s.low_level_bias != low.spec.low_level_bias)
    differ("low_level.bias", s.low_level_bias ? "a bias" : "no bias", low.spec.low_level_bias ? "a bias" : "no bias");
  std::string field, ours, theirs;
  if (PmtgDiffers(s.pmtg, low.spec.pmtg, &field, &ours, &theirs)) differ("pmtg." + field, ours, theirs);
  // The mirror is part of what the low level computes: it comes with it. A
  // spec that asks for it cannot take an unmirrored low level.
  if (s.low_level_mirror && !low.spec.low_level_mirror)
    differ("low_level_mirror", "a mirrored low level", "none (it was trained without low_level_mirror)");
  PolicySpec with_low = s;
  with_low.low_level_mirror = low.spec.low_level_mirror;
  HierarchicalPolicy policy(with_low, source);
  policy.SetLowLevel(low.level);
  return policy;
}

}  // namespace hrlq
