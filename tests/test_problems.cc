#include "test_problems.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/random.h"

namespace hrlq {

// ---------------------------------------------------------------------------
// Quadratic
// ---------------------------------------------------------------------------

QuadraticProblem::QuadraticProblem(Eigen::MatrixXd a, Eigen::VectorXd optimum, Eigen::VectorXd free_mask,
                                   double return_noise_std)
    : a_(std::move(a)),
      optimum_(std::move(optimum)),
      free_mask_(free_mask.size() ? std::move(free_mask) : Eigen::VectorXd::Ones(optimum_.size())),
      return_noise_std_(return_noise_std) {
  HRLQ_CHECK(a_.cols() == optimum_.size(), "QuadraticProblem: A must have dim columns");
  HRLQ_CHECK(free_mask_.size() == optimum_.size(), "QuadraticProblem: free_mask must have dim entries");
  HRLQ_CHECK(return_noise_std_ >= 0, "QuadraticProblem: return_noise_std must be >= 0");
}

QuadraticProblem QuadraticProblem::Random(int dim, uint64_t seed) {
  Rng rng(DeriveSeed(seed, {1}));
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(dim, dim);
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) a(i, j) += 0.3 / std::sqrt(static_cast<double>(dim)) * rng.Normal();
  Eigen::VectorXd optimum(dim);
  for (int i = 0; i < dim; ++i) optimum[i] = rng.Normal();
  return QuadraticProblem(std::move(a), std::move(optimum));
}

double QuadraticProblem::Value(const Eigen::VectorXd& params) const {
  HRLQ_CHECK(params.size() == Dim(), "QuadraticProblem: params must have Dim() entries");
  return -(a_ * (params - optimum_)).squaredNorm();
}

EpisodeOutcome QuadraticProblem::Evaluate(const Eigen::VectorXd& params, const ObsNormalisation&, uint64_t episode_seed,
                                          bool) const {
  EpisodeOutcome out;
  const double value = Value(params);
  out.episode_return = value;
  if (return_noise_std_ > 0) out.episode_return += return_noise_std_ * Rng(episode_seed).Normal();
  out.env_steps = 1;
  out.progress = 1.0 / (1.0 - value);
  out.success = out.progress > 1.0 - 1e-6;
  return out;
}

// ---------------------------------------------------------------------------
// Linear-quadratic regulator
// ---------------------------------------------------------------------------

LqrSystem LqrSystem::DoubleIntegrator(int axes, double dt_s, double r_weight, int horizon_steps, double damping_per_s) {
  HRLQ_CHECK(axes >= 1 && dt_s > 0 && r_weight > 0 && horizon_steps >= 1 && damping_per_s >= 0,
             "DoubleIntegrator: bad arguments");
  LqrSystem s;
  const int n = 2 * axes, m = axes;
  s.a = Eigen::MatrixXd::Identity(n, n);
  s.b = Eigen::MatrixXd::Zero(n, m);
  s.initial_mean = Eigen::VectorXd::Zero(n);
  s.initial_std = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < axes; ++i) {
    s.a(2 * i, 2 * i + 1) = dt_s;  // position += dt * velocity
    s.a(2 * i + 1, 2 * i + 1) = 1.0 - damping_per_s * dt_s;
    s.b(2 * i, i) = 0.5 * dt_s * dt_s;  // position += dt^2/2 * force
    s.b(2 * i + 1, i) = dt_s;           // velocity += dt * force
    s.initial_std[2 * i] = 1.0;
    s.initial_std[2 * i + 1] = 0.3;
  }
  s.q = Eigen::MatrixXd::Identity(n, n);
  s.r = r_weight * Eigen::MatrixXd::Identity(m, m);
  s.horizon_steps = horizon_steps;
  return s;
}

LqrProblem::LqrProblem(LqrSystem system, bool with_bias) : sys_(std::move(system)), with_bias_(with_bias) {
  const int n = sys_.n(), m = sys_.m();
  HRLQ_CHECK(sys_.a.cols() == n && sys_.b.rows() == n, "LqrProblem: A is n x n, B is n x m");
  HRLQ_CHECK(sys_.q.rows() == n && sys_.q.cols() == n, "LqrProblem: Q is n x n");
  HRLQ_CHECK(sys_.r.rows() == m && sys_.r.cols() == m, "LqrProblem: R is m x m");
  HRLQ_CHECK(sys_.initial_mean.size() == n && sys_.initial_std.size() == n,
             "LqrProblem: initial mean and std have n entries");
  HRLQ_CHECK(sys_.horizon_steps >= 1, "LqrProblem: horizon_steps >= 1");
}

namespace {
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}

EpisodeOutcome LqrProblem::Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm, uint64_t episode_seed,
                                    bool collect_obs_stats) const {
  const int n = sys_.n(), m = sys_.m();
  HRLQ_CHECK(params.size() == Dim(), "LqrProblem: params must have Dim() entries");
  HRLQ_CHECK(norm.mean.size() == n && norm.std.size() == n, "LqrProblem: normalisation must have n entries");
  const Eigen::MatrixXd w = Eigen::Map<const RowMajorMatrix>(params.data(), m, n);
  const Eigen::VectorXd c = with_bias_ ? Eigen::VectorXd(params.tail(m)) : Eigen::VectorXd::Zero(m);
  Rng rng(episode_seed);
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s[i] = sys_.initial_mean[i] + sys_.initial_std[i] * rng.Normal();

  EpisodeOutcome out;
  if (collect_obs_stats) out.obs_stats = RunningStats(n);
  double cost = 0;
  for (int t = 0; t < sys_.horizon_steps; ++t) {
    if (collect_obs_stats) out.obs_stats.Push(s);
    const Eigen::VectorXd u = w * ((s - norm.mean).array() / norm.std.array()).matrix() + c;
    cost += s.dot(sys_.q * s) + u.dot(sys_.r * u);
    s = sys_.a * s + sys_.b * u;
  }
  out.episode_return = -cost;
  out.env_steps = sys_.horizon_steps;
  return out;
}

void LqrProblem::RiccatiSolve(Eigen::MatrixXd* k, Eigen::MatrixXd* p) const {
  const auto& a = sys_.a;
  const auto& b = sys_.b;
  Eigen::MatrixXd pm = sys_.q;
  for (int iter = 0; iter < 1000000; ++iter) {
    const Eigen::MatrixXd gain = (sys_.r + b.transpose() * pm * b).ldlt().solve(b.transpose() * pm * a);
    const Eigen::MatrixXd next = sys_.q + a.transpose() * pm * (a - b * gain);
    const double change = (next - pm).cwiseAbs().maxCoeff();
    pm = 0.5 * (next + next.transpose());
    *k = gain;
    if (change <= 1e-13 * (1.0 + pm.cwiseAbs().maxCoeff())) break;
  }
  *p = pm;
}

Eigen::MatrixXd LqrProblem::RiccatiGain() const {
  Eigen::MatrixXd k, p;
  RiccatiSolve(&k, &p);
  return k;
}

Eigen::MatrixXd LqrProblem::RiccatiCost() const {
  Eigen::MatrixXd k, p;
  RiccatiSolve(&k, &p);
  return p;
}

double LqrProblem::ExpectedReturn(const Eigen::MatrixXd& g, const Eigen::VectorXd& c) const {
  HRLQ_CHECK(g.rows() == sys_.m() && g.cols() == sys_.n() && c.size() == sys_.m(),
             "ExpectedReturn: G is m x n, c has m entries");
  const Eigen::MatrixXd closed = sys_.a + sys_.b * g;
  const Eigen::MatrixXd stage = sys_.q + g.transpose() * sys_.r * g;
  Eigen::VectorXd mu = sys_.initial_mean;
  Eigen::MatrixXd cov = sys_.initial_std.array().square().matrix().asDiagonal();
  double cost = 0;
  for (int t = 0; t < sys_.horizon_steps; ++t) {
    const Eigen::VectorXd u_mean = g * mu + c;
    // E[s'Qs + u'Ru] with u = G s + c: trace terms for the spread, the rest for the mean.
    cost += (stage * cov).trace() + mu.dot(sys_.q * mu) + u_mean.dot(sys_.r * u_mean);
    mu = closed * mu + sys_.b * c;
    cov = closed * cov * closed.transpose();
  }
  return -cost;
}

void LqrProblem::AffinePolicy(const Eigen::VectorXd& params, const ObsNormalisation& norm, Eigen::MatrixXd* g,
                              Eigen::VectorXd* c) const {
  const int n = sys_.n(), m = sys_.m();
  HRLQ_CHECK(params.size() == Dim(), "LqrProblem: params must have Dim() entries");
  const Eigen::MatrixXd w = Eigen::Map<const RowMajorMatrix>(params.data(), m, n);
  *g = w * norm.std.cwiseInverse().asDiagonal();
  *c = -*g * norm.mean;
  if (with_bias_) *c += params.tail(m);
}

double LqrProblem::ExpectedReturn(const Eigen::VectorXd& params, const ObsNormalisation& norm) const {
  Eigen::MatrixXd g;
  Eigen::VectorXd c;
  AffinePolicy(params, norm, &g, &c);
  return ExpectedReturn(g, c);
}

double LqrProblem::OptimalFiniteHorizonReturn() const {
  // Backward Riccati recursion from P_T = 0; optimal cost E[s_0' P_0 s_0].
  const auto& a = sys_.a;
  const auto& b = sys_.b;
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(sys_.n(), sys_.n());
  for (int t = 0; t < sys_.horizon_steps; ++t) {
    const Eigen::MatrixXd gain = (sys_.r + b.transpose() * p * b).ldlt().solve(b.transpose() * p * a);
    p = sys_.q + a.transpose() * p * (a - b * gain);
    p = 0.5 * (p + p.transpose());
  }
  const Eigen::MatrixXd cov = sys_.initial_std.array().square().matrix().asDiagonal();
  return -((p * cov).trace() + sys_.initial_mean.dot(p * sys_.initial_mean));
}

// ---------------------------------------------------------------------------
// Uneven episodes
// ---------------------------------------------------------------------------

UnevenLqrProblem::UnevenLqrProblem(LqrSystem system, bool with_bias, double bound)
    : LqrProblem(std::move(system), with_bias), bound_(bound) {}

EpisodeOutcome UnevenLqrProblem::Evaluate(const Eigen::VectorXd& params, const ObsNormalisation& norm,
                                          uint64_t episode_seed, bool collect_obs_stats) const {
  if (episode_seed == throw_seed) throw std::runtime_error("episode " + std::to_string(episode_seed) + " failed");
  const LqrSystem& sys = system();
  const int n = sys.n(), m = sys.m();
  HRLQ_CHECK(params.size() == Dim(), "UnevenLqrProblem: params must have Dim() entries");
  const Eigen::MatrixXd w = Eigen::Map<const RowMajorMatrix>(params.data(), m, n);
  const Eigen::VectorXd c = Dim() > m * n ? Eigen::VectorXd(params.tail(m)) : Eigen::VectorXd::Zero(m);
  Rng rng(episode_seed);
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s[i] = sys.initial_mean[i] + sys.initial_std[i] * rng.Normal();

  EpisodeOutcome out;
  if (collect_obs_stats) out.obs_stats = RunningStats(n);
  double cost = 0;
  int t = 0;
  while (t < sys.horizon_steps) {
    if (collect_obs_stats) out.obs_stats.Push(s);
    const Eigen::VectorXd u = w * ((s - norm.mean).array() / norm.std.array()).matrix() + c;
    cost += s.dot(sys.q * s) + u.dot(sys.r * u);
    s = sys.a * s + sys.b * u;
    ++t;
    bool outside = false;
    for (int i = 0; i < n; i += 2) outside = outside || std::abs(s[i]) > bound_;
    if (outside) break;
  }
  out.episode_return = episode_seed == nan_seed ? std::nan("") : -cost;
  out.env_steps = t;
  out.progress = static_cast<double>(t) / sys.horizon_steps;
  out.success = t == sys.horizon_steps;
  return out;
}

}  // namespace hrlq
