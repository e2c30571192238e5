#include "control/pmtg.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/random.h"

namespace hrlq {
namespace {

Vec16 RandomAction(Rng& rng, double lo, double hi) {
  Vec16 u;
  for (int i = 0; i < 16; ++i) u[i] = rng.Uniform(lo, hi);
  return u;
}

TEST(Pmtg, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(PmtgOptions{}.IsValid(&error)) << error;
}

TEST(Pmtg, InvalidOptionsNameTheField) {
  std::string error;
  PmtgOptions o;
  o.frequency_hz.min = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("frequency_hz.min:", 0), 0u) << error;

  o = {};
  o.leg_phase_offsets[2] = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("leg_phase_offsets[2]:", 0), 0u) << error;

  o = {};
  o.intensity.default_value = 2.0;  // above max
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("intensity:", 0), 0u) << error;

  o = {};
  o.swing_stance_ratio = 0.1;
  EXPECT_FALSE(o.IsValid(&error));
  try {
    Pmtg p(o, "test.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "pmtg.swing_stance_ratio");
    EXPECT_EQ(e.source(), "test.json");
  }
}

constexpr double kPi = 3.14159265358979323846;

TEST(Pmtg, FrequencyCouplingOutsideZeroToOneIsRefused) {
  std::string error;
  for (double c : {-0.1, 1.5, std::nan("")}) {
    PmtgOptions o;
    o.frequency_coupling = c;
    EXPECT_FALSE(o.IsValid(&error)) << c;
    EXPECT_EQ(error.rfind("frequency_coupling:", 0), 0u) << error;
  }
}

// Unequal frequency outputs change the gait without coupling and leave it
// alone with coupling 1; coupling c pulls each leg's frequency a fraction c of
// the way to the mean.
TEST(Pmtg, FrequencyCouplingHoldsTheLegsPhaseOffsets) {
  Vec16 u = Vec16::Zero();
  u.segment<4>(8) << -0.5, 0.2, 0.9, -1.0;
  auto offsets_after = [&](double coupling, TgParameters* tg) {
    PmtgOptions o;
    o.frequency_coupling = coupling;
    const Pmtg pmtg(o);
    PmtgState s = pmtg.InitialState();
    for (int k = 0; k < 500; ++k) *tg = pmtg.Step(u, &s).tg;
    Eigen::Vector4d d;
    for (int l = 0; l < 4; ++l) d[l] = std::remainder(s.phase_rad[l] - s.phase_rad[0], 2 * kPi);
    return d;
  };
  const PmtgOptions defaults;
  Eigen::Vector4d f;
  for (int l = 0; l < 4; ++l) f[l] = MapUnitToRange(u[8 + l], defaults.frequency_hz);
  Eigen::Vector4d initial;
  for (int l = 0; l < 4; ++l)
    initial[l] = std::remainder(2 * kPi * (defaults.leg_phase_offsets[l] - defaults.leg_phase_offsets[0]), 2 * kPi);

  TgParameters tg;
  const Eigen::Vector4d coupled = offsets_after(1.0, &tg);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(tg.frequency_hz[l], f.mean()) << l;
    EXPECT_NEAR(std::remainder(coupled[l] - initial[l], 2 * kPi), 0.0, 1e-9) << l;
  }
  const Eigen::Vector4d free = offsets_after(0.0, &tg);
  EXPECT_EQ(tg.frequency_hz, f);
  double drift = 0;
  for (int l = 1; l < 4; ++l) drift = std::max(drift, std::abs(std::remainder(free[l] - initial[l], 2 * kPi)));
  EXPECT_GT(drift, 1.0);  // 3 s at frequencies 0.5 Hz apart or more
  offsets_after(0.25, &tg);
  for (int l = 0; l < 4; ++l) EXPECT_NEAR(tg.frequency_hz[l], 0.75 * f[l] + 0.25 * f.mean(), 1e-12) << l;
}

TEST(Pmtg, MapUnitToRangeIsPiecewiseLinearAroundTheDefault) {
  const ParameterRange r{0.0, 2.5, 3.0};
  EXPECT_EQ(MapUnitToRange(-1, r), 0.0);
  EXPECT_EQ(MapUnitToRange(0, r), 2.5);
  EXPECT_EQ(MapUnitToRange(1, r), 3.0);
  EXPECT_DOUBLE_EQ(MapUnitToRange(0.5, r), 2.75);
  EXPECT_DOUBLE_EQ(MapUnitToRange(-0.5, r), 1.25);
  EXPECT_EQ(MapUnitToRange(7, r), 3.0);   // clipped
  EXPECT_EQ(MapUnitToRange(-7, r), 0.0);  // clipped
  EXPECT_EQ(MapUnitToRange(std::nan(""), r), 2.5);
}

TEST(Pmtg, NamedGaits) {
  EXPECT_EQ(*GaitPhaseOffsets("walk"), Eigen::Vector4d(0, 0.25, 0.5, 0.75));
  EXPECT_EQ(*GaitPhaseOffsets("trot"), Eigen::Vector4d(0, 0.5, 0.5, 0));
  EXPECT_FALSE(GaitPhaseOffsets("gallop").has_value());
  for (const auto& name : GaitNames()) EXPECT_TRUE(GaitPhaseOffsets(name).has_value()) << name;
  // The default is the trot.
  EXPECT_EQ(PmtgOptions{}.leg_phase_offsets, *GaitPhaseOffsets("trot"));
}

TEST(Pmtg, AdvancePhaseSymmetric) {
  EXPECT_NEAR(AdvancePhase(0, 0.1, 1.0), 0.2 * M_PI, 1e-15);
  EXPECT_NEAR(AdvancePhase(1.9 * M_PI, 0.1, 1.0), 0.1 * M_PI, 1e-12);  // wraps
  EXPECT_EQ(AdvancePhase(1.0, 0.0, 1.0), 1.0);
}

TEST(Pmtg, AdvancePhaseAsymmetricSpendsRatioInStance) {
  // Ratio 3: stance (phase [0, pi)) lasts 3/4 of a cycle, swing 1/4.
  const double r = 3.0;
  EXPECT_NEAR(AdvancePhase(0, 0.375, r), 0.5 * M_PI, 1e-12);
  EXPECT_NEAR(AdvancePhase(0, 0.75, r), M_PI, 1e-12);
  EXPECT_NEAR(AdvancePhase(0, 0.875, r), 1.5 * M_PI, 1e-12);
  // Across the stance/swing boundary in one call.
  EXPECT_NEAR(AdvancePhase(0.5 * M_PI, 0.5, r), 1.5 * M_PI, 1e-12);
  // A whole cycle comes back, from anywhere, for any ratio.
  for (double ratio : {0.2, 1.0, 2.5, 5.0})
    for (double phase : {0.0, 1.0, M_PI, 4.0, 6.2})
      EXPECT_NEAR(std::remainder(AdvancePhase(phase, 1.0, ratio) - phase, 2 * M_PI), 0.0, 1e-12)
          << ratio << " " << phase;
}

// After 1 / f seconds the TG output repeats (and is not constant).
void ExpectPeriodic(double ratio) {
  PmtgOptions o;
  o.swing_stance_ratio = ratio;
  const int n = 125;  // steps per cycle
  o.frequency_hz.default_value = 1.0 / (n * o.control_period_s);
  Pmtg pmtg(o);
  PmtgState s = pmtg.InitialState();
  const Vec16 zero = Vec16::Zero();
  std::vector<Vec8> angles;
  for (int k = 0; k < 3 * n; ++k) angles.push_back(pmtg.Step(zero, &s).motor_angles);
  double variation = 0;
  for (int k = 0; k < 2 * n; ++k) {
    EXPECT_NEAR((angles[k + n] - angles[k]).cwiseAbs().maxCoeff(), 0.0, 1e-9) << "step " << k;
    variation = std::max(variation, (angles[k] - angles[0]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(variation, 0.2);
  // And the phases are back where they started after every cycle.
  PmtgState s2 = pmtg.InitialState();
  for (int k = 0; k < n; ++k) pmtg.Step(zero, &s2);
  for (int l = 0; l < 4; ++l) {
    const double d = std::remainder(s2.phase_rad[l] - pmtg.InitialState().phase_rad[l], 2 * M_PI);
    EXPECT_NEAR(d, 0.0, 1e-9);
  }
}

TEST(Pmtg, OutputRepeatsAfterOnePeriod) { ExpectPeriodic(1.0); }
TEST(Pmtg, OutputRepeatsAfterOnePeriodAsymmetric) { ExpectPeriodic(2.5); }

TEST(Pmtg, PolicyFrequencyOutputSetsTheCycleCount) {
  Pmtg pmtg{PmtgOptions{}};
  PmtgState s = pmtg.InitialState();
  Vec16 u = Vec16::Zero();
  u.segment<4>(8).setConstant(1.0);  // every leg at 3 Hz
  const int steps = 1000;            // 6 s -> 18 cycles
  int wraps = 0;
  double last = s.phase_rad[0];
  for (int k = 0; k < steps; ++k) {
    pmtg.Step(u, &s);
    if (s.phase_rad[0] < last) ++wraps;
    last = s.phase_rad[0];
  }
  EXPECT_EQ(wraps, 18);
  // Frequency -1 maps to 0 Hz: the phases stand still.
  u.segment<4>(8).setConstant(-1.0);
  const PmtgState before = s;
  pmtg.Step(u, &s);
  EXPECT_EQ(s.phase_rad, before.phase_rad);
}

TEST(Pmtg, ZeroActionRunsTheDefaultGait) {
  const PmtgOptions o;
  Pmtg pmtg(o);
  PmtgState s = pmtg.InitialState();
  const PmtgOutput out = pmtg.Step(Vec16::Zero(), &s);
  EXPECT_EQ(out.tg.frequency_hz, Eigen::Vector4d::Constant(o.frequency_hz.default_value));
  EXPECT_EQ(out.tg.intensity, Eigen::Vector4d::Constant(o.intensity.default_value));
  EXPECT_EQ(out.residual.swing, Eigen::Vector4d::Zero());
  EXPECT_EQ(out.residual.extension, Eigen::Vector4d::Zero());
  for (int l = 0; l < 4; ++l) {
    double swing, ext;
    TrajectoryGeneratorPose(o, s.phase_rad[l], o.intensity.default_value, &swing, &ext);
    EXPECT_EQ(out.tg_pose.swing[l], swing);
    EXPECT_EQ(out.tg_pose.extension[l], ext);
  }
  EXPECT_EQ(out.motor_angles, LegToMotorAngles(out.legs));
  // Trot: diagonal legs (0 and 3, 1 and 2) move together, the pairs opposite.
  EXPECT_EQ(out.legs.swing[0], out.legs.swing[3]);
  EXPECT_EQ(out.legs.swing[1], out.legs.swing[2]);
  EXPECT_NEAR(out.legs.swing[0], -out.legs.swing[1], 1e-12);
}

TEST(Pmtg, ShapeLiftsInSwingAndSweepsBackInStance) {
  PmtgOptions o;
  double swing, ext;
  // Mid-swing (3 pi / 2): the leg is shortest (extension largest), swing 0.
  TrajectoryGeneratorPose(o, 1.5 * M_PI, 1.0, &swing, &ext);
  EXPECT_NEAR(ext, o.walking_height + o.lift_amplitude, 1e-12);
  EXPECT_NEAR(swing, 0.0, 1e-12);
  // Mid-stance (pi / 2).
  TrajectoryGeneratorPose(o, 0.5 * M_PI, 1.0, &swing, &ext);
  EXPECT_NEAR(ext, o.walking_height - o.stance_amplitude, 1e-12);
  // Stance starts with the foot in front (positive swing) and ends behind.
  double s0, s1;
  TrajectoryGeneratorPose(o, 0.0, 1.0, &s0, &ext);
  TrajectoryGeneratorPose(o, M_PI - 1e-9, 1.0, &s1, &ext);
  EXPECT_NEAR(s0, o.swing_amplitude, 1e-12);
  EXPECT_NEAR(s1, -o.swing_amplitude, 1e-9);
  // Intensity 0: standing at the walking height.
  TrajectoryGeneratorPose(o, 4.0, 0.0, &swing, &ext);
  EXPECT_EQ(swing, 0.0);
  EXPECT_EQ(ext, o.walking_height);
}

TEST(Pmtg, OutputStaysWithinTheDocumentedBounds) {
  const PmtgOptions o;
  Pmtg pmtg(o);
  const PmtgBounds b = ComputePmtgBounds(o);
  // The defaults' box, worked out by hand from the header's formula.
  EXPECT_NEAR(b.max_abs_swing, 1.5 * 0.64 + 0.15, 1e-12);
  EXPECT_NEAR(b.min_extension, 0.3 - 0.15, 1e-12);
  EXPECT_NEAR(b.max_extension, 0.3 + 0.15 + 1.5 * 1.15, 1e-12);
  EXPECT_NEAR(b.min_motor_angle_rad, M_PI - M_PI / 4 * (2.175 + 1.5 + 1.11), 1e-12);
  EXPECT_NEAR(b.max_motor_angle_rad, M_PI - M_PI / 4 * (0.15 + 1.5 - 1.11), 1e-12);

  Rng rng(7);
  PmtgState s = pmtg.InitialState();
  double max_swing = 0, max_ext = -1e9, min_ext = 1e9;
  for (int k = 0; k < 20000; ++k) {
    // Outputs beyond [-1, 1] too (clipped); extremes half of the time.
    Vec16 u = RandomAction(rng, -2, 2);
    if (k % 2) u = u.cwiseSign();
    const PmtgOutput out = pmtg.Step(u, &s);
    for (int l = 0; l < 4; ++l) {
      ASSERT_LE(std::abs(out.legs.swing[l]), b.max_abs_swing + 1e-12);
      ASSERT_GE(out.legs.extension[l], b.min_extension - 1e-12);
      ASSERT_LE(out.legs.extension[l], b.max_extension + 1e-12);
      max_swing = std::max(max_swing, std::abs(out.legs.swing[l]));
      max_ext = std::max(max_ext, out.legs.extension[l]);
      min_ext = std::min(min_ext, out.legs.extension[l]);
    }
    ASSERT_GE(out.motor_angles.minCoeff(), b.min_motor_angle_rad - 1e-12);
    ASSERT_LE(out.motor_angles.maxCoeff(), b.max_motor_angle_rad + 1e-12);
    for (int l = 0; l < 4; ++l) {
      ASSERT_GE(s.phase_rad[l], 0.0);
      ASSERT_LT(s.phase_rad[l], 2 * M_PI);
    }
  }
  // The box is tight: the extremes are (nearly) reached.
  EXPECT_GT(max_swing, 0.98 * b.max_abs_swing);
  EXPECT_GT(max_ext, b.max_extension - 0.02);
  EXPECT_LT(min_ext, b.min_extension + 0.02);
}

TEST(Pmtg, NanActionGivesFiniteMotorAngles) {
  Pmtg pmtg{PmtgOptions{}};
  PmtgState s = pmtg.InitialState();
  Vec16 u = Vec16::Constant(std::nan(""));
  const PmtgOutput out = pmtg.Step(u, &s);
  EXPECT_TRUE(out.motor_angles.allFinite());
  EXPECT_TRUE(s.phase_rad.allFinite());
}

TEST(Pmtg, ObservationIsSinAndCosPerLeg) {
  Pmtg pmtg{PmtgOptions{}};
  PmtgState s = pmtg.InitialState();
  Rng rng(3);
  for (int k = 0; k < 37; ++k) pmtg.Step(RandomAction(rng, -1, 1), &s);
  Eigen::VectorXd obs(8);
  pmtg.Observe(s, obs);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(obs[2 * l], std::sin(s.phase_rad[l]));
    EXPECT_EQ(obs[2 * l + 1], std::cos(s.phase_rad[l]));
  }
}

TEST(Pmtg, ResetRestoresTheInitialState) {
  Pmtg pmtg{PmtgOptions{}};
  const PmtgState initial = pmtg.InitialState();
  EXPECT_EQ(initial.phase_rad, Eigen::Vector4d(0, M_PI, M_PI, 0));
  Rng rng(11);
  std::vector<Vec16> actions;
  for (int k = 0; k < 200; ++k) actions.push_back(RandomAction(rng, -1, 1));

  PmtgState s = initial;
  std::vector<Vec8> first;
  for (const auto& u : actions) first.push_back(pmtg.Step(u, &s).motor_angles);
  EXPECT_NE(s.phase_rad, initial.phase_rad);
  pmtg.Reset(&s);
  EXPECT_EQ(s.phase_rad, initial.phase_rad);
  EXPECT_EQ(s.sin_phase, initial.sin_phase);
  EXPECT_EQ(s.cos_phase, initial.cos_phase);
  for (size_t k = 0; k < actions.size(); ++k)
    ASSERT_EQ(pmtg.Step(actions[k], &s).motor_angles, first[k]) << "step " << k;
}

}  // namespace
}  // namespace hrlq
