#include "control/expert_reward.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace hrlq {
namespace {

constexpr double kDt = 0.006;

TEST(ExpertReward, DefaultsAreValidAndFollowThePaper) {
  ExpertRewardOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  EXPECT_EQ(o.window_steps, 50);
  EXPECT_EQ(o.control_period_s, kDt);
  o.window_steps = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("window_steps:", 0), 0u);
  try {
    ExpertSteeringReward r(o, 0.5);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "window_steps");
  }
  EXPECT_THROW(ExpertSteeringReward(ExpertRewardOptions{}, 1.5), InputError);
}

TEST(ExpertReward, CommandIsUniformAndDeterministicInTheSeed) {
  EXPECT_EQ(SampleSteeringCommand(42), SampleSteeringCommand(42));
  EXPECT_NE(SampleSteeringCommand(42), SampleSteeringCommand(43));
  double sum = 0, lo = 1, hi = -1;
  int below_half = 0;
  const int n = 4000;
  for (uint64_t seed = 0; seed < n; ++seed) {
    const double l = SampleSteeringCommand(seed);
    ASSERT_GE(l, -1.0);
    ASSERT_LE(l, 1.0);
    sum += l;
    lo = std::min(lo, l);
    hi = std::max(hi, l);
    below_half += std::abs(l) < 0.5;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.05);
  EXPECT_LT(lo, -0.99);
  EXPECT_GT(hi, 0.99);
  EXPECT_NEAR(below_half / double(n), 0.5, 0.03);
  const ExpertEpisode e = MakeExpertEpisode(ExpertRewardOptions{}, 42);
  EXPECT_EQ(e.command, SampleSteeringCommand(42));
  EXPECT_EQ(e.episode_steps, 1000);
}

TEST(ExpertReward, StraightForwardIsRewardedAlongTheHeadingAndCapped) {
  ExpertRewardOptions o;
  ExpertSteeringReward r(o, 0.5);
  r.Reset(0, 0, 0);
  ExpertRewardTerms t = r.Step(0.001, 0, 0);
  EXPECT_EQ(t.steering, 0.0);
  EXPECT_EQ(t.r_steer, 0.0);  // min(0.5, 0)
  EXPECT_DOUBLE_EQ(t.r_fw, 0.001);
  EXPECT_DOUBLE_EQ(t.reward, o.alpha * 0.001);
  t = r.Step(0.011, 0, 0);  // 1 cm in a step: capped
  EXPECT_EQ(t.r_fw, o.forward_cap_m);
  t = r.Step(0.009, 0, 0);  // backwards: not capped
  EXPECT_DOUBLE_EQ(t.r_fw, -0.002);

  // Heading pi/2: moving +y is forward, moving +x is sideways.
  ExpertSteeringReward q(o, 0.5);
  q.Reset(0, 0, M_PI / 2);
  EXPECT_NEAR(q.Step(0, 0.002, M_PI / 2).r_fw, 0.002, 1e-15);
  EXPECT_NEAR(q.Step(0.002, 0.002, M_PI / 2).r_fw, 0.0, 1e-15);
}

// Options with a maximum turning rate of 1 rad/s, so that a yaw rate in rad/s
// reads directly as the steering angle theta.
ExpertRewardOptions UnitRate() {
  ExpertRewardOptions o;
  o.max_turn_rate_radps = 1.0;
  return o;
}

// Turn at a constant yaw rate for `steps` steps and return the last terms.
ExpertRewardTerms Turn(ExpertSteeringReward& r, double yaw_rate, int steps, double* yaw) {
  ExpertRewardTerms t;
  for (int k = 0; k < steps; ++k) {
    *yaw += yaw_rate * kDt;
    t = r.Step(0, 0, *yaw);
  }
  return t;
}

TEST(ExpertReward, SteeringIsCappedByTheCommandAndMirroredForLeft) {
  // Turning right (yaw decreasing) at half the maximum rate: theta = +0.5.
  for (double l : {0.3, 0.8, -0.5, 0.0}) {
    ExpertSteeringReward r(UnitRate(), l);
    r.Reset(0, 0, 0);
    double yaw = 0;
    const ExpertRewardTerms t = Turn(r, -0.5, 60, &yaw);
    EXPECT_NEAR(t.steering, 0.5, 1e-9);
    const double expected = l == 0.3 ? 0.3 : l == 0.8 ? 0.5 : -0.5;
    EXPECT_NEAR(t.r_steer, expected, 1e-9) << "l = " << l;
  }
  // Turning left at the same rate mirrors it.
  for (double l : {-0.3, -0.8, 0.5}) {
    ExpertSteeringReward r(UnitRate(), l);
    r.Reset(0, 0, 0);
    double yaw = 0;
    const ExpertRewardTerms t = Turn(r, 0.5, 60, &yaw);
    EXPECT_NEAR(t.steering, -0.5, 1e-9);
    const double expected = l == -0.3 ? 0.3 : l == -0.8 ? 0.5 : -0.5;
    EXPECT_NEAR(t.r_steer, expected, 1e-9) << "l = " << l;
  }
}

TEST(ExpertReward, SteeringIsAveragedOverTheWindowAndClipped) {
  ExpertSteeringReward r(UnitRate(), 1.0);
  r.Reset(0, 0, 0);
  double yaw = 0;
  EXPECT_NEAR(Turn(r, -0.8, 100, &yaw).steering, 0.8, 1e-9);
  // Then straight: after 25 of 50 steps half the turn is left in the window,
  // after 50 none.
  EXPECT_NEAR(Turn(r, 0.0, 25, &yaw).steering, 0.4, 1e-9);
  EXPECT_EQ(Turn(r, 0.0, 25, &yaw).steering, 0.0);
  // Faster than the maximum turning rate: clipped to 1.
  EXPECT_EQ(Turn(r, -3.0, 50, &yaw).steering, 1.0);
  // At the start of an episode the average is over the steps taken so far.
  r.Reset(0, 0, 0);
  yaw = 0;
  EXPECT_NEAR(Turn(r, -0.6, 3, &yaw).steering, 0.6, 1e-9);
}

TEST(ExpertReward, YawWrapAroundIsNotATurn) {
  ExpertSteeringReward r(UnitRate(), 0.5);
  const double start = M_PI - 0.001;
  r.Reset(0, 0, start);
  double yaw = start;
  ExpertRewardTerms t;
  for (int k = 0; k < 10; ++k) {
    yaw += 0.2 * kDt;  // left at 0.2 rad/s, crossing +pi
    t = r.Step(0, 0, std::remainder(yaw, 2 * M_PI));
  }
  EXPECT_NEAR(t.steering, -0.2, 1e-9);
}

TEST(ExpertReward, AntitheticCommandIsNegatedForTheSecondHalf) {
  ExpertRewardOptions o;
  o.episode_steps = 101;
  for (int step : {0, 49, 50, 100}) EXPECT_EQ(ExpertCommandAt(o, 0.4, step), 0.4) << step;
  o.antithetic_command = true;
  EXPECT_EQ(ExpertCommandAt(o, 0.4, 0), 0.4);
  EXPECT_EQ(ExpertCommandAt(o, 0.4, 49), 0.4);
  EXPECT_EQ(ExpertCommandAt(o, 0.4, 50), -0.4);
  EXPECT_EQ(ExpertCommandAt(o, -0.7, 100), 0.7);
}

TEST(ExpertReward, SetCommandMirrorsTheSteeringReward) {
  // A steady left turn earns the full steering reward under l = -0.5 and the
  // wrong-way penalty once the command becomes +0.5.
  ExpertSteeringReward r(ExpertRewardOptions{}, -0.5);
  r.Reset(0, 0, 0);
  double yaw = 0;
  ExpertRewardTerms t;
  for (int k = 0; k < 60; ++k) t = r.Step(0, 0, yaw += 0.6 * kDt);
  EXPECT_NEAR(t.r_steer, 0.5, 1e-9);
  r.SetCommand(0.5);
  EXPECT_EQ(r.command(), 0.5);
  t = r.Step(0, 0, yaw += 0.6 * kDt);
  EXPECT_NEAR(t.r_steer, -1.0, 1e-9);
  EXPECT_THROW(r.SetCommand(1.5), InputError);
  EXPECT_THROW(r.SetCommand(std::nan("")), InputError);
}

TEST(ExpertReward, SameTrajectorySameRewardsBitForBit) {
  auto run = [] {
    ExpertSteeringReward r(ExpertRewardOptions{}, SampleSteeringCommand(5));
    r.Reset(0, 0, 0);
    double sum = 0;
    for (int k = 0; k < 500; ++k) {
      const double yaw = 0.3 * std::sin(0.01 * k);
      sum += r.Step(0.001 * k, 0.0005 * k * std::sin(0.02 * k), yaw).reward;
    }
    return sum;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace hrlq
