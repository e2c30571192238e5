#pragma once
// The hardware protocol of a run: a real robot is not stopped at the edge of
// the path's region (the operator stops it when it falls, reaches the goal,
// runs out of time or out of the room). Emulated and replayed-in-simulation
// runs follow it on the "arena": the path with its region widened by
// `margin_m` on each side, its goal radius kept. Metrics are measured on the
// path itself.
#include <memory>

#include "task/path.h"

namespace hrlq::replay {

// Null, with the problem, when the widened region or the start is not valid.
inline std::shared_ptr<const Path> ArenaPath(const Path& path, const Pose2& start, double margin_m, double time_limit_s,
                                             PathSpecProblem* problem) {
  PathSpec spec = path.spec();
  spec.start = start;
  spec.goal_radius_m = path.goal_radius_m();
  spec.width_m += 2 * margin_m;
  spec.time_limit_s = time_limit_s;
  return Path::TryCreate(spec, problem);
}

}  // namespace hrlq::replay
