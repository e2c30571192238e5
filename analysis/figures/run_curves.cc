#include "figures/run_curves.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "learn/learning_curve.h"
#include "learn/training_config.h"
#include "study/batch.h"
#include "task/path_io.h"

namespace hrlq::figures {
namespace fs = std::filesystem;

std::vector<RunSeries> LoadRunSeries(const std::vector<fs::path>& dirs, const std::vector<std::string>& labels) {
  if (!labels.empty() && labels.size() != dirs.size())
    throw InputError("--label", 0, "", fmt::format("{} labels for {} run folders", labels.size(), dirs.size()));
  std::vector<RunSeries> out;
  std::map<std::string, size_t> by_label;  // given labels only: their folders are seeds of one series
  for (size_t i = 0; i < dirs.size(); ++i) {
    const fs::path& dir = dirs[i];
    if (!IsRunFolder(dir)) throw InputError(dir.string(), 0, "", "not a run folder (no manifest.json and config.yaml)");
    const TrainingConfig c = LoadTrainingConfig((dir / "config.yaml").string());
    const LearningCurve curve = ReadLearningCurve(dir / "progress.csv");
    std::string group = TaskName(c.task);
    if (c.task == LearningTask::kPath) {
      group = fs::path(c.path).stem().string();
      if (fs::exists(c.path)) group = LoadPathFile(c.path)->name();
    }
    const bool labelled = !labels.empty();
    const std::string label = labelled ? labels[i] : BatchRunLabel(c.name);
    auto it = labelled ? by_label.find(label) : by_label.end();
    if (it == by_label.end()) {
      RunSeries s;
      s.runs.stage = label;
      s.runs.method = c.method;
      s.runs.group = group;
      s.runs.setting = "";
      s.runs.has_goal = c.task == LearningTask::kPath;
      s.path_file = c.task == LearningTask::kPath ? c.path : "";
      out.push_back(std::move(s));
      if (labelled) it = by_label.emplace(label, out.size() - 1).first;
    }
    RunSeries& s = labelled ? out[it->second] : out.back();
    auto refuse = [&](const std::string& why) {
      throw InputError(dir.string(), 0, "", fmt::format("label '{}': {} ({})", label, why, s.dirs.front().string()));
    };
    if (!s.dirs.empty()) {
      if (s.runs.group != group) refuse("another path than the label's first run");
      if (s.runs.method != c.method) refuse("another method than the label's first run");
      if (std::find(s.runs.seeds.begin(), s.runs.seeds.end(), c.ars.seed) != s.runs.seeds.end())
        refuse(fmt::format("seed {} twice", c.ars.seed));
    }
    s.runs.seeds.push_back(c.ars.seed);
    s.runs.curves.push_back(curve);
    s.dirs.push_back(dir);
  }
  // Unlabelled series that would read alike (two folders of one run name):
  // each with its folder.
  std::map<std::string, int> count;
  for (const RunSeries& s : out) ++count[s.runs.stage];
  for (RunSeries& s : out)
    if (count[s.runs.stage] > 1) s.runs.stage += " (" + s.dirs.front().string() + ")";
  return out;
}

std::vector<CurveSeries> CurvesOf(const std::vector<RunSeries>& series, const std::string& group) {
  std::vector<CurveSeries> out;
  for (const RunSeries& s : series) {
    if (s.runs.group != group) continue;
    CurveSeries c;
    c.method = MethodName(s.runs.method);
    c.stage = s.runs.stage;
    for (const CurvePoint& p : AggregateCurves(s.runs.curves, s.runs.has_goal)) {
      c.env_steps.push_back(p.env_steps);
      c.mean_return_m.push_back(p.mean_eval_return);
      c.se_return_m.push_back(std::isnan(p.se_eval_return) ? 0.0 : p.se_eval_return);  // one seed: no band
      c.n_seeds = std::max(c.n_seeds, p.n_seeds);
      c.held_at_goal.push_back(p.n_held_at_goal);
    }
    if (c.env_steps.empty())
      throw InputError(s.dirs.front().string(), 0, "progress.csv", "no finite evaluation to draw");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace hrlq::figures
