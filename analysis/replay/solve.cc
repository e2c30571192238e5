#include "replay/solve.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/random.h"

namespace hrlq::replay {

namespace {

// The first lag from which the scores' mean absolute autocorrelation over
// [lag, 2 lag] is below 0.1.
int CorrelationLength(const Eigen::MatrixXd& g) {
  const int steps = static_cast<int>(g.rows()), n = static_cast<int>(g.cols());
  const int max_lag = std::max(1, steps / 4);
  std::vector<double> acf(2 * max_lag + 1, 0.0);
  for (int c = 0; c < n; ++c) {
    const double var = g.col(c).squaredNorm();
    if (!(var > 0)) continue;
    for (int lag = 1; lag <= 2 * max_lag && lag < steps; ++lag)
      acf[lag] += std::abs(g.col(c).head(steps - lag).dot(g.col(c).tail(steps - lag))) / var / n;
  }
  for (int lag = 1; lag < max_lag; ++lag) {
    double mean = 0;
    for (int k = lag; k <= 2 * lag; ++k) mean += acf[k];
    if (mean / (lag + 1) < 0.1) return lag;
  }
  return max_lag;
}

}  // namespace

BlockBootstrap BlockBootstrapStd(ceres::Problem* problem, const std::vector<int>& step_of_residual, int replicates,
                                 uint64_t seed, const std::vector<double*>& parameter_blocks) {
  BlockBootstrap out;
  double cost = 0;
  std::vector<double> r;
  ceres::CRSMatrix jac;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = parameter_blocks;
  if (!problem->Evaluate(eo, &cost, &r, nullptr, &jac)) return out;
  HRLQ_CHECK(static_cast<int>(r.size()) == jac.num_rows && step_of_residual.size() == r.size(),
             "one step per residual");
  const int n = jac.num_cols;
  if (r.empty() || n == 0) return out;
  const int steps = step_of_residual.back() + 1;
  Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(steps, n);
  for (int i = 0; i < jac.num_rows; ++i) {
    const int t = step_of_residual[i];
    HRLQ_CHECK(t >= 0 && t < steps && (i == 0 || t >= step_of_residual[i - 1]), "steps in order");
    for (int a = jac.rows[i]; a < jac.rows[i + 1]; ++a) {
      g(t, jac.cols[a]) += jac.values[a] * r[i];
      for (int b = jac.rows[i]; b < jac.rows[i + 1]; ++b)
        jtj(jac.cols[a], jac.cols[b]) += jac.values[a] * jac.values[b];
    }
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  if (!lu.isInvertible()) return out;
  const Eigen::MatrixXd h_inv = lu.inverse();
  g.rowwise() -= g.colwise().mean();
  // Three correlation lengths: a block bootstrap's variance falls short of
  // the truth by about the share of the covariance that crosses block
  // boundaries, which one correlation length leaves at a half for AR(1)
  // errors of phi = 0.9 (test: solve_test.cc).
  const int block = std::min(std::max(1, steps / 4), 3 * CorrelationLength(g));
  out.block_steps = block;
  const int blocks = (steps + block - 1) / block;
  const int starts = steps - block + 1;
  Rng rng(seed);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n), sum2 = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < replicates; ++k) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
    for (int b = 0, drawn = 0; b < blocks; ++b) {
      const int start = std::min(starts - 1, static_cast<int>(rng.Uniform() * starts));
      for (int t = start; t < start + block && drawn < steps; ++t, ++drawn) s += g.row(t).transpose();
    }
    const Eigen::VectorXd d = h_inv * s;
    sum += d;
    sum2 += d.cwiseProduct(d);
  }
  out.std.resize(n);
  for (int c = 0; c < n; ++c) {
    const double m = sum[c] / replicates;
    out.std[c] = std::sqrt(std::max(0.0, sum2[c] / replicates - m * m) * replicates / std::max(1, replicates - 1));
  }
  return out;
}

}  // namespace hrlq::replay
