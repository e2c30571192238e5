// hrl figure: figures from run folders, trajectory CSVs, policies and an
// experiment's aggregates. Thin: flags -> figures library -> files.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/flag_checks.h"
#include "control/policy_io.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "figures/expert_figure.h"
#include "figures/figure_inputs.h"
#include "figures/learning_curves.h"
#include "figures/path_figure.h"
#include "figures/repertoire_figure.h"
#include "figures/run_curves.h"
#include "figures/timeline.h"
#include "learn/training_config.h"
#include "plot/figure.h"
#include "task/path_io.h"
#include "task/turn_demand.h"

namespace hrlq::cli {
namespace {

namespace fs = std::filesystem;

void AddOutputOptions(CLI::App* sub, std::vector<std::string>& outs, int& width, int& height) {
  sub->add_option("--out", outs, "figure file(s): .png, .pdf or .svg (repeat for several formats)")
      ->required()
      ->check(hrlq::cli::OutputFileCheck());
  sub->add_option("--width", width, "width, px (PDF/SVG: pt)")->check(CLI::Range(64, 8000));
  sub->add_option("--height", height, "height, px (PDF/SVG: pt)")->check(CLI::Range(64, 8000));
}

void Save(const plot::Figure& f, const std::vector<std::string>& outs) {
  plot::SaveFigureFiles(f, std::vector<std::filesystem::path>(outs.begin(), outs.end()));
  for (const std::string& o : outs) fmt::print("wrote {}\n", o);
}

// "paths/path1.yaml=a.csv,b.csv" -> ("paths/path1.yaml", {"a.csv", "b.csv"});
// a bare "paths/path1.yaml" -> the path alone.
std::pair<std::string, std::vector<std::string>> SplitPanel(const std::string& spec) {
  const size_t eq = spec.find('=');
  if (eq == std::string::npos && !spec.empty()) return {spec, {}};
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw InputError("--panel", 0, "", fmt::format("'{}' is not PATH_FILE[=ITEM[,ITEM...]]", spec));
  std::vector<std::string> items;
  std::string rest = spec.substr(eq + 1);
  size_t start = 0;
  while (start <= rest.size()) {
    const size_t comma = rest.find(',', start);
    const std::string item = rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw InputError("--panel", 0, "", fmt::format("'{}' has an empty item", spec));
    items.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return {spec.substr(0, eq), items};
}

void RegisterFigurePath(CLI::App* figure) {
  auto* sub = figure->add_subcommand(
      "path", "Top-down rollouts on paths: region, centreline, start, goal, trajectories, high-level decisions");
  struct Args {
    std::vector<std::string> panels, labels, outs;
    std::string title, legend = "best";
    uint64_t seed = 0;
    int width = 0, height = 0;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--legend", a->legend,
                  "best (the emptiest corner) | outside (right of each panel) | below (under each panel) | none")
      ->check(CLI::IsMember({"best", "outside", "below", "none"}));
  sub->add_option("--panel", a->panels,
                  "PATH_FILE[=ITEM[,ITEM...]]: one panel per path (the path alone without items); an item is a "
                  "trajectory CSV, a run folder (its eval_trajectory.csv) or a policy file run on the path (repeat "
                  "for side-by-side panels)")
      ->required();
  sub->add_option("--label", a->labels, "legend labels, in item order over all panels (default: seed<k> or file stem)");
  sub->add_option("--seed", a->seed, "sensor-noise seed of the episodes run from policy files")
      ->check(hrlq::cli::SeedValue());
  sub->add_option("--title", a->title, "figure title");
  AddOutputOptions(sub, a->outs, a->width, a->height);
  AddRunner(sub, [a] {
    plot::Figure f;
    f.title = a->title;
    f.cols = static_cast<int>(a->panels.size());
    f.width_px = a->width > 0 ? a->width : 560 * f.cols;
    f.height_px = a->height > 0 ? a->height : 480;
    // Every item first, so that default labels can be made unique.
    std::vector<std::shared_ptr<const Path>> paths;
    std::vector<std::vector<figures::LabelledTrajectory>> loaded;
    std::vector<figures::LabelledTrajectory*> all;
    for (const std::string& spec : a->panels) {
      const auto [path_file, items] = SplitPanel(spec);
      paths.push_back(LoadPathFile(path_file));
      loaded.emplace_back();
      for (const std::string& item : items)
        loaded.back().push_back(figures::LoadTrajectoryItem(item, paths.back(), a->seed));
    }
    for (auto& panel : loaded)
      for (auto& t : panel) all.push_back(&t);
    if (!a->labels.empty() && a->labels.size() != all.size())
      throw InputError("--label", 0, "", fmt::format("{} labels for {} items", a->labels.size(), all.size()));
    figures::MakeLabelsUnique(all);
    size_t label_index = 0;
    for (size_t k = 0; k < a->panels.size(); ++k) {
      const auto& path = paths[k];
      std::vector<figures::RolloutTrace> traces;
      for (const auto& t : loaded[k]) {
        const std::string label = label_index < a->labels.size() ? a->labels[label_index] : t.label;
        ++label_index;
        traces.push_back(figures::TraceFromTrajectory(t.trajectory, label));
      }
      figures::PathPanelOptions po;
      po.legend = a->legend == "outside" ? plot::LegendPosition::kOutsideRight
                  : a->legend == "below" ? plot::LegendPosition::kBelow
                  : a->legend == "none"  ? plot::LegendPosition::kNone
                                         : plot::LegendPosition::kBest;
      f.panels.push_back(figures::PathPanel(*path, traces, po));
    }
    Save(f, a->outs);
    return 0;
  });
}

// curves_<group>.csv files of an experiment folder, in name order.
std::vector<std::string> CurveGroups(const fs::path& dir) {
  std::vector<std::string> groups;
  if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "", "not a folder");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("curves_") && name.ends_with(".csv")) groups.push_back(name.substr(7, name.size() - 11));
  }
  std::sort(groups.begin(), groups.end());
  return groups;
}

// The goal line of a panel: from the path file the runs' config records,
// else <paths_dir>/<group>.yaml; said on stderr when neither can be read.
std::optional<double> GoalLine(const std::string& group, const std::vector<std::string>& recorded,
                               const std::string& recorded_in, const std::string& paths_dir) {
  for (const std::string& file : recorded)
    if (!file.empty() && fs::exists(file)) return figures::GoalReturnM(*LoadPathFile(file));
  const fs::path fallback = fs::path(paths_dir) / (group + ".yaml");
  if (fs::exists(fallback)) return figures::GoalReturnM(*LoadPathFile(fallback.string()));
  spdlog::warn(
      "no goal line on panel {}: its path file {} is not found{} nor {}; run from the folder the runs were "
      "trained in, or give --paths-dir",
      group, recorded.empty() ? std::string("(not recorded)") : recorded.front(),
      recorded_in.empty() ? std::string() : " (recorded in " + recorded_in + ")", fallback.string());
  return std::nullopt;
}

// The path files recorded by the runs of a batch experiment's stages (their
// config.yaml), for the goal line of a curves_<group>.csv panel.
std::vector<std::string> RecordedPaths(const fs::path& results, const std::vector<figures::CurveSeries>& series,
                                       std::string* recorded_in) {
  std::vector<std::string> out;
  for (const auto& s : series) {
    const fs::path stage = results / s.stage;
    if (!fs::is_directory(stage)) continue;
    for (const fs::path& run : figures::RunFoldersIn(stage)) {
      const TrainingConfig c = LoadTrainingConfig((run / "config.yaml").string());
      if (c.task != LearningTask::kPath) break;
      out.push_back(c.path);
      if (recorded_in->empty()) *recorded_in = (run / "config.yaml").string();
      break;
    }
  }
  return out;
}

void RegisterFigureCurves(CLI::App* figure) {
  auto* sub = figure->add_subcommand(
      "curves",
      "Learning curves of an experiment (--results) or of run folders (--run): one panel per path, mean over seeds "
      "with a standard-error band");
  struct Args {
    std::string results, paths_dir = "paths", title;
    std::vector<std::string> groups, outs, runs, labels;
    int width = 0, height = 0;
  };
  auto a = std::make_shared<Args>();
  auto* results = sub->add_option("--results", a->results,
                                  "experiment folder holding curves_<path>.csv (hrl batch), or a folder of run "
                                  "folders (hrl train's results/train: each run a series)");
  auto* runs = sub->add_option("--run", a->runs,
                               "a run folder (hrl train or one run of hrl batch); repeat for several, on one or "
                               "several paths");
  results->excludes(runs);
  sub->add_option("--label", a->labels,
                  "with --run: a legend label per run, in order; runs given one label are seeds of one series "
                  "(mean and standard error)");
  sub->add_option("--group", a->groups, "the paths (or tasks) to draw, one panel each (default: every path)");
  sub->add_option("--paths-dir", a->paths_dir,
                  "folder of <path>.yaml, for the goal return line when the runs' recorded path file is not found");
  sub->add_option("--title", a->title, "figure title");
  AddOutputOptions(sub, a->outs, a->width, a->height);
  AddRunner(sub, [a] {
    if (a->results.empty() && a->runs.empty())
      throw InputError("--results", 0, "", "give --results (an experiment folder) or --run (run folders)");
    if (!a->labels.empty() && a->runs.empty())
      throw InputError("--label", 0, "", "labels name --run folders (an experiment's stages are labelled by name)");
    // Run folders: given, or a folder of them without an experiment's curves.
    std::vector<fs::path> run_dirs(a->runs.begin(), a->runs.end());
    if (!a->results.empty() && CurveGroups(a->results).empty() && !fs::exists(fs::path(a->results) / "summary.csv")) {
      try {
        run_dirs = figures::RunFoldersIn(a->results);
      } catch (const InputError&) {
        // With --group, the missing curves_<group>.csv is named below.
        if (a->groups.empty())
          throw InputError(a->results, 0, "",
                           "no curves_<path>.csv here (written by hrl batch when stages finish), and no run folders");
      }
    }
    std::vector<figures::RunSeries> series;
    std::vector<std::string> groups = a->groups;
    if (!run_dirs.empty()) {
      series = figures::LoadRunSeries(run_dirs, a->labels);
      if (groups.empty())
        for (const auto& s : series)
          if (std::find(groups.begin(), groups.end(), s.runs.group) == groups.end()) groups.push_back(s.runs.group);
    } else if (groups.empty()) {
      for (const std::string& g : CurveGroups(a->results))
        if (g != "expert_pretrain") groups.push_back(g);
      if (groups.empty())
        throw InputError(a->results, 0, "", "no curves_<path>.csv here (written by hrl batch when stages finish)");
    }
    plot::Figure f;
    f.title = a->title;
    f.cols = static_cast<int>(groups.size());
    f.width_px = a->width > 0 ? a->width : 520 * f.cols;
    f.height_px = a->height > 0 ? a->height : 420;
    for (const std::string& g : groups) {
      std::vector<figures::CurveSeries> curves;
      std::vector<std::string> recorded;
      std::string recorded_in;
      bool has_goal = g != "expert_pretrain";
      if (!run_dirs.empty()) {
        curves = figures::CurvesOf(series, g);
        if (curves.empty()) throw InputError("--group", 0, "", "no run on " + g);
        for (const auto& s : series)
          if (s.runs.group == g) {
            recorded.push_back(s.path_file);
            if (recorded_in.empty()) recorded_in = (s.dirs.front() / "config.yaml").string();
            has_goal = s.runs.has_goal;
          }
      } else {
        const fs::path file = fs::path(a->results) / ("curves_" + g + ".csv");
        if (!fs::exists(file)) throw InputError(file.string(), 0, "", "missing: no learning curves for " + g);
        curves = figures::ReadCurvesCsv(file);
        if (has_goal) recorded = RecordedPaths(a->results, curves, &recorded_in);
      }
      figures::CurvePanelOptions o;
      o.title = g;
      if (has_goal) o.goal_return_m = GoalLine(g, recorded, recorded_in, a->paths_dir);
      f.panels.push_back(figures::LearningCurvePanel(curves, o));
      // A path's return is metres along it; the pre-training's is its reward.
      if (!has_goal)
        f.panels.back().y_label = "eval return (steering reward)";
      else if (!o.goal_return_m)
        f.panels.back().y_label = "eval return";
    }
    Save(f, a->outs);
    return 0;
  });
}

void RegisterFigureTimeline(CLI::App* figure) {
  auto* sub = figure->add_subcommand(
      "timeline", "High-level decisions against time next to the path's curvature; claim 4's rank correlation");
  struct Args {
    std::string path, csv, title;
    std::vector<std::string> items, outs;
    uint64_t seed = 0;
    int width = 0, height = 0;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--path", a->path, "path file (YAML) the rollouts ran on")->required();
  sub->add_option("--item", a->items,
                  "a trajectory CSV, run folder or latent policy file; repeat for several seeds (the figure shows "
                  "the first, the CSV every one)")
      ->required();
  sub->add_option("--seed", a->seed, "sensor-noise seed of the episodes run from policy files")
      ->check(hrlq::cli::SeedValue());
  sub->add_option("--csv", a->csv, "claim-4 CSV: per item the decisions and the rank correlation");
  sub->add_option("--title", a->title, "figure title (default: the first item's label)");
  AddOutputOptions(sub, a->outs, a->width, a->height);
  AddRunner(sub, [a] {
    const auto path = LoadPathFile(a->path);
    std::vector<figures::LabelledTrajectory> items;
    std::vector<std::vector<figures::DecisionSpan>> spans;
    for (const std::string& item : a->items) {
      items.push_back(figures::LoadTrajectoryItem(item, path, a->seed));
      spans.push_back(figures::DecisionSpans(items.back().trajectory, *path));  // refuses no decisions
    }
    plot::Figure f = figures::TimelineFigure(items[0].trajectory, *path,
                                             a->title.empty() ? items[0].label + " on " + path->name() : a->title);
    if (a->width > 0) f.width_px = a->width;
    if (a->height > 0) f.height_px = a->height;
    std::string csv = "label,source,decisions,mean_duration_steps,duration_curvature_rho\n";
    std::vector<double> rhos;
    for (size_t i = 0; i < items.size(); ++i) {
      const double rho = figures::DurationCurvatureRho(spans[i]);
      double mean_d = 0;
      for (const auto& s : spans[i]) mean_d += static_cast<double>(s.duration_steps) / spans[i].size();
      csv += fmt::format("{},{},{},{},{}\n", items[i].label, items[i].source, spans[i].size(), FormatDouble(mean_d),
                         std::isnan(rho) ? std::string("NaN") : FormatDouble(rho));
      fmt::print("{}: {} decisions, mean duration {:.0f} steps, rank correlation duration-curvature {:+.3f}\n",
                 items[i].label, spans[i].size(), mean_d, rho);
      if (!std::isnan(rho)) rhos.push_back(rho);
    }
    if (rhos.size() > 1) {
      double m = 0, ss = 0;
      for (double r : rhos) m += r / rhos.size();
      for (double r : rhos) ss += (r - m) * (r - m);
      fmt::print(
          "over {} rollouts: rho {:+.3f} ± {:.3f} (mean ± std; negative: longer durations on straighter stretches)\n",
          rhos.size(), m, std::sqrt(ss / (rhos.size() - 1)));
    }
    Save(f, a->outs);
    if (!a->csv.empty()) {
      WriteFileAtomic(a->csv, csv);
      fmt::print("wrote {}\n", a->csv);
    }
    return 0;
  });
}

void RegisterFigureExpert(CLI::App* figure) {
  auto* sub = figure->add_subcommand(
      "expert", "The expert baseline: its low level's tracks for steering inputs -1..1, and its pre-training curve");
  struct Args {
    std::string policy, results, title;
    std::vector<std::string> outs;
    int count = 9, steps = 1000, width = 0, height = 0;
    uint64_t seed = 0;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--policy", a->policy, "an expert policy file (its low level is used)")->required();
  sub->add_option("--results", a->results, "experiment folder with curves_expert_pretrain.csv (adds that panel)");
  sub->add_option("--count", a->count, "steering inputs over [-1, 1]")->check(CLI::Range(2, 41));
  sub->add_option("--steps", a->steps, "low-level steps per input")->check(CLI::Range(1, 100000));
  sub->add_option("--seed", a->seed, "sensor-noise seed")->check(hrlq::cli::SeedValue());
  sub->add_option("--title", a->title, "figure title");
  AddOutputOptions(sub, a->outs, a->width, a->height);
  AddRunner(sub, [a] {
    const HierarchicalPolicy policy = LoadPolicy(a->policy);
    if (policy.method() != PolicyMethod::kExpert)
      throw InputError(a->policy, 0, "method",
                       fmt::format("a {} policy has no steering input; this figure needs an expert policy",
                                   MethodName(policy.method())));
    std::vector<figures::CurveSeries> curves;
    if (!a->results.empty()) {
      const fs::path file = fs::path(a->results) / "curves_expert_pretrain.csv";
      if (!fs::exists(file)) throw InputError(file.string(), 0, "", "missing: no expert pre-training curves here");
      curves = figures::ReadCurvesCsv(file);
    }
    plot::Figure f;
    f.title = a->title;
    const auto tracks = figures::RunSteeringTracks(policy, a->count, a->steps, SimOptions{}, a->seed);
    f.panels.push_back(figures::SteeringPanel(tracks, "low level under fixed steering inputs"));
    if (!curves.empty()) {
      figures::CurvePanelOptions o;
      o.title = "pre-training (steering reward)";
      f.panels.push_back(figures::LearningCurvePanel(curves, o));
      f.panels.back().y_label = "eval return (steering reward)";
    }
    f.cols = static_cast<int>(f.panels.size());
    f.width_px = a->width > 0 ? a->width : 560 * f.cols;
    f.height_px = a->height > 0 ? a->height : 440;
    Save(f, a->outs);
    return 0;
  });
}

void RegisterFigureRepertoire(CLI::App* figure) {
  auto* sub = figure->add_subcommand(
      "repertoire",
      "What low levels steer against what paths need: each sweep's fixed-command curvatures as a row, each path's "
      "turn demand (hrl path check) as lines");
  struct Args {
    std::vector<std::string> sweeps, paths, outs;
    std::string title;
    int width = 0, height = 0;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--sweep", a->sweeps, "LABEL=SWEEP_CSV: a latent or expert sweep's sweep.csv (hrl latent sweep)")
      ->required();
  sub->add_option("--path", a->paths, "a path file whose turn demand to draw (repeatable)");
  sub->add_option("--title", a->title, "figure title");
  AddOutputOptions(sub, a->outs, a->width, a->height);
  AddRunner(sub, [a] {
    // Every input read and checked before anything is computed or drawn.
    std::vector<figures::RepertoireRow> rows;
    for (const std::string& spec : a->sweeps) {
      const size_t eq = spec.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
        throw InputError("--sweep", 0, "", fmt::format("'{}' is not LABEL=SWEEP_CSV", spec));
      rows.push_back({spec.substr(0, eq), ReadSweepCommands(spec.substr(eq + 1))});
    }
    std::vector<std::shared_ptr<const Path>> loaded;
    for (const std::string& file : a->paths) loaded.push_back(LoadPathFile(file));
    std::vector<figures::PathDemand> demands;
    for (const auto& p : loaded) demands.push_back({p->name(), ComputeTurnDemand(*p)});
    plot::Figure f;
    f.title = a->title;
    f.panels.push_back(figures::RepertoirePanel(rows, demands, ""));
    f.width_px = a->width > 0 ? a->width : 900;
    f.height_px =
        a->height > 0 ? a->height : 160 + 38 * static_cast<int>(rows.size()) + 18 * static_cast<int>(demands.size());
    Save(f, a->outs);
    return 0;
  });
}

void RegisterFigure(CLI::App& app) {
  CLI::App* figure = app.add_subcommand("figure", "Figures: rollouts on paths, timelines, learning curves");
  figure->require_subcommand(1);
  RegisterFigurePath(figure);
  RegisterFigureCurves(figure);
  RegisterFigureTimeline(figure);
  RegisterFigureExpert(figure);
  RegisterFigureRepertoire(figure);
}

const CommandRegistrar kRegisterFigure{"figure", &RegisterFigure};

}  // namespace
}  // namespace hrlq::cli
