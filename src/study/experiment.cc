#include "study/experiment.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/csv.h"
#include "core/error.h"
#include "io/yaml_fields.h"
#include "io/yaml_tree.h"
#include "study/experiment_check.h"
#include "study/stage_graph.h"
#include "task/path_io.h"

namespace hrlq {
namespace fs = std::filesystem;

namespace {
// The metrics' names, once: for ToString, the parser and the YAML reader.
const std::vector<std::pair<std::string, SelectionMetric>>& MetricNames() {
  static const std::vector<std::pair<std::string, SelectionMetric>> names = {
      {"final_eval_return", SelectionMetric::kFinalEvalReturn},
      {"area_under_curve", SelectionMetric::kAreaUnderCurve},
      {"steps_to_success", SelectionMetric::kStepsToSuccess}};
  return names;
}
}  // namespace

std::string_view ToString(SelectionMetric m) {
  for (const auto& [name, metric] : MetricNames())
    if (metric == m) return name;
  return "?";
}

std::optional<SelectionMetric> SelectionMetricFromString(std::string_view s) {
  for (const auto& [name, metric] : MetricNames())
    if (name == s) return metric;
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
const std::set<std::string> kStageKeys = {"name", "description",           "init_from", "inherit",     "inherit_from",
                                          "grid", "skip_invalid_settings", "seeds",     "sweep_seeds", "select"};
// Config fields hrl batch sets for every run.
const std::set<std::string> kBatchOwnedFields = {"name", "ars.seed", "init_policy"};
// Fields whose values are part of every setting id (SettingId).
const std::set<std::string> kIdFields = {"ars.num_directions", "ars.top_directions", "ars.use_top_directions",
                                         "ars.step_size",      "ars.noise_std",      "latent_dim"};

int LineOf(const YAML::Node& n) { return n.Mark().line + 1; }

bool IsSafeName(const std::string& s) { return IsFolderName(s); }

// Whether `dotted` names a leaf of the TrainingConfig YAML (e.g. "ars.step_size").
bool IsConfigLeaf(const std::string& dotted) {
  // With the optional sections present, so that their fields count.
  // Both generators' pmtg fields count (a pmtg section names its generator).
  static const std::vector<YAML::Node> defaults = [] {
    std::vector<YAML::Node> all;
    for (const PmtgOptions& p : {PmtgOptions::TgSimpleDefaults(), PmtgOptions::PerLegDefaults()}) {
      TrainingConfig c;
      c.pmtg = p;
      c.high_level_init_std = 1;
      c.low_level_command_init_std = 1;
      c.stop_at_goal = true;
      c.high_level_input = HighLevelInput::kPathFrame;
      all.push_back(TrainingConfigToYaml(c));
    }
    return all;
  }();
  if (dotted == "pmtg.generator") return true;
  for (const YAML::Node& d : defaults) {
    const YAML::Node n = AtPath(d, dotted);
    if (n.IsDefined() && !n.IsMap()) return true;
  }
  return false;
}

std::vector<uint64_t> ReadSeeds(const YAML::Node& n, const std::string& source, const std::string& field) {
  std::vector<uint64_t> seeds;
  auto one = [&](const YAML::Node& x, const std::string& where) {
    unsigned long long v = 0;
    if (!x.IsScalar() || x.Scalar().empty() || x.Scalar()[0] == '-' || !YAML::convert<unsigned long long>::decode(x, v))
      throw InputError(source, LineOf(x), where, "expected a non-negative integer seed, got '" + NodeText(x) + "'");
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

void VisitSelectionRule(YamlFields& f, SelectionRule* r) {
  f.Enum("by", &r->by, MetricNames());
  f.Field("last_evals", &r->last_evals);
}

// Parses a config node strictly (fields and types only, no cross-field
// validation); throws InputError with `prefix` on the field path.
void CheckConfigFields(const YAML::Node& node, const std::string& source, const std::string& prefix) {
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
  if (c.method == PolicyMethod::kLatent) id += fmt::format("_k{}", c.latent_dim);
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

fs::path RunDir(const fs::path& results_dir, const std::string& stage, const std::string& setting_id, uint64_t seed) {
  fs::path dir = results_dir / stage / setting_id / fmt::format("seed{}", seed);
  // Before anything trains: a run folder the file system cannot hold.
  if (std::string why; !IsOutputPath(dir.string(), &why))
    throw InputError(results_dir.string(), 0, "",
                     fmt::format("run folder {}/{}/seed{}: {}", stage, setting_id, seed, why));
  return dir;
}

std::vector<uint64_t> WinnerSeeds(const ExperimentStage& stage) {
  std::vector<uint64_t> out = stage.sweep_seeds;
  for (uint64_t s : stage.seeds)
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  return out;
}

std::string InitPolicyForSeed(const std::string& init_policy, uint64_t seed) {
  static const std::string kPattern = "{seed}";
  std::string out = init_policy;
  for (size_t at = out.find(kPattern); at != std::string::npos; at = out.find(kPattern, at)) {
    const std::string k = std::to_string(seed);
    out.replace(at, kPattern.size(), k);
    at += k.size();
  }
  return out;
}

TrainingConfig RunConfig(const Experiment& e, const ExperimentStage& stage, const StageSetting& setting, uint64_t seed,
                         const fs::path& results_dir, const std::string& dependency_setting_id) {
  TrainingConfig c = setting.config;
  c.name = fmt::format("{}/{}/{}/seed{}", e.name, stage.name, setting.id, seed);
  c.ars.seed = seed;
  if (!stage.init_from.empty()) {
    HRLQ_CHECK(!dependency_setting_id.empty(), "RunConfig: a stage with init_from needs the dependency's setting");
    c.init_policy = (RunDir(results_dir, stage.init_from, dependency_setting_id, seed) / "policy.json").string();
  } else {
    c.init_policy = InitPolicyForSeed(c.init_policy, seed);
  }
  return c;
}

StageSettings ExpandSettings(const Experiment& e, const ExperimentStage& stage, const TrainingConfig* inherit_winner) {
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
    node.reset(Merge(node, DottedNode("init_policy", YAML::Node("(final policy of stage " + stage.init_from + ")"))));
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
    throw InputError(
        e.source, stage.grid_line, field + ".grid",
        "every setting is invalid, e.g. " + out.skipped.front().values + ": " + out.skipped.front().reason);
  return out;
}

namespace {

void CheckNotBatchOwned(const YAML::Node& node, const std::string& source, const std::string& prefix,
                        bool init_policy_allowed) {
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

// A stage's grid: each axis a TrainingConfig leaf that the stage neither
// sets nor inherits, each value typed by the config's own reader, and the
// product of the axes' lengths bounded.
void ParseGrid(const YAML::Node& grid, const YAML::Node& sn, const std::string& source, const std::string& field,
               ExperimentStage* stage) {
  ExperimentStage& st = *stage;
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
      throw InputError(source, axis.line, afield,
                       "not a TrainingConfig field (use dotted names such as ars.num_directions)");
    if (kBatchOwnedFields.count(axis.field))
      throw InputError(source, axis.line, afield, "set by hrl batch for every run; cannot be a grid axis");
    if (std::find(st.inherit.begin(), st.inherit.end(), axis.field) != st.inherit.end())
      throw InputError(source, axis.line, afield, "inherited from " + st.inherit_from + "; cannot be a grid axis");
    if (AtPath(sn, axis.field).IsDefined())
      throw InputError(source, axis.line, afield, "also set in the stage; drop one");
    const YAML::Node vals = it->second;
    if (vals.IsSequence()) {
      for (size_t j = 0; j < vals.size(); ++j) axis.values.push_back(vals[j]);
    } else if (vals.IsScalar()) {
      axis.values.push_back(vals);
    }
    if (axis.values.empty()) throw InputError(source, axis.line, afield, "expected a non-empty list of values");
    std::set<std::string> seen;
    for (size_t j = 0; j < axis.values.size(); ++j) {
      const YAML::Node& v = axis.values[j];
      const std::string vfield = fmt::format("{}[{}]", afield, j);
      if (!seen.insert(NodeText(v)).second)
        throw InputError(source, LineOf(v), vfield, "value " + NodeText(v) + " is listed twice");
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

// What the top level gives every stage.
struct StageDefaults {
  SelectionRule rule;
  std::vector<uint64_t> seeds, sweep_seeds;
  YAML::Node defaults;  // the defaults mapping (may be null)
};

// One stage of the list: its own fields, checked against the stages before
// it (names), with its config node (the defaults overlaid with its fields).
ExperimentStage ParseStage(const YAML::Node& sn, int index, const std::string& source, const StageDefaults& top,
                           const std::vector<ExperimentStage>& earlier) {
  const YAML::Node& defaults = top.defaults;
  std::string err;
  ExperimentStage st;
  st.index = index;
  st.line = LineOf(sn);
  const std::string field = StageField(st);
  if (!sn.IsMap()) throw InputError(source, st.line, field, "expected a mapping (name, fields, ...)");
  st.select = top.rule;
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
  for (const auto& other : earlier)
    if (other.name == st.name)
      throw InputError(
          source, KeyLine(sn, "name"), field + ".name",
          fmt::format("duplicate stage name '{}' (also stages[{}], line {})", st.name, other.index, other.line));
  if (!st.select.IsValid(&err)) throw FieldError(source, KeyLine(sn, "select"), err, field + ".select.");
  CheckNotBatchOwned(sn, source, field, st.init_from.empty());
  if (!st.init_from.empty() && defaults && defaults.IsMap() && defaults["init_policy"])
    throw InputError(source, KeyLine(sn, "init_from"), field + ".init_from",
                     fmt::format("would replace defaults.init_policy (line {}); give one or the other",
                                 KeyLine(defaults, "init_policy")));
  if (sn["init_from"] && st.init_from.empty())
    throw InputError(source, KeyLine(sn, "init_from"), field + ".init_from", "must name a stage");
  if (sn["inherit_from"] && st.inherit_from.empty())
    throw InputError(source, KeyLine(sn, "inherit_from"), field + ".inherit_from", "must name a stage");
  if (sn["inherit_from"] && !sn["inherit"])
    throw InputError(source, KeyLine(sn, "inherit_from"), field + ".inherit_from",
                     "needs inherit: [the fields to copy from its winner]");
  if (st.inherit_from.empty()) st.inherit_from = st.init_from;
  if (sn["inherit"] && st.inherit_from.empty())
    throw InputError(source, KeyLine(sn, "inherit"), field + ".inherit", "needs init_from or inherit_from");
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
  } else if (!top.seeds.empty()) {
    st.seeds = top.seeds;
  } else {
    throw InputError(source, st.line, field + ".seeds", "no seeds: give seeds here or at the top level");
  }
  st.sweep_seeds = st_sweep ? ReadSeeds(st_sweep, source, field + ".sweep_seeds")
                            : (!top.sweep_seeds.empty() ? top.sweep_seeds : st.seeds);

  if (grid) ParseGrid(grid, sn, source, field, &st);

  YAML::Node own(YAML::NodeType::Map);
  for (auto it = sn.begin(); it != sn.end(); ++it)
    if (!kStageKeys.count(it->first.Scalar())) own.force_insert(it->first, it->second);
  st.config_node.reset(Merge(defaults, own));
  return st;
}

}  // namespace

Experiment ParseExperiment(const std::string& text, const std::string& source) {
  const YAML::Node root = LoadYamlString(text, source);  // refuses repeated keys anywhere
  if (!root || !root.IsMap())
    throw InputError(source, root ? LineOf(root) : 0, "(top level)",
                     "expected a mapping with experiment, defaults and stages");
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

  if (!root["experiment"]) throw InputError(source, 1, "experiment", "required (the experiment's name)");
  if (!IsSafeName(e.name))
    throw InputError(source, KeyLine(root, "experiment"), "experiment",
                     "'" + e.name + "' must be a folder name: letters, digits, '_', '-', '.'");
  if (root["results_dir"] && results_dir.empty())
    throw InputError(source, KeyLine(root, "results_dir"), "results_dir", "must not be empty");
  e.results_dir = results_dir.empty() ? fs::path("results") / e.name : fs::path(results_dir);
  std::string err;
  if (!default_rule.IsValid(&err)) throw FieldError(source, KeyLine(root, "select"), err, "select.");
  const std::vector<uint64_t> default_seeds =
      seeds_node ? ReadSeeds(seeds_node, source, "seeds") : std::vector<uint64_t>{};
  const std::vector<uint64_t> default_sweep =
      sweep_node ? ReadSeeds(sweep_node, source, "sweep_seeds") : std::vector<uint64_t>{};

  if (defaults && !defaults.IsMap())
    throw InputError(source, LineOf(defaults), "defaults", "expected a mapping of TrainingConfig fields");
  CheckConfigFields(defaults, source, "defaults");
  CheckNotBatchOwned(defaults, source, "defaults", true);

  if (!stages) throw InputError(source, 1, "stages", "required (a list of stages)");
  if (!stages.IsSequence() || stages.size() == 0)
    throw InputError(source, LineOf(stages), "stages", "expected a non-empty list of stages");

  const StageDefaults top_defaults{default_rule, default_seeds, default_sweep, defaults};
  std::vector<YAML::Node> stage_nodes;
  for (size_t i = 0; i < stages.size(); ++i) {
    e.stages.push_back(ParseStage(stages[i], static_cast<int>(i), source, top_defaults, e.stages));
    stage_nodes.push_back(stages[i]);
  }

  // Dependencies (init_from, inherit_from): known stages, no cycles; order =
  // dependencies first, else file order.
  const int n = static_cast<int>(e.stages.size());
  std::vector<StageEdges> edges;
  for (int i = 0; i < n; ++i) {
    const ExperimentStage& st = e.stages[i];
    edges.push_back({st.name, StageField(st), st.init_from, st.inherit_from,
                     KeyLine(stage_nodes[i], "inherit_from") > 0, KeyLine(stage_nodes[i], "init_from"),
                     KeyLine(stage_nodes[i], "inherit_from")});
  }
  const StageGraph graph = BuildStageGraph(edges, source);
  e.order = graph.order;
  for (int i = 0; i < n; ++i) {
    e.stages[i].init_dep = graph.init_dep[i];
    e.stages[i].inherit_dep = graph.inherit_dep[i];
  }

  CheckStageRuns(e, stage_nodes, defaults);
  return e;
}

Experiment LoadExperiment(const fs::path& file) {
  return ParseExperiment(ReadFileOrThrow(file, InputKind::kConfig), file.string());
}

}  // namespace hrlq
