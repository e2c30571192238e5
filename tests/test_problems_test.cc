#include "test_problems.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

namespace hrlq {
namespace {

ObsNormalisation Identity(int n) { return {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(n)}; }

Eigen::VectorXd ParamsOfGain(const Eigen::MatrixXd& k) {
  // theta is W row-major; u = W s = -K s.
  Eigen::VectorXd theta(k.size());
  for (int i = 0; i < k.rows(); ++i)
    for (int j = 0; j < k.cols(); ++j) theta[i * k.cols() + j] = -k(i, j);
  return theta;
}

TEST(QuadraticProblem, OptimumHasZeroReturnAndFullProgress) {
  const QuadraticProblem p = QuadraticProblem::Random(5, 3);
  const EpisodeOutcome at = p.Evaluate(p.optimum(), Identity(0), 1, false);
  EXPECT_EQ(at.episode_return, 0.0);
  EXPECT_EQ(at.progress, 1.0);
  EXPECT_TRUE(at.success);
  const Eigen::VectorXd off = p.optimum() + Eigen::VectorXd::Constant(5, 0.1);
  const EpisodeOutcome away = p.Evaluate(off, Identity(0), 1, false);
  EXPECT_LT(away.episode_return, 0.0);
  EXPECT_DOUBLE_EQ(away.episode_return, -(p.a() * Eigen::VectorXd::Constant(5, 0.1)).squaredNorm());
  EXPECT_FALSE(away.success);
}

TEST(QuadraticProblem, ReturnNoiseIsAFunctionOfTheSeed) {
  const QuadraticProblem base = QuadraticProblem::Random(3, 1);
  const QuadraticProblem p(base.a(), base.optimum(), {}, 0.5);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(p.Evaluate(x, Identity(0), 7, false).episode_return, p.Evaluate(x, Identity(0), 7, false).episode_return);
  EXPECT_NE(p.Evaluate(x, Identity(0), 7, false).episode_return, p.Evaluate(x, Identity(0), 8, false).episode_return);
}

TEST(LqrProblem, RiccatiGainSolvesTheAlgebraicRiccatiEquation) {
  const LqrProblem p(LqrSystem::DoubleIntegrator(2));
  const LqrSystem& s = p.system();
  const Eigen::MatrixXd k = p.RiccatiGain();
  const Eigen::MatrixXd pm = p.RiccatiCost();
  const Eigen::MatrixXd k_from_p = (s.r + s.b.transpose() * pm * s.b).inverse() * s.b.transpose() * pm * s.a;
  EXPECT_LT((k - k_from_p).cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::MatrixXd residual = s.q + s.a.transpose() * pm * (s.a - s.b * k) - pm;
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9 * pm.cwiseAbs().maxCoeff());
  // Stabilising: spectral radius of A - BK below 1.
  const Eigen::MatrixXd closed = s.a - s.b * k;
  EXPECT_LT(closed.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

TEST(LqrProblem, FiniteHorizonOptimumBoundsTheStationaryGain) {
  const LqrProblem p(LqrSystem::DoubleIntegrator(1));
  const double best = p.OptimalFiniteHorizonReturn();
  const double riccati = p.ExpectedReturn(ParamsOfGain(p.RiccatiGain()), Identity(2));
  EXPECT_LE(riccati, best);
  // Over 100 steps of a fast-converging system the stationary gain is close.
  EXPECT_GT(riccati, best * 1.01);
  // Any other gain is worse than the stationary optimum in the long run.
  EXPECT_LT(p.ExpectedReturn(ParamsOfGain(1.2 * p.RiccatiGain()), Identity(2)), riccati);
  EXPECT_LT(p.ExpectedReturn(ParamsOfGain(0.8 * p.RiccatiGain()), Identity(2)), riccati);
}

TEST(LqrProblem, DeterministicEpisodeMatchesExpectedReturnUnderNormalisation) {
  // Zero initial spread: the episode is deterministic and equals the exact
  // expected return, including the affine term a normalisation mean adds.
  LqrSystem s = LqrSystem::DoubleIntegrator(1);
  s.initial_mean = Eigen::Vector2d(0.7, -0.2);
  s.initial_std = Eigen::Vector2d::Zero();
  const LqrProblem p(s);
  const ObsNormalisation norm{Eigen::Vector2d(0.1, -0.05), Eigen::Vector2d(0.5, 0.25)};
  const Eigen::VectorXd theta = Eigen::Vector2d(-1.1, -0.4);
  const double episode = p.Evaluate(theta, norm, 123, false).episode_return;
  const double expected = p.ExpectedReturn(theta, norm);
  EXPECT_NEAR(episode, expected, 1e-12 * std::abs(expected));
}

TEST(LqrProblem, MeanEpisodeReturnMatchesExpectedReturn) {
  const LqrProblem p(LqrSystem::DoubleIntegrator(1));
  const Eigen::VectorXd theta = ParamsOfGain(p.RiccatiGain());
  const int n = 4000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double r = p.Evaluate(theta, Identity(2), 1000 + i, false).episode_return;
    sum += r;
    sq += r * r;
  }
  const double mean = sum / n;
  const double se = std::sqrt((sq / n - mean * mean) / n);
  EXPECT_NEAR(mean, p.ExpectedReturn(theta, Identity(2)), 4 * se);
}

TEST(LqrProblem, CollectsTheVisitedStates) {
  const LqrProblem p(LqrSystem::DoubleIntegrator(1, 0.1, 0.1, 20));
  const Eigen::VectorXd theta = Eigen::Vector2d(-1.0, -1.5);
  const EpisodeOutcome with = p.Evaluate(theta, Identity(2), 5, true);
  const EpisodeOutcome without = p.Evaluate(theta, Identity(2), 5, false);
  EXPECT_EQ(with.obs_stats.count(), 20);
  EXPECT_EQ(with.obs_stats.dim(), 2);
  EXPECT_EQ(without.obs_stats.count(), 0);
  EXPECT_EQ(with.episode_return, without.episode_return);
  EXPECT_EQ(with.env_steps, 20);
  // The first state is s_0 ~ N(0, diag(1, 0.09)): the stats are not all zero.
  EXPECT_GT(with.obs_stats.m2().minCoeff(), 0.0);
}

}  // namespace
}  // namespace hrlq
