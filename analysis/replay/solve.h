#pragma once
// The one Ceres solve of the replay tools (marker pose, alignment, system
// identification): their problems have a few parameters, so dense QR;
// silent (the tools report their own one line); one thread, so that a fit
// is bit-identical on any machine. And the uncertainty of such a fit when
// its residuals are correlated in time (BlockBootstrapStd).
#include <ceres/ceres.h>

#include <cstdint>
#include <vector>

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

// 1-sigma uncertainties of a solved problem's parameters (all its parameter
// blocks, in order) from a moving-block bootstrap of the fit, linearised at
// the solution. Residuals of a time series are correlated (a gait's phase, a
// contact, a marker's occlusion span several samples): the covariance of
// Ceres, scaled by the reduced chi-square, assumes they are independent and
// is too small by about the square root of the correlation length.
//
// The problem's (robustified) residuals r and Jacobian J at the solution;
// residual i belongs to time step step_of_residual[i] (non-decreasing,
// 0 .. T - 1); the step's score is g_t = J_t' r_t, centred. Each replicate
// draws ceil(T / L) blocks of L consecutive steps (with replacement, start
// anywhere), and its parameter error is (J'J)^-1 sum g*; the result is the
// standard deviation over `replicates`. L is three of the scores'
// correlation lengths (the first lag from which their mean absolute
// autocorrelation over [lag, 2 lag] falls below 0.1), at most T / 4: on
// AR(1) errors of phi = 0.9 the stated sigma is then 0.90 of the true
// spread (one length: 0.71; independent residuals: 0.23; solve_test.cc).
// With L = 1 this is the sandwich covariance, which for independent
// residuals is Ceres' scaled one. Deterministic for a seed. Empty if J'J is
// singular.
struct BlockBootstrap {
  std::vector<double> std;
  int block_steps = 0;
};
// `parameter_blocks`: the blocks to state (empty: all, in the order they
// were added); a block with a manifold counts its tangent space, in order.
BlockBootstrap BlockBootstrapStd(ceres::Problem* problem, const std::vector<int>& step_of_residual, int replicates,
                                 uint64_t seed, const std::vector<double*>& parameter_blocks = {});

}  // namespace hrlq::replay
