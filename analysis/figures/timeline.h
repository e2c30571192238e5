#pragma once
// The high-level timeline (the paper's claim 4: the high level holds its
// commands longer on the straight parts of the path). For each decision of a
// rollout on a path: when, for how long, which latent values, and the
// curvature of the stretch of path it covered: the mean |curvature| of the
// centreline at the projections of the centre of mass over the decision's
// steps (truncated at the episode's end). Claim 4 as a number: Spearman's
// rank correlation between the chosen duration and that curvature; negative
// means longer durations on straighter stretches.
#include <string>
#include <vector>

#include "control/rollout.h"
#include "plot/figure.h"
#include "task/path.h"

namespace hrlq::figures {

struct DecisionSpan {
  int64_t step = 0;        // low-level step of the decision
  double t_s = 0;          // its time
  double end_t_s = 0;      // when the next decision came (or the episode ended)
  int duration_steps = 0;  // the chosen duration
  Eigen::VectorXd command;
  double mean_abs_curvature_per_m = 0;  // of the stretch it covered
  double s_start_m = 0, s_end_m = 0;    // arc length along the path at its start and end
};

// Throws InputError(trajectory.source) when the trajectory has no decisions
// (a flat or expert policy without a high level, or no `decided` rows).
std::vector<DecisionSpan> DecisionSpans(const TrajectoryCsv& trajectory, const Path& path);

// Spearman's rank correlation (average ranks for ties); NaN below 3 pairs or
// when either variable is constant.
double SpearmanRho(const std::vector<double>& a, const std::vector<double>& b);
double DurationCurvatureRho(const std::vector<DecisionSpan>& spans);

// |curvature| of the path at the projection of each sample, 1/m.
std::vector<double> CurvatureAlong(const TrajectoryCsv& trajectory, const Path& path);

// Three panels stacked: chosen durations against time, the latent values
// against time, the path's |curvature| at the robot against time (decisions
// marked). The rank correlation is in the first panel's title.
plot::Figure TimelineFigure(const TrajectoryCsv& trajectory, const Path& path, const std::string& title);

}  // namespace hrlq::figures
