#include "learn/experiment.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/checks.h"
#include "io/yaml_fields.h"
#include "task/path_io.h"

namespace hrlq {
namespace fs = std::filesystem;

std::string_view ToString(SelectionMetric m) {
  switch (m) {
    case SelectionMetric::kFinalEvalReturn:
      return "final_eval_return";
    case SelectionMetric::kAreaUnderCurve:
      return "area_under_curve";
    case SelectionMetric::kStepsToSuccess:
      return "steps_to_success";
  }
  return "?";
}

std::optional<SelectionMetric> SelectionMetricFromString(std::string_view s) {
  for (SelectionMetric m : {SelectionMetric::kFinalEvalReturn, SelectionMetric::kAreaUnderCurve,
                            SelectionMetric::kStepsToSuccess})
    if (ToString(m) == s) return m;
  return std::nullopt;
}

bool SelectionRule::IsValid(std::string* error) const {
  if (last_evals < 1) {
    if (error) *error = fmt::format("last_evals: must be >= 1, got {}", last_evals);
    return false;
  }
  return true;
}

const ExperimentStage* Experiment::Find(std::string_view stage_name) const {
  for (const auto& s : stages)
    if (s.name == stage_name) return &s;
  return nullptr;
}

namespace {

// Keys of a stage entry that belong to the batch, not to its TrainingConfig.
const std::set<std::string> kStageKeys = {
    "name", "description",           "init_from", "inherit",     "inherit_from",
    "grid", "skip_invalid_settings", "seeds",     "sweep_seeds", "select"};
// Config fields hrl batch sets for every run.
const std::set<std::string> kBatchOwnedFields = {"name", "ars.seed", "init_policy"};
// Fields whose values are part of every setting id (SettingId).
const std::set<std::string> kIdFields = {"ars.num_directions",     "ars.top_directions",
                                         "ars.use_top_directions", "ars.step_size",
                                         "ars.noise_std",          "latent_dim"};

int LineOf(const YAML::Node& n) { return n.Mark().line + 1; }

// The line of `key` in mapping `map` (its key node), or 0.
int KeyLine(const YAML::Node& map, const std::string& key) {
  if (!map || !map.IsMap()) return 0;
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return LineOf(it->first);
  return 0;
}

bool IsSafeName(const std::string& s) { return IsFolderName(s); }

// Deep copy of the mapping structure; scalars and sequences are shared, and
// never modified, so the file's nodes (and their line marks) stay intact.
// (Beware: assigning to a YAML::Node that refers to a file's node overwrites
// that node; rebinding a variable is Node::reset.)
YAML::Node CopyTree(const YAML::Node& n) {
  if (!n.IsMap()) return n;
  YAML::Node out(YAML::NodeType::Map);
  for (auto it = n.begin(); it != n.end(); ++it) out.force_insert(it->first, CopyTree(it->second));
  return out;
}

// `over` overlaid on `base`: mappings merge key by key, anything else in
// `over` replaces. The overriding key node is kept (its line).
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over || !over.IsDefined()) return CopyTree(base);
  if (!base || !base.IsDefined() || !base.IsMap() || !over.IsMap()) return CopyTree(over);
  YAML::Node out(YAML::NodeType::Map);
  for (auto it = base.begin(); it != base.end(); ++it)
    if (!over[it->first.Scalar()]) out.force_insert(it->first, CopyTree(it->second));
  for (auto it = over.begin(); it != over.end(); ++it) {
    const YAML::Node b = base[it->first.Scalar()];
    out.force_insert(it->first, b ? Merge(b, it->second) : CopyTree(it->second));
  }
  return out;
}

std::vector<std::string> SplitDots(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = s.find('.', start);
    parts.push_back(s.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// {a: {b: {c: value}}} for "a.b.c".
YAML::Node DottedNode(const std::string& dotted, const YAML::Node& value) {
  const auto parts = SplitDots(dotted);
  YAML::Node node = value;
  for (size_t i = parts.size(); i-- > 0;) {
    YAML::Node m(YAML::NodeType::Map);
    m.force_insert(parts[i], node);
    node.reset(m);
  }
  return node;
}

// The node at a dotted path of `tree`, or an undefined node.
YAML::Node AtPath(const YAML::Node& tree, const std::string& dotted) {
  YAML::Node n = CopyTree(tree);  // operator[] on a const copy never inserts
  for (const auto& p : SplitDots(dotted)) {
    if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& cn = n;
    const YAML::Node child = cn[p];
    if (!child) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(child);
  }
  return n;
}

// Whether `dotted` names a leaf of the TrainingConfig YAML (e.g. "ars.step_size").
bool IsConfigLeaf(const std::string& dotted) {
  static const YAML::Node defaults = TrainingConfigToYaml(TrainingConfig{});
  const YAML::Node n = AtPath(defaults, dotted);
  return n.IsDefined() && !n.IsMap();
}

// A value's text for ids and messages.
std::string NodeText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

std::vector<uint64_t> ReadSeeds(const YAML::Node& n, const std::string& source,
                                const std::string& field) {
  std::vector<uint64_t> seeds;
  auto one = [&](const YAML::Node& x, const std::string& where) {
    unsigned long long v = 0;
    if (!x.IsScalar() || x.Scalar().empty() || x.Scalar()[0] == '-' ||
        !YAML::convert<unsigned long long>::decode(x, v))
      throw InputError(source, LineOf(x), where,
                       "expected a non-negative integer seed, got '" + NodeText(x) + "'");
    if (std::find(seeds.begin(), seeds.end(), v) != seeds.end())
      throw InputError(source, LineOf(x), where, fmt::format("seed {} is listed twice", v));
    seeds.push_back(v);
  };
  if (n.IsScalar()) {
    one(n, field);
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) one(n[i], fmt::format("{}[{}]", field, i));
  } else {
    throw InputError(source, LineOf(n), field, "expected a list of seeds");
  }
  if (seeds.empty()) throw InputError(source, LineOf(n), field, "must not be empty");
  return seeds;
}

// yaml-cpp keeps every entry of a repeated key and lookups see the first:
// reject repeats anywhere in the file.
void CheckRepeatedKeys(const YAML::Node& n, const std::string& source, const std::string& path) {
  if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      CheckRepeatedKeys(n[i], source, fmt::format("{}[{}]", path, i));
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : NodeText(it->first);
    const std::string field = path.empty() ? key : path + "." + key;
    const auto [at, fresh] = seen.emplace(key, LineOf(it->first));
    if (!fresh)
      throw InputError(source, LineOf(it->first), field,
                       fmt::format("repeated field (first on line {})", at->second));
    CheckRepeatedKeys(it->second, source, field);
  }
}

void VisitSelectionRule(YamlFields& f, SelectionRule* r) {
  f.Enum("by", &r->by,
         {{"final_eval_return", SelectionMetric::kFinalEvalReturn},
          {"area_under_curve", SelectionMetric::kAreaUnderCurve},
          {"steps_to_success", SelectionMetric::kStepsToSuccess}});
  f.Field("last_evals", &r->last_evals);
}

std::string StageField(const ExperimentStage& s) { return fmt::format("stages[{}]", s.index); }

// Parses a config node strictly (fields and types only, no cross-field
// validation); throws InputError with `prefix` on the field path.
void CheckConfigFields(const YAML::Node& node, const std::string& source,
                       const std::string& prefix) {
  TrainingConfig scratch;
  YamlFields f(node, source, prefix);
  VisitTrainingConfig(f, &scratch);
  f.Finish();
}

std::string AxisValuesText(const std::vector<std::pair<std::string, std::string>>& values) {
  std::string s;
  for (const auto& [k, v] : values) s += (s.empty() ? "" : ", ") + k + "=" + v;
  return s;
}

std::string Sanitise(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-')) c = '-';
  return s;
}

}  // namespace

std::string SettingId(const TrainingConfig& c, const std::vector<std::string>& extra_fields) {
  std::string id = fmt::format("N{}_b{}_lr{}_nu{}", c.ars.num_directions, c.ars.UsedDirections(),
                               FormatDouble(c.ars.step_size), FormatDouble(c.ars.noise_std));
  if (c.method == "latent") id += fmt::format("_k{}", c.latent_dim);
  if (extra_fields.empty()) return id;
  const YAML::Node tree = TrainingConfigToYaml(c);
  // Last name components, unless two extra fields share one.
  std::map<std::string, int> last_count;
  for (const auto& f : extra_fields) ++last_count[SplitDots(f).back()];
  for (const auto& f : extra_fields) {
    if (kIdFields.count(f)) continue;
    const std::string last = SplitDots(f).back();
    const std::string name = last_count[last] > 1 ? f : last;
    id += "_" + Sanitise(name + NodeText(AtPath(tree, f)));
  }
  return id;
}

fs::path RunDir(const fs::path& results_dir, const std::string& stage,
                const std::string& setting_id, uint64_t seed) {
  return results_dir / stage / setting_id / fmt::format("seed{}", seed);
}

std::vector<uint64_t> WinnerSeeds(const ExperimentStage& stage) {
  std::vector<uint64_t> out = stage.sweep_seeds;
  for (uint64_t s : stage.seeds)
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  return out;
}

TrainingConfig RunConfig(const Experiment& e, const ExperimentStage& stage,
                         const StageSetting& setting, uint64_t seed, const fs::path& results_dir,
                         const std::string& dependency_setting_id) {
  TrainingConfig c = setting.config;
  c.name = fmt::format("{}/{}/{}/seed{}", e.name, stage.name, setting.id, seed);
  c.ars.seed = seed;
  if (!stage.init_from.empty()) {
    HRLQ_CHECK(!dependency_setting_id.empty(),
               "RunConfig: a stage with init_from needs the dependency's setting");
    c.init_policy =
        (RunDir(results_dir, stage.init_from, dependency_setting_id, seed) / "policy.json")
            .string();
  }
  return c;
}

StageSettings ExpandSettings(const Experiment& e, const ExperimentStage& stage,
                             const TrainingConfig* inherit_winner) {
  HRLQ_CHECK(stage.inherit_from.empty() == (inherit_winner == nullptr),
             "ExpandSettings: the winner's config is needed exactly with inherit_from");
  const std::string field = StageField(stage);
  YAML::Node node = CopyTree(stage.config_node);
  if (inherit_winner) {
    const YAML::Node winner = TrainingConfigToYaml(*inherit_winner);
    for (const auto& f : stage.inherit) node.reset(Merge(node, DottedNode(f, AtPath(winner, f))));
  }
  if (!stage.init_from.empty()) {
    // A placeholder that passes validation (freeze: [low_level] needs an
    // init_policy); RunConfig puts the dependency's policy file here.
    node.reset(Merge(node, DottedNode("init_policy", YAML::Node("(final policy of stage " +
                                                                stage.init_from + ")"))));
  }
  std::vector<std::string> axis_fields;
  for (const auto& a : stage.grid) axis_fields.push_back(a.field);

  StageSettings out;
  std::set<std::string> ids;
  std::vector<size_t> pick(stage.grid.size(), 0);
  int index = 0;
  while (true) {
    // Each setting on its own copy: yaml-cpp pools the memory of every node
    // that refers to another, so settings built on the shared tree grow one
    // pool that every merge copies (quadratic in the number of settings).
    // Copies lose line marks, which grid settings' errors do not use (they
    // name the grid's line).
    const bool own_copy = !stage.grid.empty();
    YAML::Node grid_node(YAML::NodeType::Map);
    std::vector<std::pair<std::string, std::string>> values;
    for (size_t a = 0; a < stage.grid.size(); ++a) {
      const YAML::Node& v = stage.grid[a].values[pick[a]];
      grid_node.reset(Merge(grid_node, DottedNode(stage.grid[a].field, YAML::Clone(v))));
      values.emplace_back(stage.grid[a].field, NodeText(v));
    }
    const YAML::Node merged = Merge(own_copy ? YAML::Clone(node) : node, grid_node);
    std::optional<TrainingConfig> config;
    try {
      config = TrainingConfigFromYaml(merged, e.source);
    } catch (const InputError& err) {
      const std::string what = (err.field().empty() ? "" : err.field() + ": ") + err.problem();
      if (stage.grid.empty())
        throw InputError(e.source, err.line() > 0 ? err.line() : stage.line,
                         field + (err.field().empty() ? "" : "." + err.field()), err.problem());
      if (!stage.skip_invalid_settings)
        throw InputError(e.source, stage.grid_line, field + ".grid",
                         "setting " + AxisValuesText(values) + ": " + what +
                             " (set skip_invalid_settings: true to leave such settings out)");
      out.skipped.push_back({AxisValuesText(values), what});
    }
    if (config) {
      StageSetting s;
      s.id = SettingId(*config, axis_fields);
      s.index = index;
      s.values = values;
      s.config = std::move(*config);
      if (!ids.insert(s.id).second)
        throw InputError(e.source, stage.grid_line, field + ".grid",
                         "two settings have the same id " + s.id + " (the grid repeats a setting)");
      out.settings.push_back(std::move(s));
    }
    ++index;
    // Odometer: the last axis varies fastest; a carry out of the first axis
    // (or no axes at all) ends the expansion.
    bool carry = true;
    for (size_t a = stage.grid.size(); a-- > 0 && carry;) {
      if (++pick[a] < stage.grid[a].values.size())
        carry = false;
      else
        pick[a] = 0;
    }
    if (carry) break;
  }
  if (out.settings.empty())
    throw InputError(e.source, stage.grid_line, field + ".grid",
                     "every setting is invalid, e.g. " + out.skipped.front().values + ": " +
                         out.skipped.front().reason);
  return out;
}

namespace {

// Where a config field is set for a stage: its grid axis, the stage entry,
// the defaults; the stage's line otherwise.
int FieldLine(const ExperimentStage& stage, const YAML::Node& stage_node,
              const YAML::Node& defaults, const std::string& key) {
  for (const auto& a : stage.grid)
    if (a.field == key) return a.line;
  if (int l = KeyLine(stage_node, key)) return l;
  if (int l = KeyLine(defaults, key)) return l;
  return stage.line;
}

void CheckNotBatchOwned(const YAML::Node& node, const std::string& source,
                        const std::string& prefix, bool init_policy_allowed) {
  if (!node || !node.IsMap()) return;
  const YAML::Node& n = node;
  if (prefix == "defaults" && n["name"])
    throw InputError(source, KeyLine(node, "name"), prefix + ".name",
                     "set by hrl batch for every run (<experiment>/<stage>/<setting>/seed<k>)");
  if (n["ars"] && n["ars"].IsMap() && n["ars"]["seed"])
    throw InputError(source, KeyLine(n["ars"], "seed"), prefix + ".ars.seed",
                     "set by hrl batch for every run from the seed lists (seeds, sweep_seeds)");
  if (!init_policy_allowed && n["init_policy"])
    throw InputError(source, KeyLine(node, "init_policy"), prefix + ".init_policy",
                     "set by hrl batch from init_from; give one or the other");
}

}  // namespace

Experiment ParseExperiment(const std::string& text, const std::string& source) {
  const YAML::Node root = LoadYamlString(text, source);
  if (!root || !root.IsMap())
    throw InputError(source, root ? LineOf(root) : 0, "(top level)",
                     "expected a mapping with experiment, defaults and stages");
  CheckRepeatedKeys(root, source, "");
  Experiment e;
  e.source = source;
  std::string results_dir;
  SelectionRule default_rule;
  YamlFields top(root, source, "");
  top.Field("experiment", &e.name);
  top.Field("description", &e.description);
  top.Field("results_dir", &results_dir);
  const YAML::Node seeds_node = top.Raw("seeds");
  const YAML::Node sweep_node = top.Raw("sweep_seeds");
  top.Section("select", [&](YamlFields& f) { VisitSelectionRule(f, &default_rule); });
  const YAML::Node defaults = top.Raw("defaults");
  const YAML::Node stages = top.Raw("stages");
  top.Finish();

  if (!root["experiment"])
    throw InputError(source, 1, "experiment", "required (the experiment's name)");
  if (!IsSafeName(e.name))
    throw InputError(source, KeyLine(root, "experiment"), "experiment",
                     "'" + e.name + "' must be a folder name: letters, digits, '_', '-', '.'");
  if (root["results_dir"] && results_dir.empty())
    throw InputError(source, KeyLine(root, "results_dir"), "results_dir", "must not be empty");
  e.results_dir = results_dir.empty() ? fs::path("results") / e.name : fs::path(results_dir);
  std::string err;
  if (!default_rule.IsValid(&err))
    throw InputError(source, KeyLine(root, "select"), "select." + err.substr(0, err.find(':')),
                     err.substr(err.find(':') + 2));
  const std::vector<uint64_t> default_seeds =
      seeds_node ? ReadSeeds(seeds_node, source, "seeds") : std::vector<uint64_t>{};
  const std::vector<uint64_t> default_sweep =
      sweep_node ? ReadSeeds(sweep_node, source, "sweep_seeds") : std::vector<uint64_t>{};

  if (defaults && !defaults.IsMap())
    throw InputError(source, LineOf(defaults), "defaults",
                     "expected a mapping of TrainingConfig fields");
  CheckConfigFields(defaults, source, "defaults");
  CheckNotBatchOwned(defaults, source, "defaults", true);

  if (!stages) throw InputError(source, 1, "stages", "required (a list of stages)");
  if (!stages.IsSequence() || stages.size() == 0)
    throw InputError(source, LineOf(stages), "stages", "expected a non-empty list of stages");

  std::vector<YAML::Node> stage_nodes;
  for (size_t i = 0; i < stages.size(); ++i) {
    const YAML::Node sn = stages[i];
    ExperimentStage st;
    st.index = static_cast<int>(i);
    st.line = LineOf(sn);
    const std::string field = StageField(st);
    if (!sn.IsMap())
      throw InputError(source, st.line, field, "expected a mapping (name, fields, ...)");
    st.select = default_rule;
    YamlFields f(sn, source, field);
    f.Field("name", &st.name);
    f.Field("description", &st.description);
    f.Field("init_from", &st.init_from);
    f.Field("inherit", &st.inherit);
    f.Field("inherit_from", &st.inherit_from);
    const YAML::Node grid = f.Raw("grid");
    f.Field("skip_invalid_settings", &st.skip_invalid_settings);
    const YAML::Node st_seeds = f.Raw("seeds");
    const YAML::Node st_sweep = f.Raw("sweep_seeds");
    f.Section("select", [&](YamlFields& s) { VisitSelectionRule(s, &st.select); });
    TrainingConfig scratch;
    VisitTrainingConfig(f, &scratch);  // the stage's config fields: known, typed
    f.Finish();

    if (!sn["name"]) throw InputError(source, st.line, field + ".name", "required");
    if (!IsSafeName(st.name))
      throw InputError(source, KeyLine(sn, "name"), field + ".name",
                       "'" + st.name + "' must be a folder name: letters, digits, '_', '-', '.'");
    for (const auto& other : e.stages)
      if (other.name == st.name)
        throw InputError(source, KeyLine(sn, "name"), field + ".name",
                         fmt::format("duplicate stage name '{}' (also stages[{}], line {})",
                                     st.name, other.index, other.line));
    if (!st.select.IsValid(&err))
      throw InputError(source, KeyLine(sn, "select"),
                       field + ".select." + err.substr(0, err.find(':')),
                       err.substr(err.find(':') + 2));
    CheckNotBatchOwned(sn, source, field, st.init_from.empty());
    if (!st.init_from.empty() && defaults && defaults.IsMap() && defaults["init_policy"])
      throw InputError(
          source, KeyLine(sn, "init_from"), field + ".init_from",
          fmt::format("would replace defaults.init_policy (line {}); give one or the other",
                      KeyLine(defaults, "init_policy")));
    if (sn["init_from"] && st.init_from.empty())
      throw InputError(source, KeyLine(sn, "init_from"), field + ".init_from", "must name a stage");
    if (sn["inherit_from"] && st.inherit_from.empty())
      throw InputError(source, KeyLine(sn, "inherit_from"), field + ".inherit_from",
                       "must name a stage");
    if (sn["inherit_from"] && !sn["inherit"])
      throw InputError(source, KeyLine(sn, "inherit_from"), field + ".inherit_from",
                       "needs inherit: [the fields to copy from its winner]");
    if (st.inherit_from.empty()) st.inherit_from = st.init_from;
    if (sn["inherit"] && st.inherit_from.empty())
      throw InputError(source, KeyLine(sn, "inherit"), field + ".inherit",
                       "needs init_from or inherit_from");
    if (!st.init_from.empty() && !sn["inherit"]) st.inherit = {"latent_dim", "low_level_bias"};
    for (const auto& h : st.inherit) {
      if (!IsConfigLeaf(h) || kBatchOwnedFields.count(h))
        throw InputError(source, KeyLine(sn, "inherit"), field + ".inherit",
                         "'" + h + "' is not a TrainingConfig field that can be inherited");
      if (AtPath(sn, h).IsDefined())
        throw InputError(source, KeyLine(sn, "inherit"), field + ".inherit",
                         "'" + h + "' is both inherited and set in the stage; drop one");
    }

    // Seeds.
    if (st_seeds) {
      st.seeds = ReadSeeds(st_seeds, source, field + ".seeds");
    } else if (!default_seeds.empty()) {
      st.seeds = default_seeds;
    } else {
      throw InputError(source, st.line, field + ".seeds",
                       "no seeds: give seeds here or at the top level");
    }
    st.sweep_seeds = st_sweep ? ReadSeeds(st_sweep, source, field + ".sweep_seeds")
                              : (!default_sweep.empty() ? default_sweep : st.seeds);

    // Grid.
    if (grid) {
      st.grid_line = KeyLine(sn, "grid");
      if (!grid.IsMap() || grid.size() == 0)
        throw InputError(source, st.grid_line, field + ".grid",
                         "expected a mapping of dotted config fields to lists of values");
      for (auto it = grid.begin(); it != grid.end(); ++it) {
        GridAxis axis;
        axis.field = it->first.Scalar();
        axis.line = LineOf(it->first);
        const std::string afield = field + ".grid." + axis.field;
        if (!IsConfigLeaf(axis.field))
          throw InputError(
              source, axis.line, afield,
              "not a TrainingConfig field (use dotted names such as ars.num_directions)");
        if (kBatchOwnedFields.count(axis.field))
          throw InputError(source, axis.line, afield,
                           "set by hrl batch for every run; cannot be a grid axis");
        if (std::find(st.inherit.begin(), st.inherit.end(), axis.field) != st.inherit.end())
          throw InputError(source, axis.line, afield,
                           "inherited from " + st.inherit_from + "; cannot be a grid axis");
        if (AtPath(sn, axis.field).IsDefined())
          throw InputError(source, axis.line, afield, "also set in the stage; drop one");
        const YAML::Node vals = it->second;
        if (vals.IsSequence()) {
          for (size_t j = 0; j < vals.size(); ++j) axis.values.push_back(vals[j]);
        } else if (vals.IsScalar()) {
          axis.values.push_back(vals);
        }
        if (axis.values.empty())
          throw InputError(source, axis.line, afield, "expected a non-empty list of values");
        std::set<std::string> seen;
        for (size_t j = 0; j < axis.values.size(); ++j) {
          const YAML::Node& v = axis.values[j];
          const std::string vfield = fmt::format("{}[{}]", afield, j);
          if (!seen.insert(NodeText(v)).second)
            throw InputError(source, LineOf(v), vfield,
                             "value " + NodeText(v) + " is listed twice");
          // The value's type, through the config's own reader.
          try {
            CheckConfigFields(DottedNode(axis.field, v), source, "");
          } catch (const InputError& ie) {
            throw InputError(source, LineOf(v), vfield, ie.problem());
          }
        }
        st.grid.push_back(std::move(axis));
      }
      // Bounded before any setting is built: a grid's size is the product of
      // its axes' lengths, and each setting is a config to build and check.
      double settings = 1;
      for (const GridAxis& a : st.grid) settings *= static_cast<double>(a.values.size());
      if (settings > kMaxStageSettings)
        throw InputError(source, st.grid_line, field + ".grid",
                         fmt::format("{} settings (the product of the axes' lengths); at most {}: make the "
                                     "grid smaller",
                                     CompactNumber(settings), kMaxStageSettings));
    }

    YAML::Node own(YAML::NodeType::Map);
    for (auto it = sn.begin(); it != sn.end(); ++it)
      if (!kStageKeys.count(it->first.Scalar())) own.force_insert(it->first, it->second);
    st.config_node.reset(Merge(defaults, own));
    stage_nodes.push_back(sn);
    e.stages.push_back(std::move(st));
  }

  // Dependencies (init_from, inherit_from): known stages, no cycles; order =
  // dependencies first, else file order.
  const int n = static_cast<int>(e.stages.size());
  std::vector<int> init_dep(n, -1), inherit_dep(n, -1);
  auto find_stage = [&](int i, const std::string& key, const std::string& name) {
    const ExperimentStage* d = e.Find(name);
    if (!d) {
      std::string names;
      for (const auto& s : e.stages) names += (names.empty() ? "" : ", ") + s.name;
      throw InputError(source, KeyLine(stage_nodes[i], key), StageField(e.stages[i]) + "." + key,
                       "unknown stage '" + name + "' (stages: " + names + ")");
    }
    return d->index;
  };
  for (int i = 0; i < n; ++i) {
    if (!e.stages[i].init_from.empty())
      init_dep[i] = find_stage(i, "init_from", e.stages[i].init_from);
    const YAML::Node& sn = stage_nodes[i];
    if (!e.stages[i].inherit_from.empty())
      inherit_dep[i] = find_stage(i, sn["inherit_from"] ? "inherit_from" : "init_from",
                                  e.stages[i].inherit_from);
  }
  auto deps = [&](int i) {
    std::vector<int> d;
    if (init_dep[i] >= 0) d.push_back(init_dep[i]);
    if (inherit_dep[i] >= 0 && inherit_dep[i] != init_dep[i]) d.push_back(inherit_dep[i]);
    return d;
  };
  {
    // Depth-first search; a stage met again on the current chain closes a cycle.
    std::vector<int> mark(n, 0);  // 0 new, 1 on the chain, 2 finished
    std::vector<int> chain;
    std::function<void(int)> visit = [&](int i) {
      mark[i] = 1;
      chain.push_back(i);
      for (int j : deps(i)) {
        if (mark[j] == 1) {
          std::string cycle;
          for (size_t k = std::find(chain.begin(), chain.end(), j) - chain.begin();
               k < chain.size(); ++k)
            cycle += e.stages[chain[k]].name + " -> ";
          const int at = chain.back();
          const std::string key = init_dep[at] == j ? "init_from" : "inherit_from";
          const YAML::Node& at_node = stage_nodes[at];
          throw InputError(source, KeyLine(at_node, at_node[key] ? key : "init_from"),
                           StageField(e.stages[at]) + "." + key,
                           "dependency cycle: " + cycle + e.stages[j].name);
        }
        if (mark[j] == 0) visit(j);
      }
      chain.pop_back();
      mark[i] = 2;
    };
    for (int i = 0; i < n; ++i)
      if (mark[i] == 0) visit(i);
  }
  std::vector<bool> placed(n, false);
  while (static_cast<int>(e.order.size()) < n)
    for (int i = 0; i < n; ++i) {
      if (placed[i]) continue;
      const auto d = deps(i);
      if (std::all_of(d.begin(), d.end(), [&](int j) { return placed[j]; })) {
        placed[i] = true;
        e.order.push_back(i);
        break;
      }
    }

  // Every config any stage could run: each stage's settings, for every setting
  // its inherit_from stage could select.
  std::vector<std::vector<StageSetting>> possible(n);
  std::map<std::string, bool> files_checked;
  for (int i : e.order) {
    const ExperimentStage& st = e.stages[i];
    const std::string field = StageField(st);
    // Pairs (low-level source setting, setting of this stage) that can occur.
    std::vector<std::pair<const StageSetting*, StageSetting>> pairs;
    if (inherit_dep[i] < 0) {
      for (StageSetting& s : ExpandSettings(e, st, nullptr).settings)
        pairs.emplace_back(nullptr, std::move(s));
    } else {
      for (const StageSetting& w : possible[inherit_dep[i]]) {
        for (StageSetting& s : ExpandSettings(e, st, &w.config).settings)
          pairs.emplace_back(&w, std::move(s));
        if (pairs.size() > static_cast<size_t>(kMaxStageSettings))
          throw InputError(source, st.line, field,
                           fmt::format("more than {} possible settings (its grid times the settings of {}); "
                                       "make the grids smaller",
                                       kMaxStageSettings, st.inherit_from));
      }
    }
    if (init_dep[i] >= 0) {
      // The low level comes from init_from's winner: its shape must fit. With
      // inherit_from = init_from, the setting came from that very winner;
      // otherwise any of init_from's settings may meet any of these.
      const ExperimentStage& d = e.stages[init_dep[i]];
      auto check = [&](const StageSetting& w, const StageSetting& s) {
        const TrainingConfig& a = s.config;
        const TrainingConfig& b = w.config;
        std::string why;
        if (a.method != b.method)
          why = fmt::format("method is {} here, {} there", a.method, b.method);
        else if (a.method == "latent" && a.latent_dim != b.latent_dim)
          why = fmt::format("latent_dim is {} here, {} there (inherit it)", a.latent_dim,
                            b.latent_dim);
        else if (a.low_level_bias != b.low_level_bias)
          why = "low_level_bias differs (inherit it)";
        else if (a.sim.control_period_s != b.sim.control_period_s)
          why = "sim.control_period_s differs";
        if (!why.empty())
          throw InputError(
              source, KeyLine(stage_nodes[i], "init_from"), field + ".init_from",
              fmt::format("the low level of {} (setting {}) cannot be reused by setting {}: {}",
                          d.name, w.id, s.id, why));
      };
      for (const auto& [w, s] : pairs) {
        if (inherit_dep[i] == init_dep[i]) {
          check(*w, s);
        } else {
          for (const StageSetting& x : possible[init_dep[i]]) check(x, s);
        }
      }
      // Every run needs the dependency's run with the same seed.
      const std::vector<uint64_t> have = WinnerSeeds(d);
      for (uint64_t s : WinnerSeeds(st))
        if (std::find(have.begin(), have.end(), s) == have.end())
          throw InputError(
              source, KeyLine(stage_nodes[i], "init_from"), field + ".init_from",
              fmt::format("seed {} has no run in {} (its seeds and sweep_seeds); each run starts "
                          "from the policy of the same seed",
                          s, d.name));
    }
    std::set<std::string> ids;
    for (auto& [w, s] : pairs)
      if (ids.insert(s.id).second) possible[i].push_back(std::move(s));
    // Selection among several settings needs evaluations.
    if (possible[i].size() > 1 || st.grid.size() > 0)
      for (const auto& s : possible[i])
        if (s.config.ars.eval_episodes < 1)
          throw InputError(
              source, st.grid_line ? st.grid_line : st.line, field + ".ars.eval_episodes",
              fmt::format(
                  "setting {}: selection by {} needs evaluations, but ars.eval_episodes is 0", s.id,
                  ToString(st.select.by)));
    // Files the runs read.
    for (const auto& s : possible[i]) {
      const TrainingConfig& c = s.config;
      if (c.task == "path" && !files_checked.count("path:" + c.path)) {
        files_checked["path:" + c.path] = true;
        try {
          LoadPathFile(c.path);
        } catch (const InputError& ie) {
          throw InputError(source, FieldLine(st, stage_nodes[i], defaults, "path"), field + ".path",
                           "path file: " + std::string(ie.what()));
        }
      }
      if (st.init_from.empty() && !c.init_policy.empty() &&
          !files_checked.count("policy:" + c.init_policy)) {
        files_checked["policy:" + c.init_policy] = true;
        try {
          LoadLowLevel(c.init_policy);
        } catch (const InputError& ie) {
          throw InputError(source, FieldLine(st, stage_nodes[i], defaults, "init_policy"),
                           field + ".init_policy", "policy file: " + std::string(ie.what()));
        }
      }
    }
  }
  return e;
}

Experiment LoadExperiment(const fs::path& file) {
  return ParseExperiment(ReadFileOrThrow(file), file.string());
}

}  // namespace hrlq
