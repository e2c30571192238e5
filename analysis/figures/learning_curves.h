#pragma once
// The paper's learning-curve figure from an experiment's aggregates
// (curves_<path>.csv, written by `hrl batch`): one panel per path, eval return
// against training env steps, per method the mean over seeds with a shaded
// standard-error band, and the return that means "reached the goal". Where
// a seed stopped at the goal (stop_at_goal) and the mean goes on over it
// holding its last evaluation, a diamond on the curve marks the point.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plot/figure.h"
#include "task/path.h"

namespace hrlq::figures {

// One stage's curve: mean and standard error over seeds on a common grid.
struct CurveSeries {
  std::string method, stage;
  std::vector<double> env_steps, mean_return_m, se_return_m;
  int n_seeds = 0;  // the largest count on the grid
  // Per point, the seeds that stopped at the goal and hold their last
  // evaluation (column n_held_at_goal; empty in files written before it).
  std::vector<int> held_at_goal;
};

// The stages of a curves_<group>.csv in file order. Throws InputError naming
// the file and line (missing columns, no rows, steps not increasing).
std::vector<CurveSeries> ReadCurvesCsv(const std::filesystem::path& file);

// The return of an episode that reached the goal on a path: the reward
// telescopes to the decrease of the straight-line distance to the goal, so
// reaching the goal radius from the start pays |start - goal| - goal radius.
double GoalReturnM(const Path& path);

struct CurvePanelOptions {
  std::string title;
  std::optional<double> goal_return_m;  // marked as a dashed line when set
  bool millions = true;                 // x axis in millions of env steps
};

// Colours are fixed per method (flat, expert, latent), so that panels agree.
plot::Panel LearningCurvePanel(const std::vector<CurveSeries>& series, const CurvePanelOptions& options);
plot::Color MethodColor(const std::string& method);

}  // namespace hrlq::figures
