#pragma once
// The top-down path figure (the paper's rollout figures): the allowed region
// dark, its centreline, the start and the goal, one or several trajectories
// of the robot's centre of mass, and a dot wherever the high level decided.
// One panel per path; the paper's pair of paths side by side is two panels
// of one Figure. Usable for any 2-D track on a path (simulated rollouts,
// hardware replays).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "control/rollout.h"
#include "plot/figure.h"
#include "task/path.h"

namespace hrlq::figures {

// One trajectory on the ground.
struct RolloutTrace {
  std::string label;                       // legend entry; empty: none
  std::vector<Eigen::Vector2d> xy;         // centre of mass, m, in time order
  std::vector<Eigen::Vector2d> decisions;  // where the high level decided, m
  std::optional<plot::Color> color;        // unset: TraceColor(index)
};

// From a trajectory CSV or a recorded rollout: the com_x, com_y track and the
// rows where `decided` is 1.
RolloutTrace TraceFromTrajectory(const TrajectoryCsv& trajectory, std::string label);
RolloutTrace TraceFromSamples(const std::vector<TrajectorySample>& samples, std::string label);

// Bright colours that read on the dark region.
plot::Color TraceColor(int index);

struct PathPanelOptions {
  std::string title;                   // empty: the path's name
  plot::Color region{50, 50, 50};      // the allowed region (dark, as in the paper)
  plot::Color outside{255, 255, 255};  // the ground outside it
  plot::Color centreline{170, 170, 170};
  plot::Color start{60, 200, 90};
  plot::Color goal{40, 160, 80};  // the goal disc: visible on the region and off it
  double trace_width = 2.5;
  double decision_dot_size = 1.1;  // relative to the text height; 0: no dots
  plot::LegendPosition legend = plot::LegendPosition::kBest;
  double margin_m = 0.25;  // ground shown around the region
};

// A panel: equal aspect, axes in metres.
plot::Panel PathPanel(const Path& path, const std::vector<RolloutTrace>& traces, const PathPanelOptions& options = {});

}  // namespace hrlq::figures
