#pragma once
// What low levels can steer, against what paths need: one row per low level
// (a latent or expert sweep, task/turn_demand.h's SweepCommands), each of its
// steady commands as a dot at the curvature it walks, the range as a bar;
// and per path its turn demand, the least right and left curvature that
// reach its goal (TurnDemand), as vertical lines. A low level whose dots
// stop short of a path's line on one side has no steady command that takes
// that path's tightest turn that way.
#include <string>
#include <vector>

#include "plot/figure.h"
#include "task/turn_demand.h"

namespace hrlq::figures {

struct RepertoireRow {
  std::string label;
  SweepCommands commands;
};

struct PathDemand {
  std::string name;
  TurnDemand demand;
};

// Rows from the top down in the order given; curvature on x (+ left).
plot::Panel RepertoirePanel(const std::vector<RepertoireRow>& rows, const std::vector<PathDemand>& paths,
                            const std::string& title);

}  // namespace hrlq::figures
