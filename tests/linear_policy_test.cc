#include "control/linear_policy.h"

#include <gtest/gtest.h>

#include "core/random.h"

namespace hrlq {
namespace {

Eigen::VectorXd RandomVector(int n, uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = rng.Normal();
  return v;
}

TEST(LinearPolicy, ZeroPolicyOutputsZero) {
  LinearPolicy p(5, 3, true);
  EXPECT_EQ(p.NumParameters(), 18);
  Eigen::VectorXd y(3);
  p.Apply(RandomVector(5, 1), y);
  EXPECT_EQ(y, Eigen::VectorXd::Zero(3));
}

TEST(LinearPolicy, AppliesWeightsAndBias) {
  LinearPolicy p(2, 2, true);
  RowMatrixXd w(2, 2);
  w << 1, 2, 3, 4;
  p.SetWeights(w);
  p.SetBias(Eigen::Vector2d(0.5, -1));
  Eigen::VectorXd y(2);
  p.Apply(Eigen::Vector2d(1, -1), y);
  EXPECT_EQ(y, Eigen::Vector2d(1 - 2 + 0.5, 3 - 4 - 1));
}

TEST(LinearPolicy, FlatParametersAreRowMajorThenBias) {
  LinearPolicy p(4, 3, true);
  const Eigen::VectorXd theta = RandomVector(p.NumParameters(), 2);
  p.SetParameters(theta);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(p.weights()(r, c), theta[r * 4 + c]);
  EXPECT_EQ(p.bias(), theta.tail(3));
  Eigen::VectorXd back(p.NumParameters());
  p.GetParameters(back);
  EXPECT_EQ(back, theta);  // bit for bit
}

TEST(LinearPolicy, WithoutBiasHasOnlyWeights) {
  LinearPolicy p(4, 3, false);
  EXPECT_EQ(p.NumParameters(), 12);
  p.SetParameters(RandomVector(12, 3));
  EXPECT_EQ(p.bias(), Eigen::VectorXd::Zero(3));
}

TEST(LinearPolicy, NormaliseObservation) {
  Eigen::VectorXd z(3);
  NormaliseObservation(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 0, -1), Eigen::Vector3d(2, 4, 0.5), z);
  EXPECT_EQ(z, Eigen::Vector3d(0, 0.5, 8));
}

TEST(ParameterLayout, BlocksMasksAndPrefixes) {
  ParameterLayout layout;
  layout.Append("high_level.weights", 20);
  layout.Append("low_level.weights", 256);
  layout.Append("low_level.bias", 16);
  layout.Append("low_level_extra", 2);  // shares a prefix string, not a block prefix
  EXPECT_EQ(layout.size(), 294);
  ASSERT_NE(layout.Find("low_level.bias"), nullptr);
  EXPECT_EQ(layout.Find("low_level.bias")->offset, 276);
  EXPECT_EQ(layout.Find("low_level.weights")->offset, 20);
  EXPECT_EQ(layout.Find("nope"), nullptr);

  const Eigen::VectorXd low = layout.MaskOf({"low_level"});
  EXPECT_EQ(low.head(20).sum(), 0);
  EXPECT_EQ(low.segment(20, 272).sum(), 272);
  EXPECT_EQ(low.tail(2).sum(), 0);
  const Eigen::VectorXd free = layout.FreeMask({"low_level"});
  EXPECT_EQ(free + low, Eigen::VectorXd::Ones(294));
  EXPECT_EQ(layout.MaskOf({"low_level.bias"}).sum(), 16);
}

}  // namespace
}  // namespace hrlq
