#include "steering/steering_authority.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hrlq::steering {
namespace {

AuthorityOptions Small(int steps) {
  AuthorityOptions o;
  o.steps = steps;
  o.random_samples = 2;
  o.refine_rounds = 1;
  o.refine_batch = 2;
  o.threads = 2;
  return o;
}

// The per-leg TG steers by a left/right intensity difference (raising one
// side's intensity turns the robot away from it): the levers alone find a
// turn each way, and the search never reports a worse one or a fall.
TEST(SteeringAuthority, PerLegIntensityLeversTurnBothWays) {
  const AuthorityResult r = MeasureAuthority(PmtgOptions::PerLegDefaults(), Small(400));
  EXPECT_GT(r.best_left.turn_rate_radps, 0.02) << r.best_left.label;
  EXPECT_LT(r.best_right.turn_rate_radps, -0.02) << r.best_right.label;
  EXPECT_FALSE(r.best_left.fell);
  EXPECT_FALSE(r.best_right.fell);
  EXPECT_GE(r.best_left.turn_rate_radps, r.lever_left.turn_rate_radps);
  EXPECT_LE(r.best_right.turn_rate_radps, r.lever_right.turn_rate_radps);
  // The zero output walks forward and nearly straight.
  EXPECT_GT(r.zero.speed_mps, 0.1);
  EXPECT_LT(std::abs(r.zero.turn_rate_radps), 0.02);
  // 1 zero + 16 outputs x 4 levels + 2 random + 2 x (1 mirror + 2 refine).
  EXPECT_EQ(r.candidates.size(), 1u + 64u + 2u + 6u);
}

TEST(SteeringAuthority, SameResultWhateverTheThreadCount) {
  AuthorityOptions a = Small(60), b = Small(60);
  a.threads = 1;
  b.threads = 2;
  const AuthorityResult ra = MeasureAuthority(PmtgOptions{}, a), rb = MeasureAuthority(PmtgOptions{}, b);
  ASSERT_EQ(ra.candidates.size(), rb.candidates.size());
  for (size_t i = 0; i < ra.candidates.size(); ++i) {
    EXPECT_EQ(ra.candidates[i].turn_rate_radps, rb.candidates[i].turn_rate_radps) << i;
    EXPECT_EQ(ra.candidates[i].label, rb.candidates[i].label) << i;
  }
}

TEST(SteeringAuthority, UnusedOutputsAreNotProbed) {
  PmtgOptions p;
  p.integrator_coupling = LegCoupling::kAllCoupled;
  p.walking_height_coupling = LegCoupling::kAllCoupled;  // 4 parameters: outputs 12..15 unused
  AuthorityOptions o = Small(20);
  o.random_samples = 3;
  const AuthorityResult r = MeasureAuthority(p, o);
  EXPECT_EQ(r.candidates.size(), 1u + 12u * 4u + 3u + 6u);
  for (const ConstantOutcome& c : r.candidates) EXPECT_EQ(c.u.tail<4>(), Eigen::Vector4d::Zero()) << c.label;
}

TEST(SteeringAuthority, BadOptionsNameTheFlag) {
  AuthorityOptions o;
  o.steps = 0;
  try {
    MeasureAuthority(PmtgOptions{}, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--steps");
  }
}

}  // namespace
}  // namespace hrlq::steering
