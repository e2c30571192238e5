#include "learn/training_config.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "control/hierarchical_policy.h"
#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"
#include "core/limits.h"
#include "io/sim_config.h"
#include "task/path.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {

bool Fail(std::string* e, const std::string& m) {
  if (e) *e = m;
  return false;
}

}  // namespace

bool TrainingConfig::IsValid(std::string* e) const {
  if (name.empty()) return Fail(e, "name: must not be empty");
  if (method == PolicyMethod::kLatent && (latent_dim < 1 || latent_dim > kMaxLatentDim))
    return Fail(e, fmt::format("latent_dim: must be in [1, {}], got {}", kMaxLatentDim, latent_dim));
  if (low_level_mirror && method != PolicyMethod::kExpert)
    return Fail(e, fmt::format("low_level_mirror: only the expert's low level can be mirrored (its command is a "
                               "steering value), not {}'s",
                               MethodName(method)));
  if (task == LearningTask::kPath && path.empty()) return Fail(e, "path: required for task path");
  if (task == LearningTask::kExpertPretrain && method != PolicyMethod::kExpert)
    return Fail(e, "task expert_pretrain: needs method expert");
  if (high_level_input != HighLevelInput::kPose && task != LearningTask::kPath)
    return Fail(e, "high_level_input: the path frame needs task path (the pre-training has no path)");
  if (!FiniteInRange(episode_time_limit_s, 0, kMaxEpisodeS))
    return Fail(e, fmt::format("episode_time_limit_s: must be in [0, {}] (0: the path file's)", kMaxEpisodeS));
  if (!FiniteInRange(eval_time_limit_s, 0, kMaxEpisodeS))
    return Fail(e, fmt::format("eval_time_limit_s: must be in [0, {}] (0: as the training episodes)", kMaxEpisodeS));
  if (eval_time_limit_s > 0 && task != LearningTask::kPath)
    return Fail(e, "eval_time_limit_s: only a path task has evaluation episodes with a time limit");
  if (!(std::isfinite(no_progress_s) && no_progress_s >= 0 && no_progress_s <= 3600))
    return Fail(e, "no_progress_s: must be in [0, 3600] (0: off)");
  if (!(std::isfinite(no_progress_m) && no_progress_m > 0 && no_progress_m <= 1000))
    return Fail(e, "no_progress_m: must be in (0, 1000]");
  for (const auto& b : freeze) {
    if (b != "low_level" && b != "high_level")
      return Fail(e, fmt::format("freeze: unknown block '{}' (low_level, high_level)", b));
    if (b == "high_level" && method == PolicyMethod::kFlat) return Fail(e, "freeze: a flat policy has no high level");
    if (b == "low_level" && init_policy.empty())
      return Fail(e, "freeze: [low_level] needs init_policy (a frozen zero low level cannot walk)");
  }
  if (!(std::isfinite(high_level_init_std) && high_level_init_std >= 0 && high_level_init_std <= 10))
    return Fail(e, "high_level_init_std: must be in [0, 10]");
  if (high_level_init_std > 0 && method == PolicyMethod::kFlat)
    return Fail(e, "high_level_init_std: a flat policy has no high level");
  if (!(std::isfinite(low_level_command_init_std) && low_level_command_init_std >= 0 &&
        low_level_command_init_std <= 10))
    return Fail(e, "low_level_command_init_std: must be in [0, 10]");
  if (low_level_command_init_std > 0 && method == PolicyMethod::kFlat)
    return Fail(e, "low_level_command_init_std: a flat policy has no command inputs");
  if (low_level_command_init_std > 0 && !init_policy.empty())
    return Fail(e, "low_level_command_init_std: the low level comes from init_policy");
  if (!init_policy.empty() && method == PolicyMethod::kFlat)
    return Fail(e, "init_policy: a flat policy has no low level to transfer");
  std::string sub;
  if (!ars.IsValid(&sub)) return Fail(e, "ars." + sub);
  // A file's alpha and nu have the flags' bounds (hrl path unicycle): beyond
  // them a step's norm overflows and the run "finishes" with infinite values.
  if (!(ars.step_size <= kMaxArsStepSize))
    return Fail(
        e, fmt::format("ars.step_size: must be in (0, {}], got {}", kMaxArsStepSize, CompactNumber(ars.step_size)));
  if (!(ars.noise_std <= kMaxArsNoiseStd))
    return Fail(
        e, fmt::format("ars.noise_std: must be in (0, {}], got {}", kMaxArsNoiseStd, CompactNumber(ars.noise_std)));
  if (max_iterations < 0 || max_env_steps < 0) return Fail(e, "max_iterations / max_env_steps: must be >= 0");
  if (max_iterations == 0 && max_env_steps == 0)
    return Fail(e, "max_iterations, max_env_steps: give at least one budget");
  if (checkpoint_every < 0) return Fail(e, "checkpoint_every: must be >= 0");
  if (stop_at_goal && task != LearningTask::kPath) return Fail(e, "stop_at_goal: only a path task has a goal");
  if (!sim.IsValid(&sub)) return Fail(e, "sim." + sub);
  ExpertRewardOptions ex = expert;
  ex.control_period_s = sim.control_period_s;
  if (!ex.IsValid(&sub)) return Fail(e, "expert." + sub);
  if (pmtg) {
    PmtgOptions p = *pmtg;
    p.control_period_s = sim.control_period_s;
    if (!p.IsValid(&sub)) return Fail(e, "pmtg." + sub);
  }
  return true;
}

namespace {
// VisitPmtgOptions over a YAML section: the visitor's Vector4d as a list of
// 4 numbers; control_period_s is not a field (it is the sim's).
class PmtgYamlFields {
 public:
  explicit PmtgYamlFields(YamlFields& f) : f_(f) {}
  void Field(const char* key, double* v) {
    if (std::string(key) != "control_period_s") f_.Field(key, v);
  }
  void FieldWithDefault(const char* key, double* v, double /*default_value*/) { f_.Field(key, v); }
  void Field(const char* key, int* v) { f_.Field(key, v); }
  void Field(const char* key, bool* v) { f_.Field(key, v); }
  template <class E>
  void Enum(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names) {
    f_.Enum(key, v, names);
  }
  // Reading: absent = the default (a pmtg section without `generator` is
  // per_leg, as every config written before tg_simple); writing: always.
  template <class E>
  void EnumWithDefault(const char* key, E* v, const std::vector<std::pair<std::string, E>>& names, E default_value) {
    if (!f_.reading() || f_.Has(key))
      f_.Enum(key, v, names);
    else
      *v = default_value;
  }
  void Field(const char* key, Eigen::Vector4d* v) {
    std::vector<double> list(v->data(), v->data() + 4);
    f_.Field(key, &list);
    if (f_.reading() && list.size() != 4) f_.Fail(key, fmt::format("expected 4 numbers, got {}", list.size()));
    for (int i = 0; i < 4; ++i) (*v)[i] = list[static_cast<size_t>(i)];
  }
  void Section(const char* key, const std::function<void(PmtgYamlFields&)>& visit) {
    f_.Section(key, [&](YamlFields& sub) {
      PmtgYamlFields s(sub);
      visit(s);
    });
  }

 private:
  YamlFields& f_;
};
}  // namespace

static PmtgOptions PmtgSectionDefaults(const YAML::Node& section) {
  if (section.IsMap() && section["generator"] && section["generator"].IsScalar() &&
      section["generator"].Scalar() == "tg_simple")
    return PmtgOptions::TgSimpleDefaults();
  return PmtgOptions::PerLegDefaults();
}

void VisitTrainingConfig(YamlFields& f, TrainingConfig* c) {
  f.Field("name", &c->name);
  f.Enum("method", &c->method, MethodNames());
  f.Field("latent_dim", &c->latent_dim);
  f.Field("high_level_bias", &c->high_level_bias);
  f.Field("low_level_bias", &c->low_level_bias);
  f.Field("low_level_mirror", &c->low_level_mirror);
  f.Enum("high_level_input", &c->high_level_input, HighLevelInputNames());
  f.Enum("task", &c->task, TaskNames());
  f.Field("path", &c->path);
  f.Field("episode_time_limit_s", &c->episode_time_limit_s);
  f.Field("eval_time_limit_s", &c->eval_time_limit_s);
  f.Field("no_progress_s", &c->no_progress_s);
  f.Field("no_progress_m", &c->no_progress_m);
  f.Field("init_policy", &c->init_policy);
  f.Field("high_level_init_std", &c->high_level_init_std);
  f.Field("low_level_command_init_std", &c->low_level_command_init_std);
  f.Field("freeze", &c->freeze);
  f.Section("ars", [&](YamlFields& a) { VisitArsOptions(a, &c->ars); });
  f.Field("max_iterations", &c->max_iterations);
  f.Field("max_env_steps", &c->max_env_steps);
  f.Field("checkpoint_every", &c->checkpoint_every);
  f.Field("stop_at_goal", &c->stop_at_goal);
  if (f.reading()) {
    const YAML::Node s = f.Raw("sim");
    if (s) {
      // A sim section starts from the defaults (or its preset) and overrides fields.
      c->sim = SimOptionsFromYaml(s, f.source());
    }
  } else {
    f.Put("sim", SimOptionsToYaml(c->sim));
  }
  f.Section("expert", [&](YamlFields& x) { VisitExpertRewardOptions(x, &c->expert); });
  if (f.reading() ? f.Has("pmtg") : c->pmtg.has_value()) {
    // A pmtg section starts from the defaults of the generator it names
    // (none named: per_leg, as every config written before tg_simple).
    if (!c->pmtg) c->pmtg = PmtgSectionDefaults(f.Raw("pmtg"));
    f.Section("pmtg", [&](YamlFields& p) {
      PmtgYamlFields pf(p);
      VisitPmtgOptions(pf, &*c->pmtg);
    });
  }
}

TrainingConfig TrainingConfigFromYaml(const YAML::Node& node, const std::string& source) {
  TrainingConfig c;
  YamlFields f(node, source, "");
  VisitTrainingConfig(f, &c);
  f.Finish();
  c.expert.control_period_s = c.sim.control_period_s;
  std::string err;
  if (!c.IsValid(&err)) {
    const std::string field = SplitFieldProblem(err).field;
    throw FieldError(source, f.LineOf(field.substr(0, field.find('.')).c_str()), err);
  }
  return c;
}

TrainingConfig LoadTrainingConfig(const std::string& path) { return TrainingConfigFromYaml(LoadYamlFile(path), path); }

TrainingConfig LoadStandaloneTrainingConfig(const std::string& path, bool name_is_folder) {
  const YAML::Node node = LoadYamlFile(path);
  TrainingConfig c = TrainingConfigFromYaml(node, path);
  // Without a name, the file's: two configs in one folder train into two
  // run folders, results/train/<file name without .yaml>.
  if (!node.IsMap() || !node["name"]) c.name = fs::path(path).stem().string();
  std::string why;
  bool ok = IsFolderName(c.name, &why);
  if (!ok && !name_is_folder && c.name.find('/') != std::string::npos) {
    ok = true;  // every part a folder name, as hrl batch's <experiment>/<stage>/<setting>/seed<k>
    for (size_t start = 0; ok && start <= c.name.size();) {
      const size_t end = std::min(c.name.find('/', start), c.name.size());
      if (!IsFolderName(std::string_view(c.name).substr(start, end - start), &why)) {
        why = fmt::format("'{}': {}", c.name, why);
        ok = false;
      }
      start = end + 1;
    }
  }
  if (!ok) {
    YamlFields f(node, path, "");
    throw InputError(path, f.LineOf("name"), "name", why);
  }
  return c;
}

YAML::Node TrainingConfigToYaml(const TrainingConfig& c) {
  return WriteYamlFields(c, [](YamlFields& f, TrainingConfig* v) { VisitTrainingConfig(f, v); });
}

std::string TrainingConfigText(const TrainingConfig& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << TrainingConfigToYaml(c);
  return std::string(e.c_str()) + "\n";
}

namespace {
std::string Fnv1a64(const std::string& bytes) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : bytes) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}
}  // namespace

std::string TrainingConfigHash(const TrainingConfig& c) { return Fnv1a64(TrainingConfigText(c)); }

std::string FileHashOfText(const std::string& text) { return Fnv1a64(text); }

std::string PathGeometryHash(const Path& path) {
  const PathSpec& s = path.spec();
  std::string text = fmt::format("{} {:.17g} {:.17g}", s.kind == CentrelineKind::kPolyline ? "polyline" : "catmull_rom",
                                 s.resolution_m, s.width_m);
  for (const auto& q : s.points) text += fmt::format(" {:.17g},{:.17g}", q.x(), q.y());
  text += fmt::format(" start {:.17g},{:.17g},{:.17g} goal_radius {:.17g} time_limit {:.17g}", s.start.xy.x(),
                      s.start.xy.y(), s.start.yaw_rad, path.goal_radius_m(), s.time_limit_s);
  return Fnv1a64(text);
}

}  // namespace hrlq
