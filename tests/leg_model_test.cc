#include "sim/leg_model.h"

#include <gtest/gtest.h>

#include "core/random.h"

namespace hrlq {
namespace {

TEST(LegModel, ResetPoseIsSwingZeroExtensionHalf) {
  LegPose p;
  p.extension.setConstant(0.5);
  const Vec8 a = LegToMotorAngles(p);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(a[i], M_PI / 2, 1e-15) << i;
}

TEST(LegModel, MatchesThePublicFormulaByHand) {
  // Leg 2 (front right), swing 0.4, extension -0.2:
  // motor 4: pi - pi/4 (1.3) - pi/4 0.4;  motor 5: pi - pi/4 (1.3) + pi/4 0.4.
  LegPose p;
  p.swing[2] = 0.4;
  p.extension[2] = -0.2;
  const Vec8 a = LegToMotorAngles(p);
  EXPECT_NEAR(a[4], M_PI - M_PI / 4 * 1.3 - M_PI / 4 * 0.4, 1e-15);
  EXPECT_NEAR(a[5], M_PI - M_PI / 4 * 1.3 + M_PI / 4 * 0.4, 1e-15);
  // Leg 0 (front left) with the same values has the opposite swing signs.
  p = LegPose();
  p.swing[0] = 0.4;
  p.extension[0] = -0.2;
  const Vec8 b = LegToMotorAngles(p);
  EXPECT_NEAR(b[0], M_PI - M_PI / 4 * 1.3 + M_PI / 4 * 0.4, 1e-15);
  EXPECT_NEAR(b[1], M_PI - M_PI / 4 * 1.3 - M_PI / 4 * 0.4, 1e-15);
}

TEST(LegModel, InverseRoundTrips) {
  Rng rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    LegPose p;
    for (int l = 0; l < 4; ++l) {
      p.swing[l] = rng.Uniform(-1.5, 1.5);
      p.extension[l] = rng.Uniform(-1.5, 1.5);
    }
    const LegPose q = MotorAnglesToLeg(LegToMotorAngles(p));
    for (int l = 0; l < 4; ++l) {
      EXPECT_NEAR(q.swing[l], p.swing[l], 1e-12);
      EXPECT_NEAR(q.extension[l], p.extension[l], 1e-12);
    }
  }
}

}  // namespace
}  // namespace hrlq
