#include "learn/ars.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "bit_equality.h"
#include "learn/executor.h"
#include "test_problems.h"

namespace hrlq {
namespace {

using hrlq::testing::ExpectSameReport;
using hrlq::testing::SameBits;

// ---------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------

TEST(ArsOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ArsOptions{}.IsValid(&error)) << error;
}

TEST(ArsOptions, ErrorsNameTheFieldTheValueAndTheConstraint) {
  struct Case {
    void (*set)(ArsOptions&);
    const char* message;
  };
  const Case cases[] = {
      {[](ArsOptions& o) { o.step_size = 0; }, "step_size: must be finite and > 0, got 0"},
      {[](ArsOptions& o) { o.step_size = std::nan(""); }, "step_size: must be finite and > 0, got nan"},
      {[](ArsOptions& o) { o.noise_std = -0.5; }, "noise_std: must be finite and > 0, got -0.5"},
      {[](ArsOptions& o) { o.noise_std = HUGE_VAL; }, "noise_std: must be finite and > 0, got inf"},
      {[](ArsOptions& o) { o.num_directions = 0; }, "num_directions: must be in [1, 10000], got 0"},
      {[](ArsOptions& o) { o.num_directions = 1000000000; }, "num_directions: must be in [1, 10000], got 1000000000"},
      {[](ArsOptions& o) { o.num_directions = 8, o.top_directions = 9; },
       "top_directions: must be in [1, num_directions = 8], got 9"},
      {[](ArsOptions& o) { o.top_directions = 0; }, "top_directions: must be in [1, num_directions = 16], got 0"},
      {[](ArsOptions& o) { o.eval_episodes = -1; }, "eval_episodes: must be in [0, 10000], got -1"},
      {[](ArsOptions& o) { o.eval_episodes = 10001; }, "eval_episodes: must be in [0, 10000], got 10001"},
      {[](ArsOptions& o) { o.version = static_cast<ArsVersion>(7); }, "version: must be V1 or V2, got 7"},
  };
  for (const Case& c : cases) {
    ArsOptions o;
    c.set(o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << c.message;
    EXPECT_EQ(error, c.message);
  }
}

TEST(ArsOptions, TopDirectionsIsIgnoredWhenTopSelectionIsOff) {
  ArsOptions o;
  o.use_top_directions = false;
  o.num_directions = 4;
  o.top_directions = 99;
  EXPECT_TRUE(o.IsValid(nullptr));
  EXPECT_EQ(o.UsedDirections(), 4);
}

TEST(ArsVersion, RoundTripsThroughStrings) {
  EXPECT_EQ(ArsVersionFromString(ToString(ArsVersion::kV1)), ArsVersion::kV1);
  EXPECT_EQ(ArsVersionFromString(ToString(ArsVersion::kV2)), ArsVersion::kV2);
  EXPECT_FALSE(ArsVersionFromString("V3").has_value());
}

// ---------------------------------------------------------------------------
// The update rule
// ---------------------------------------------------------------------------

TEST(ComputeArsStep, MatchesADirectComputationOnTwoDirections) {
  const std::vector<Eigen::VectorXd> deltas = {Eigen::Vector3d(1, 0, 2), Eigen::Vector3d(0, -1, 1)};
  const std::vector<double> rp = {3, 1}, rm = {1, 2};
  const ArsStep s = ComputeArsStep(deltas, rp, rm, 2, 0.1);
  // Returns {3, 1, 1, 2}: mean 7/4, population variance 11/16.
  const double sigma = std::sqrt(11.0 / 16.0);
  EXPECT_DOUBLE_EQ(s.sigma_r, sigma);
  const Eigen::Vector3d expected = 0.1 / (2 * sigma) * ((3.0 - 1.0) * deltas[0] + (1.0 - 2.0) * deltas[1]);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(s.step[i], expected[i]) << i;
  EXPECT_EQ(s.used, (std::vector<int>{0, 1}));
  EXPECT_FALSE(s.skipped);
}

TEST(ComputeArsStep, UsesOnlyTheTopDirectionsForStepAndSigma) {
  const std::vector<Eigen::VectorXd> deltas = {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1)};
  // max(r+, r-) = {0.5, 4, 3}: the top 2 are directions 1 and 2.
  const std::vector<double> rp = {0.5, 4, -1}, rm = {0, 2, 3};
  const ArsStep s = ComputeArsStep(deltas, rp, rm, 2, 1.0);
  EXPECT_EQ(s.used, (std::vector<int>{1, 2}));
  // Returns used {4, 2, -1, 3}: mean 2, population variance (4+0+9+1)/4.
  const double sigma = std::sqrt(14.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.sigma_r, sigma);
  const Eigen::Vector2d expected = 1.0 / (2 * sigma) * (2.0 * deltas[1] + (-4.0) * deltas[2]);
  EXPECT_DOUBLE_EQ(s.step[0], expected[0]);
  EXPECT_DOUBLE_EQ(s.step[1], expected[1]);
}

TEST(ComputeArsStep, NoStepWhenAllReturnsAreEqual) {
  const std::vector<Eigen::VectorXd> deltas = {Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 4)};
  const ArsStep s = ComputeArsStep(deltas, {5, 5}, {5, 5}, 2, 0.1);
  EXPECT_TRUE(s.skipped);
  EXPECT_EQ(s.sigma_r, 0.0);
  EXPECT_EQ(s.step, Eigen::Vector2d::Zero());
  const ArsStep inf = ComputeArsStep(deltas, {HUGE_VAL, 1}, {0, 1}, 2, 0.1);
  EXPECT_TRUE(inf.skipped);
  EXPECT_TRUE(inf.step.allFinite());
}

TEST(SelectTopDirections, PicksTheLargestMaxOfThePair) {
  const std::vector<double> rp = {0, 5, 1, 3}, rm = {4, 0, 2, 0};  // max {4, 5, 2, 3}
  EXPECT_EQ(SelectTopDirections(rp, rm, 1), (std::vector<int>{1}));
  EXPECT_EQ(SelectTopDirections(rp, rm, 2), (std::vector<int>{0, 1}));
  EXPECT_EQ(SelectTopDirections(rp, rm, 3), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(SelectTopDirections(rp, rm, 4), (std::vector<int>{0, 1, 2, 3}));
}

TEST(SelectTopDirections, TiesGoToTheLowerIndexAndNanRanksLast) {
  const std::vector<double> rp = {1, 2, 2, 2}, rm = {0, 0, 1, 2};  // max {1, 2, 2, 2}
  EXPECT_EQ(SelectTopDirections(rp, rm, 2), (std::vector<int>{1, 2}));
  const double nan = std::nan("");
  EXPECT_EQ(SelectTopDirections({nan, -5, -7}, {100, -6, -8}, 2), (std::vector<int>{1, 2}));
}

// ---------------------------------------------------------------------------
// Noise, seeds, normalisation
// ---------------------------------------------------------------------------

TEST(ArsDirection, IsDeterministicAndMaskedWithoutShiftingTheOtherEntries) {
  const Eigen::VectorXd all = Eigen::VectorXd::Ones(6);
  Eigen::VectorXd mask = all;
  mask[1] = mask[4] = 0;
  const Eigen::VectorXd d = ArsDirection(9, 3, 2, all);
  EXPECT_TRUE(SameBits(d, ArsDirection(9, 3, 2, all)));
  EXPECT_FALSE(SameBits(d, ArsDirection(9, 3, 1, all)));
  EXPECT_FALSE(SameBits(d, ArsDirection(9, 4, 2, all)));
  EXPECT_FALSE(SameBits(d, ArsDirection(10, 3, 2, all)));
  const Eigen::VectorXd m = ArsDirection(9, 3, 2, mask);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m[i], mask[i] ? d[i] : 0.0) << i;
}

TEST(ArsEpisodeSeeds, PairsShareASeedOnlyWhenAskedTo) {
  ArsOptions o;
  EXPECT_EQ(ArsPairEpisodeSeed(o, 2, 5, +1), ArsPairEpisodeSeed(o, 2, 5, -1));
  EXPECT_NE(ArsPairEpisodeSeed(o, 2, 5, +1), ArsPairEpisodeSeed(o, 2, 6, +1));
  EXPECT_NE(ArsPairEpisodeSeed(o, 2, 5, +1), ArsPairEpisodeSeed(o, 3, 5, +1));
  EXPECT_NE(ArsPairEpisodeSeed(o, 2, 5, +1), ArsEvalEpisodeSeed(o, 2, 5));
  o.pair_shares_episode_seed = false;
  EXPECT_NE(ArsPairEpisodeSeed(o, 2, 5, +1), ArsPairEpisodeSeed(o, 2, 5, -1));
}

TEST(NormalisationFor, UsesTheSampleStdWithAFloor) {
  RunningStats stats(3);
  const double xs[][3] = {{1, 10, 5}, {2, 10, 7}, {4, 10, 9}};
  for (const auto& x : xs) stats.Push(Eigen::Vector3d(x[0], x[1], x[2]));
  const ObsNormalisation v1 = NormalisationFor(ArsVersion::kV1, stats, 3);
  EXPECT_EQ(v1.mean, Eigen::Vector3d::Zero());
  EXPECT_EQ(v1.std, Eigen::Vector3d::Ones());
  const ObsNormalisation v2 = NormalisationFor(ArsVersion::kV2, stats, 3);
  EXPECT_DOUBLE_EQ(v2.mean[0], 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(v2.mean[1], 10.0);
  EXPECT_DOUBLE_EQ(v2.std[0], std::sqrt((16.0 + 1.0 + 25.0) / 9.0 / 2.0));  // n - 1 = 2
  EXPECT_EQ(v2.std[1], 1.0);                                                // constant coordinate: centred only
  EXPECT_DOUBLE_EQ(v2.std[2], 2.0);
  // No data yet, or one sample: identity scale.
  const ObsNormalisation empty = NormalisationFor(ArsVersion::kV2, RunningStats(3), 3);
  EXPECT_EQ(empty.mean, Eigen::Vector3d::Zero());
  EXPECT_EQ(empty.std, Eigen::Vector3d::Ones());
  RunningStats one(3);
  one.Push(Eigen::Vector3d(1, 2, 3));
  const ObsNormalisation single = NormalisationFor(ArsVersion::kV2, one, 3);
  EXPECT_EQ(single.mean, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(single.std, Eigen::Vector3d::Ones());
}

// ---------------------------------------------------------------------------
// One iteration
// ---------------------------------------------------------------------------

TEST(RunArsIteration, DivergenceStopsInTheIterationItAppearsNamingTheLikelyField) {
  // A step so large that the update overflows: the iteration that makes the
  // parameters infinite throws, naming itself (1-based) and ars.step_size.
  const QuadraticProblem p = QuadraticProblem::Random(4, 11);
  ArsOptions o;
  o.version = ArsVersion::kV1;
  o.num_directions = 3;
  o.top_directions = 2;
  o.seed = 77;
  o.eval_episodes = 0;
  ThreadExecutor exec(1);
  ArsState state = InitialArsState(p, Eigen::Vector4d(0.5, -0.25, 1.0, 0.0));
  RunArsIteration(o, p, exec, &state);  // a sane first iteration
  o.step_size = 1e308;
  try {
    RunArsIteration(o, p, exec, &state);
    ADD_FAILURE() << "no divergence detected";
  } catch (const ArsDiverged& d) {
    EXPECT_EQ(d.iteration, 2);
    EXPECT_EQ(d.likely_field, "ars.step_size");
    EXPECT_THAT(std::string(d.what()), ::testing::HasSubstr("after the update"));
  }
}

TEST(RunArsIteration, MatchesADirectComputationOfTheUpdate) {
  const QuadraticProblem p = QuadraticProblem::Random(4, 11);
  ArsOptions o;
  o.version = ArsVersion::kV1;
  o.num_directions = 3;
  o.top_directions = 2;
  o.step_size = 0.05;
  o.noise_std = 0.1;
  o.seed = 77;
  o.eval_episodes = 2;
  ThreadExecutor exec(1);
  ArsState state = InitialArsState(p, Eigen::Vector4d(0.5, -0.25, 1.0, 0.0));
  const Eigen::VectorXd theta = state.params;
  const IterationReport r = RunArsIteration(o, p, exec, &state);

  std::vector<Eigen::VectorXd> d;
  std::vector<double> rp, rm;
  for (int k = 0; k < 3; ++k) {
    d.push_back(ArsDirection(77, 0, k, Eigen::VectorXd::Ones(4)));
    rp.push_back(p.Value(theta + 0.1 * d[k]));
    rm.push_back(p.Value(theta - 0.1 * d[k]));
  }
  // The top 2 by max(r+, r-), found here by brute force.
  int worst = 0;
  for (int k = 1; k < 3; ++k)
    if (std::max(rp[k], rm[k]) < std::max(rp[worst], rm[worst])) worst = k;
  double mean = 0, sq = 0;
  for (int k = 0; k < 3; ++k)
    if (k != worst) mean += (rp[k] + rm[k]) / 4;
  for (int k = 0; k < 3; ++k)
    if (k != worst) sq += (rp[k] - mean) * (rp[k] - mean) + (rm[k] - mean) * (rm[k] - mean);
  const double sigma = std::sqrt(sq / 4);
  Eigen::VectorXd expected = theta;
  for (int k = 0; k < 3; ++k)
    if (k != worst) expected += 0.05 / (2 * sigma) * (rp[k] - rm[k]) * d[k];

  for (int i = 0; i < 4; ++i) EXPECT_NEAR(state.params[i], expected[i], 1e-14) << i;
  EXPECT_DOUBLE_EQ(r.sigma_r, sigma);
  EXPECT_NEAR(r.step_norm, (expected - theta).norm(), 1e-14);
  EXPECT_EQ(r.directions_used, 2);
  EXPECT_EQ(r.iteration, 1);
  EXPECT_EQ(r.env_steps, 6);  // one step per quadratic episode
  EXPECT_EQ(r.episodes, 6);
  EXPECT_EQ(r.eval_env_steps, 2);
  EXPECT_EQ(state.eval_episodes, 2);
  EXPECT_DOUBLE_EQ(r.eval_return, p.Value(state.params));
  EXPECT_DOUBLE_EQ(r.eval_progress, 1.0 / (1.0 - p.Value(state.params)));
  EXPECT_EQ(r.eval_success, 0.0);
  EXPECT_DOUBLE_EQ(r.perturbed_return_max, std::max({rp[0], rp[1], rp[2], rm[0], rm[1], rm[2]}));
  EXPECT_DOUBLE_EQ(r.perturbed_return_min, std::min({rp[0], rp[1], rp[2], rm[0], rm[1], rm[2]}));
  EXPECT_NEAR(r.perturbed_return_mean, (rp[0] + rp[1] + rp[2] + rm[0] + rm[1] + rm[2]) / 6, 1e-14);

  const std::vector<double> row = r.CsvRow();
  ASSERT_EQ(row.size(), IterationReport::CsvHeader().size());
  EXPECT_EQ(IterationReport::CsvHeader()[8], "eval_return");
  EXPECT_EQ(row[8], r.eval_return);
  EXPECT_EQ(r.ProgressLine().rfind("iter 1  steps 6  eval ", 0), 0u) << r.ProgressLine();
}

TEST(RunArsIteration, FrozenCoordinatesStayBitForBitUnchanged) {
  const QuadraticProblem base = QuadraticProblem::Random(6, 5);
  Eigen::VectorXd mask(6);
  mask << 1, 0, 1, 0, 0, 1;
  const QuadraticProblem p(base.a(), base.optimum(), mask);
  ArsOptions o;
  o.version = ArsVersion::kV1;
  o.num_directions = 4;
  o.top_directions = 2;
  o.step_size = 0.2;
  Eigen::VectorXd start(6);
  start << 0.3, -0.0, 1e-300, 0.1 + 0.2, -7.5, 2.0;  // -0.0 and a denormal-adjacent value
  ArsState state = InitialArsState(p, start);
  ThreadExecutor exec(1);
  for (int i = 0; i < 20; ++i) RunArsIteration(o, p, exec, &state);
  for (int i = 0; i < 6; ++i) {
    if (mask[i] == 0)
      EXPECT_TRUE(SameBits(state.params[i], start[i])) << i;
    else
      EXPECT_NE(state.params[i], start[i]) << i;
  }
}

TEST(RunArsIteration, NoStepWhenTheReturnIsFlat) {
  const QuadraticProblem p(Eigen::MatrixXd::Zero(2, 2), Eigen::Vector2d(1, 1));
  ArsOptions o;
  o.version = ArsVersion::kV1;
  ArsState state = InitialArsState(p, Eigen::Vector2d(0.25, 0.5));
  ThreadExecutor exec(1);
  const IterationReport r = RunArsIteration(o, p, exec, &state);
  EXPECT_TRUE(r.update_skipped);
  EXPECT_EQ(r.step_norm, 0.0);
  EXPECT_EQ(state.params, Eigen::Vector2d(0.25, 0.5));
  EXPECT_EQ(state.iteration, 1);
}

TEST(RunArsIteration, V2MergesTheObservationsOfAllPerturbedEpisodesOnly) {
  const LqrProblem p(LqrSystem::DoubleIntegrator(1, 0.1, 0.1, 30));
  ArsOptions o;
  o.num_directions = 5;
  o.top_directions = 2;
  o.eval_episodes = 3;
  ThreadExecutor exec(2);
  ArsState state = InitialArsState(p);
  RunArsIteration(o, p, exec, &state);
  EXPECT_EQ(state.obs_stats.count(), 2 * 5 * 30);  // all 10 perturbed episodes, no evaluation
  EXPECT_EQ(state.env_steps, 2 * 5 * 30);
  EXPECT_EQ(state.eval_env_steps, 3 * 30);

  // The merge order is (direction, +/-): recompute it by hand.
  ArsState fresh = InitialArsState(p);
  const ObsNormalisation id{Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()};
  RunningStats expected(2);
  for (int k = 0; k < 5; ++k)
    for (int sign : {+1, -1}) {
      const Eigen::VectorXd theta =
          fresh.params + sign * o.noise_std * ArsDirection(o.seed, 0, k, Eigen::Vector2d::Ones());
      expected.Merge(p.Evaluate(theta, id, ArsPairEpisodeSeed(o, 0, k, sign), true).obs_stats);
    }
  EXPECT_TRUE(SameBits(state.obs_stats.mean(), expected.mean()));
  EXPECT_TRUE(SameBits(state.obs_stats.m2(), expected.m2()));

  o.version = ArsVersion::kV1;
  ArsState v1 = InitialArsState(p);
  RunArsIteration(o, p, exec, &v1);
  EXPECT_EQ(v1.obs_stats.count(), 0);
}

// ---------------------------------------------------------------------------
// Learning
// ---------------------------------------------------------------------------

TEST(Ars, V1ConvergesOnAQuadratic) {
  // 10 parameters from 0, |theta*| between 1.7 and 4.1 over these instances:
  // within 1e-6 of the optimum in 200 iterations (measured: 1e-7 at worst).
  for (uint64_t instance = 1; instance <= 5; ++instance) {
    const QuadraticProblem p = QuadraticProblem::Random(10, instance);
    ArsOptions o;
    o.version = ArsVersion::kV1;
    o.use_top_directions = false;
    o.num_directions = 8;
    o.step_size = 0.02;
    o.noise_std = 0.05;
    o.eval_episodes = 0;
    ThreadExecutor exec(1);
    ArsState state = InitialArsState(p);
    for (int i = 0; i < 200; ++i) RunArsIteration(o, p, exec, &state);
    EXPECT_LT((state.params - p.optimum()).norm(), 1e-6) << "instance " << instance;
  }
}

TEST(Ars, V2TopDirectionsNearsTheRiccatiOptimumOnAnLqr) {
  // Two double-integrator axes (8 gains + 2 offsets), 50 steps: within 2 % of
  // the cost of the Riccati gain in 400 iterations (measured 0.4 % to 1.2 %
  // over eight seeds).
  const LqrProblem p(LqrSystem::DoubleIntegrator(2, 0.1, 0.1, 50), /*with_bias=*/true);
  ArsOptions o;
  o.version = ArsVersion::kV2;
  o.use_top_directions = true;
  o.num_directions = 16;
  o.top_directions = 8;
  o.step_size = 0.1;
  o.noise_std = 0.05;
  o.eval_episodes = 0;
  ThreadExecutor exec(1);
  ArsState state = InitialArsState(p);
  const ObsNormalisation id{Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4)};
  Eigen::VectorXd riccati = Eigen::VectorXd::Zero(10);
  const Eigen::MatrixXd k = p.RiccatiGain();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j) riccati[i * 4 + j] = -k(i, j);
  const double optimal = p.ExpectedReturn(riccati, id);
  for (int i = 0; i < 400; ++i) RunArsIteration(o, p, exec, &state);
  const ObsNormalisation norm = NormalisationFor(o.version, state.obs_stats, 4);
  const double learned = p.ExpectedReturn(state.params, norm);
  EXPECT_GT(learned, 1.02 * optimal);  // returns are negative costs
  EXPECT_LE(learned, p.OptimalFiniteHorizonReturn());
  // V2 was active: every perturbed state went into the normaliser, whose
  // scales are no longer the identity's.
  EXPECT_EQ(state.obs_stats.count(), 400 * 2 * 16 * 50);
  EXPECT_LT(norm.std.maxCoeff(), 0.8);
}

TEST(Ars, SameResultsWithOneAndTwoThreads) {
  const LqrProblem p(LqrSystem::DoubleIntegrator(2, 0.1, 0.1, 50));
  ArsOptions o;
  o.num_directions = 6;
  o.top_directions = 3;
  o.eval_episodes = 3;
  o.pair_shares_episode_seed = false;
  ThreadExecutor one(1), two(2);
  ArsState a = InitialArsState(p), b = InitialArsState(p);
  for (int i = 0; i < 15; ++i) {
    const IterationReport ra = RunArsIteration(o, p, one, &a);
    const IterationReport rb = RunArsIteration(o, p, two, &b);
    ExpectSameReport(ra, rb);
  }
  EXPECT_TRUE(SameBits(a.params, b.params));
  EXPECT_TRUE(SameBits(a.obs_stats.mean(), b.obs_stats.mean()));
  EXPECT_TRUE(SameBits(a.obs_stats.m2(), b.obs_stats.m2()));
  EXPECT_EQ(a.obs_stats.count(), b.obs_stats.count());
}

}  // namespace
}  // namespace hrlq
