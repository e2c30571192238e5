#pragma once
// The one Ceres solve of the replay tools (marker pose, alignment, system
// identification): their problems have a few parameters, so dense QR;
// silent (the tools report their own one line); one thread, so that a fit
// is bit-identical on any machine.
#include <ceres/ceres.h>

namespace hrlq::replay {

inline ceres::Solver::Summary SolveSmallProblem(ceres::Problem* problem, int max_iterations) {
  ceres::Solver::Options so;
  so.max_num_iterations = max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  return summary;
}

}  // namespace hrlq::replay
