#include "learn/ars_checkpoint.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/json_fields.h"

namespace hrlq {

using nlohmann::json;

namespace {
constexpr const char* kFormat = "hrlq-ars-checkpoint";
constexpr int kFormatVersion = 1;

using Reader = JsonReader<json>;

// nlohmann writes finite doubles in their shortest round-trip form; JSON has
// no infinities or NaN, so those become strings (read back by
// JsonReader::NumberOrNonFinite).
json DoubleToJson(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

json VectorToJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(DoubleToJson(v[i]));
  return a;
}

ArsOptions ReadOptions(const Reader& r, const json& j) {
  ArsOptions o;
  if (!j.is_object()) r.Fail("options", fmt::format("expected an object, found {}", j.type_name()));
  JsonReadFields<json> f(r, j, "options");
  VisitArsOptions(f, &o);
  std::string error;
  if (!o.IsValid(&error)) r.Fail("options", error);
  return o;
}

ArsState ReadState(const Reader& r, const json& j) {
  const std::string p = "state";
  ArsState s;
  s.params = r.NumbersOrNonFinite(r.Field(j, p, "params"), p + ".params");
  const json& stats = r.Object(j, p, "obs_stats");
  const std::string sp = p + ".obs_stats";
  const int64_t count = r.Integer(stats, sp, "count");
  Eigen::VectorXd mean = r.NumbersOrNonFinite(r.Field(stats, sp, "mean"), sp + ".mean");
  Eigen::VectorXd m2 = r.NumbersOrNonFinite(r.Field(stats, sp, "m2"), sp + ".m2");
  if (count < 0) r.Fail(sp + ".count", "must be >= 0");
  if (mean.size() != m2.size())
    r.Fail(sp + ".m2", fmt::format("expected {} entries (as mean), got {}", mean.size(), m2.size()));
  s.obs_stats.Set(count, std::move(mean), std::move(m2));
  auto counter = [&](const char* key) {
    const int64_t v = r.Integer(j, p, key);
    if (v < 0) r.Fail(JoinField(p, key), "must be >= 0");
    return v;
  };
  s.iteration = counter("iteration");
  s.env_steps = counter("env_steps");
  s.episodes = counter("episodes");
  s.eval_env_steps = counter("eval_env_steps");
  s.eval_episodes = counter("eval_episodes");
  return s;
}
}  // namespace

json ArsOptionsToJson(const ArsOptions& o) {
  json j = json::object();
  JsonWriteFields<json> f(&j);
  ArsOptions copy = o;
  VisitArsOptions(f, &copy);
  return j;
}

ArsOptions ArsOptionsFromJson(const json& j, const std::string& source) { return ReadOptions(Reader(source), j); }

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
  const Reader r(source);
  if (!j.is_object()) r.Fail("state", fmt::format("expected an object, found {}", j.type_name()));
  return ReadState(r, j);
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
  const json j = ParseStrictJson<json>(ReadFileOrThrow(path, InputKind::kPolicy), source, "an ARS checkpoint");
  const Reader r(source);
  const json& format = r.Field(j, "", "format");
  if (format != kFormat) r.Fail("format", fmt::format("expected \"{}\", found {}", kFormat, format.dump()));
  const json& version = r.Field(j, "", "format_version");
  if (version != kFormatVersion)
    r.Fail("format_version", fmt::format("expected {}, found {}", kFormatVersion, version.dump()));
  ArsCheckpoint c;
  c.options = ReadOptions(r, r.Object(j, "", "options"));
  c.state = ReadState(r, r.Object(j, "", "state"));
  return c;
}

}  // namespace hrlq
