#include "io/sim_config.h"

#include <map>
#include <mutex>

#include "sim/robot_description.h"

namespace hrlq {
namespace {
// A config's urdf_file is read when the config is, so that an error names
// the config and its field as well as the URDF. Each file is parsed once per
// process (an experiment reads one config per setting).
void CheckUrdfFile(const YAML::Node& node, const SimOptions& o, const std::string& source) {
  if (o.model.urdf_file.empty()) return;
  static std::mutex mutex;
  static std::map<std::pair<std::string, int>, std::string> checked;  // file, inertia -> error
  std::string error;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto key = std::make_pair(o.model.urdf_file, static_cast<int>(o.model.inertia));
    auto it = checked.find(key);
    if (it == checked.end()) {
      try {
        LoadMinitaurDescription(o.model.urdf_file, o.model.inertia);
      } catch (const InputError& e) {
        error = e.what();
      }
      it = checked.emplace(key, error).first;
    }
    error = it->second;
  }
  if (error.empty()) return;
  int line = 0;
  if (node && node.IsMap() && node["model"] && node["model"].IsMap() && node["model"]["urdf_file"])
    line = node["model"]["urdf_file"].Mark().line + 1;
  throw InputError(source, line, "model.urdf_file", "URDF " + error);
}
}  // namespace

SimOptions SimOptionsFromYaml(const YAML::Node& node, const std::string& source) {
  SimOptions o;
  if (node && node.IsMap() && node["preset"]) {
    const YAML::Node p = node["preset"];
    if (!p.IsScalar()) throw InputError(source, p.Mark().line + 1, "preset", "expected a preset name");
    try {
      o = SimOptions::Preset(p.Scalar());
    } catch (const InputError& e) {
      throw InputError(source, p.Mark().line + 1, "preset", e.problem());
    }
  }
  YamlFields f(node, source, "");
  std::string preset;
  f.Field("preset", &preset);
  VisitSimOptions(f, &o);
  f.Finish();
  std::string err;
  if (!o.IsValid(&err)) {
    throw InputError(source, 0, "", err);
  }
  CheckUrdfFile(node, o, source);
  return o;
}

SimOptions LoadSimOptions(const std::string& path) { return SimOptionsFromYaml(LoadYamlFile(path), path); }

YAML::Node SimOptionsToYaml(const SimOptions& o) {
  return WriteYamlFields(o, [](YamlFields& f, SimOptions* v) { VisitSimOptions(f, v); });
}

}  // namespace hrlq
