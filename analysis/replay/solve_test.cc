#include "replay/solve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/random.h"

namespace hrlq::replay {
namespace {

// y_t = mu + e_t with AR(1) errors, e_t = phi e_{t-1} + sigma w_t: the least
// squares mean's sampling spread is sqrt((1 + phi) / (1 - phi)) times what
// independent residuals would give (4.4 times at phi = 0.9).
struct MeanCost {
  double y;
  template <class T>
  bool operator()(const T* mu, T* r) const {
    r[0] = mu[0] - T(y);
    return true;
  }
};

std::vector<double> Ar1(Rng& rng, int n, double phi) {
  std::vector<double> y(n);
  double e = rng.Normal() / std::sqrt(1 - phi * phi);
  for (int t = 0; t < n; ++t) {
    e = phi * e + rng.Normal();
    y[t] = e;
  }
  return y;
}

struct Fit {
  double mu = 0, iid_std = 0, block_std = 0;
  int block = 0;
};

Fit FitMean(const std::vector<double>& y) {
  Fit f;
  ceres::Problem problem;
  for (double v : y)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MeanCost, 1, 1>(new MeanCost{v}), nullptr, &f.mu);
  SolveSmallProblem(&problem, 20);
  double ss = 0;
  for (double v : y) ss += (v - f.mu) * (v - f.mu);
  const int n = static_cast<int>(y.size());
  f.iid_std = std::sqrt(ss / (n - 1) / n);
  std::vector<int> step(n);
  for (int t = 0; t < n; ++t) step[t] = t;
  const BlockBootstrap b = BlockBootstrapStd(&problem, step, 400, 3);
  EXPECT_EQ(b.std.size(), 1u);
  f.block_std = b.std.empty() ? NAN : b.std[0];
  f.block = b.block_steps;
  return f;
}

TEST(BlockBootstrap, StatesTheSpreadOfAFitWithCorrelatedResiduals) {
  constexpr int kSteps = 2000, kDatasets = 200;
  constexpr double kPhi = 0.9;
  Rng rng(11);
  std::vector<double> mus, block_stds, iid_stds;
  for (int k = 0; k < kDatasets; ++k) {
    const Fit f = FitMean(Ar1(rng, kSteps, kPhi));
    mus.push_back(f.mu);
    if (k < 20) {
      block_stds.push_back(f.block_std);
      iid_stds.push_back(f.iid_std);
      EXPECT_GT(f.block, 15);  // three of the errors' correlation lengths (about 10 steps)
    }
  }
  double m = 0, s2 = 0;
  for (double v : mus) m += v / kDatasets;
  for (double v : mus) s2 += (v - m) * (v - m) / (kDatasets - 1);
  const double truth = std::sqrt(s2);
  double block = 0, iid = 0;
  for (size_t i = 0; i < block_stds.size(); ++i) {
    block += block_stds[i] / block_stds.size();
    iid += iid_stds[i] / iid_stds.size();
  }
  // Seen: truth 0.225 (theory 0.224), block bootstrap 0.203, independent 0.051.
  EXPECT_GT(block, 0.8 * truth) << "truth " << truth << ", block " << block << ", iid " << iid;
  EXPECT_LT(block, 1.2 * truth) << "truth " << truth << ", block " << block << ", iid " << iid;
  EXPECT_LT(iid, 0.4 * truth);
}

// Independent residuals: the block is short and the bootstrap agrees with
// the independent-residual formula.
TEST(BlockBootstrap, AgreesWithTheIndependentFormulaOnIndependentResiduals) {
  Rng rng(5);
  const Fit f = FitMean(Ar1(rng, 2000, 0.0));
  EXPECT_LE(f.block, 3);
  EXPECT_NEAR(f.block_std / f.iid_std, 1.0, 0.15);
}

}  // namespace
}  // namespace hrlq::replay
