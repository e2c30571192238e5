// hrl figure: figures from run folders, trajectory CSVs, policies and an
// experiment's aggregates. Thin: flags -> figures library -> files.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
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
#include "figures/timeline.h"
#include "plot/figure.h"
#include "task/path_io.h"
#include "task/turn_demand.h"

namespace hrlq::cli {
namespace {

namespace fs = std::filesystem;

void AddOutputOptions(CLI::App* sub, std::vector<std::string>& outs, int& width, int& height) {
  sub->add_option("--out", outs, "figure file(s): .png, .pdf or .svg (repeat for several formats)")->required();
  sub->add_option("--width", width, "width, px (PDF/SVG: pt)")->check(CLI::Range(64, 8000));
  sub->add_option("--height", height, "height, px (PDF/SVG: pt)")->check(CLI::Range(64, 8000));
}

void Save(const plot::Figure& f, const std::vector<std::string>& outs) {
  for (const std::string& o : outs) {
    plot::SaveFigure(f, o);
    fmt::print("wrote {}\n", o);
  }
}

// "paths/path1.yaml=a.csv,b.csv" -> ("paths/path1.yaml", {"a.csv", "b.csv"}).
std::pair<std::string, std::vector<std::string>> SplitPanel(const std::string& spec) {
  const size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw InputError("--panel", 0, "", fmt::format("'{}' is not PATH_FILE=ITEM[,ITEM...]", spec));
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
                  "PATH_FILE=ITEM[,ITEM...]: one panel per path; an item is a trajectory CSV, a run folder "
                  "(its eval_trajectory.csv) or a policy file run on the path (repeat for side-by-side panels)")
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
    size_t label_index = 0;
    for (const std::string& spec : a->panels) {
      const auto [path_file, items] = SplitPanel(spec);
      const auto path = LoadPathFile(path_file);
      std::vector<figures::RolloutTrace> traces;
      for (const std::string& item : items) {
        figures::LabelledTrajectory t = figures::LoadTrajectoryItem(item, path, a->seed);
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
    if (!a->labels.empty() && a->labels.size() != label_index)
      throw InputError("--label", 0, "", fmt::format("{} labels for {} items", a->labels.size(), label_index));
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

void RegisterFigureCurves(CLI::App* figure) {
  auto* sub = figure->add_subcommand(
      "curves", "Learning curves of an experiment: one panel per path, mean over seeds with a standard-error band");
  struct Args {
    std::string results, paths_dir = "paths", title;
    std::vector<std::string> groups, outs;
    int width = 0, height = 0;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--results", a->results, "experiment folder holding curves_<path>.csv (hrl batch)")->required();
  sub->add_option("--group", a->groups, "the paths (or tasks) to draw, one panel each (default: every path)");
  sub->add_option("--paths-dir", a->paths_dir, "folder of <path>.yaml, for the goal return line");
  sub->add_option("--title", a->title, "figure title");
  AddOutputOptions(sub, a->outs, a->width, a->height);
  AddRunner(sub, [a] {
    std::vector<std::string> groups = a->groups;
    if (groups.empty()) {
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
      const fs::path file = fs::path(a->results) / ("curves_" + g + ".csv");
      if (!fs::exists(file)) throw InputError(file.string(), 0, "", "missing: no learning curves for " + g);
      figures::CurvePanelOptions o;
      o.title = g;
      const fs::path path_file = fs::path(a->paths_dir) / (g + ".yaml");
      if (fs::exists(path_file)) o.goal_return_m = figures::GoalReturnM(*LoadPathFile(path_file));
      f.panels.push_back(figures::LearningCurvePanel(figures::ReadCurvesCsv(file), o));
      // A path's return is metres along it; the pre-training's is its reward.
      if (g == "expert_pretrain")
        f.panels.back().y_label = "eval return (steering reward)";
      else if (!fs::exists(path_file))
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
