#include "figures/figure_inputs.h"

#include <map>

#include "control/policy_io.h"
#include "core/error.h"
#include "sim/minitaur_sim.h"

namespace hrlq::figures {

namespace fs = std::filesystem;

std::string LabelFor(const fs::path& file) {
  const std::string name = file.filename().string();
  if ((name == "eval_trajectory.csv" || name == "policy.json") && file.has_parent_path())
    return fs::absolute(file).parent_path().filename().string();
  return file.stem().string();
}

void MakeLabelsUnique(const std::vector<LabelledTrajectory*>& items) {
  // The folders of each item's source, nearest first (a run folder's file:
  // from the run folder's parent on; its label already names the run folder).
  auto parents = [](const LabelledTrajectory& t) {
    std::vector<std::string> out;
    fs::path p = fs::absolute(t.source).parent_path();
    const std::string name = fs::path(t.source).filename().string();
    if ((name == "eval_trajectory.csv" || name == "policy.json") && p.has_parent_path()) p = p.parent_path();
    for (; p.has_relative_path() && out.size() < 8; p = p.parent_path()) out.push_back(p.filename().string());
    return out;
  };
  for (size_t depth = 0; depth < 8; ++depth) {
    std::map<std::string, int> count;
    for (const auto* t : items) ++count[t->label];
    bool changed = false;
    for (auto* t : items) {
      if (count[t->label] < 2) continue;
      const std::vector<std::string> up = parents(*t);
      if (depth < up.size()) {
        t->label = up[depth] + "/" + t->label;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

LabelledTrajectory LoadTrajectoryItem(const std::string& item, const std::shared_ptr<const Path>& path, uint64_t seed) {
  fs::path p(item);
  if (fs::is_directory(p)) {
    if (!fs::exists(p / "eval_trajectory.csv"))
      throw InputError(item, 0, "", "run folder without eval_trajectory.csv (is the run finished?)");
    p /= "eval_trajectory.csv";
  }
  if (!fs::exists(p)) throw InputError(item, 0, "", "no such file or run folder");
  LabelledTrajectory out;
  out.label = LabelFor(p);
  out.source = p.string();
  if (p.extension() == ".json") {
    const HierarchicalPolicy policy = LoadPolicy(p);
    const SimOptions options = SimOptions::Preset("default");
    MinitaurSim sim(RobotModel::Create(options.model), options);
    RolloutOptions ro;
    ro.record_trajectory = true;
    ro.noise_seed = seed;
    const RolloutResult r = RunPathEpisode(policy, policy.normalisation(), path, sim, ro);
    out.trajectory.source = p.string();
    out.trajectory.command_dim = policy.spec().CommandDim();
    out.trajectory.has_joint_angles = true;
    out.trajectory.samples = r.trajectory;
    return out;
  }
  out.trajectory = ReadTrajectoryCsv(p);
  return out;
}

}  // namespace hrlq::figures
