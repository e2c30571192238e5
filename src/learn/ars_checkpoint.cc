#include "learn/ars_checkpoint.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq {

using nlohmann::json;

namespace {
constexpr const char* kFormat = "hrlq-ars-checkpoint";
constexpr int kFormatVersion = 1;

// nlohmann writes finite doubles in their shortest round-trip form; JSON has
// no infinities or NaN, so those become strings.
json DoubleToJson(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double DoubleFromJson(const json& j, const std::string& source, const std::string& field) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "nan") return std::nan("");
    if (s == "inf") return HUGE_VAL;
    if (s == "-inf") return -HUGE_VAL;
  }
  throw InputError(source, 0, field, "expected a number, got " + j.dump());
}

json VectorToJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(DoubleToJson(v[i]));
  return a;
}

Eigen::VectorXd VectorFromJson(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_array()) throw InputError(source, 0, field, "expected an array of numbers");
  Eigen::VectorXd v(j.size());
  for (size_t i = 0; i < j.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = DoubleFromJson(j[i], source, fmt::format("{}[{}]", field, i));
  return v;
}

const json& Field(const json& j, const char* key, const std::string& source,
                  const std::string& prefix) {
  if (!j.is_object()) throw InputError(source, 0, prefix, "expected an object");
  auto it = j.find(key);
  if (it == j.end()) throw InputError(source, 0, prefix + key, "missing field");
  return *it;
}

template <typename Int>
Int IntFromJson(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_number_integer())
    throw InputError(source, 0, field, "expected an integer, got " + j.dump());
  if constexpr (std::is_unsigned_v<Int>) {
    if (!j.is_number_unsigned()) throw InputError(source, 0, field, "expected an integer >= 0");
    return j.get<Int>();
  } else {
    if (j.is_number_unsigned() &&
        j.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<Int>::max()))
      throw InputError(source, 0, field, "integer out of range: " + j.dump());
    const auto v = j.get<int64_t>();
    if (v < std::numeric_limits<Int>::min() || v > std::numeric_limits<Int>::max())
      throw InputError(source, 0, field, "integer out of range: " + j.dump());
    return static_cast<Int>(v);
  }
}

bool BoolFromJson(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_boolean())
    throw InputError(source, 0, field, "expected true or false, got " + j.dump());
  return j.get<bool>();
}
}  // namespace

json ArsOptionsToJson(const ArsOptions& o) {
  return json{{"version", std::string(ToString(o.version))},
              {"use_top_directions", o.use_top_directions},
              {"step_size", DoubleToJson(o.step_size)},
              {"noise_std", DoubleToJson(o.noise_std)},
              {"num_directions", o.num_directions},
              {"top_directions", o.top_directions},
              {"seed", o.seed},
              {"eval_episodes", o.eval_episodes},
              {"pair_shares_episode_seed", o.pair_shares_episode_seed}};
}

ArsOptions ArsOptionsFromJson(const json& j, const std::string& source) {
  const std::string p = "options.";
  ArsOptions o;
  const json& version = Field(j, "version", source, p);
  const auto v =
      version.is_string() ? ArsVersionFromString(version.get<std::string>()) : std::nullopt;
  if (!v)
    throw InputError(source, 0, p + "version", "expected \"V1\" or \"V2\", got " + version.dump());
  o.version = *v;
  o.use_top_directions =
      BoolFromJson(Field(j, "use_top_directions", source, p), source, p + "use_top_directions");
  o.step_size = DoubleFromJson(Field(j, "step_size", source, p), source, p + "step_size");
  o.noise_std = DoubleFromJson(Field(j, "noise_std", source, p), source, p + "noise_std");
  o.num_directions =
      IntFromJson<int>(Field(j, "num_directions", source, p), source, p + "num_directions");
  o.top_directions =
      IntFromJson<int>(Field(j, "top_directions", source, p), source, p + "top_directions");
  o.seed = IntFromJson<uint64_t>(Field(j, "seed", source, p), source, p + "seed");
  o.eval_episodes =
      IntFromJson<int>(Field(j, "eval_episodes", source, p), source, p + "eval_episodes");
  o.pair_shares_episode_seed = BoolFromJson(Field(j, "pair_shares_episode_seed", source, p), source,
                                            p + "pair_shares_episode_seed");
  std::string error;
  if (!o.IsValid(&error)) throw InputError(source, 0, "options", error);
  return o;
}

json ArsStateToJson(const ArsState& s) {
  return json{{"params", VectorToJson(s.params)},
              {"obs_stats",
               {{"count", s.obs_stats.count()},
                {"mean", VectorToJson(s.obs_stats.mean())},
                {"m2", VectorToJson(s.obs_stats.m2())}}},
              {"iteration", s.iteration},
              {"env_steps", s.env_steps},
              {"episodes", s.episodes},
              {"eval_env_steps", s.eval_env_steps},
              {"eval_episodes", s.eval_episodes}};
}

ArsState ArsStateFromJson(const json& j, const std::string& source) {
  const std::string p = "state.";
  ArsState s;
  s.params = VectorFromJson(Field(j, "params", source, p), source, p + "params");
  const json& stats = Field(j, "obs_stats", source, p);
  const std::string sp = p + "obs_stats.";
  const auto count = IntFromJson<int64_t>(Field(stats, "count", source, sp), source, sp + "count");
  Eigen::VectorXd mean = VectorFromJson(Field(stats, "mean", source, sp), source, sp + "mean");
  Eigen::VectorXd m2 = VectorFromJson(Field(stats, "m2", source, sp), source, sp + "m2");
  if (count < 0) throw InputError(source, 0, sp + "count", "must be >= 0");
  if (mean.size() != m2.size())
    throw InputError(source, 0, sp + "m2",
                     fmt::format("expected {} entries (as mean), got {}", mean.size(), m2.size()));
  s.obs_stats.Set(count, std::move(mean), std::move(m2));
  auto counter = [&](const char* key) {
    const auto v = IntFromJson<int64_t>(Field(j, key, source, p), source, p + key);
    if (v < 0) throw InputError(source, 0, p + key, "must be >= 0");
    return v;
  };
  s.iteration = counter("iteration");
  s.env_steps = counter("env_steps");
  s.episodes = counter("episodes");
  s.eval_env_steps = counter("eval_env_steps");
  s.eval_episodes = counter("eval_episodes");
  return s;
}

void SaveArsCheckpoint(const std::filesystem::path& path, const ArsCheckpoint& c) {
  const json j{{"format", kFormat},
               {"format_version", kFormatVersion},
               {"options", ArsOptionsToJson(c.options)},
               {"state", ArsStateToJson(c.state)}};
  WriteFileAtomic(path, j.dump(1) + "\n");
}

ArsCheckpoint LoadArsCheckpoint(const std::filesystem::path& path) {
  const std::string source = path.string();
  json j;
  try {
    j = json::parse(ReadFileOrThrow(path));
  } catch (const json::parse_error& e) {
    throw InputError(source, 0, "", std::string("not valid JSON: ") + e.what());
  }
  const json& format = Field(j, "format", source, "");
  if (format != kFormat)
    throw InputError(source, 0, "format",
                     fmt::format("expected \"{}\", got {}", kFormat, format.dump()));
  const json& version = Field(j, "format_version", source, "");
  if (version != kFormatVersion)
    throw InputError(source, 0, "format_version",
                     fmt::format("expected {}, got {}", kFormatVersion, version.dump()));
  ArsCheckpoint c;
  c.options = ArsOptionsFromJson(Field(j, "options", source, ""), source);
  c.state = ArsStateFromJson(Field(j, "state", source, ""), source);
  return c;
}

}  // namespace hrlq
