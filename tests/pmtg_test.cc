#include "control/pmtg.h"

#include <gtest/gtest.h>
#include <numbers>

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
  EXPECT_TRUE(PmtgOptions::PerLegDefaults().IsValid(&error)) << error;
}

TEST(Pmtg, InvalidOptionsNameTheField) {
  std::string error;
  PmtgOptions o = PmtgOptions::PerLegDefaults();
  o.frequency_hz.min = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("frequency_hz.min:", 0), 0u) << error;

  o = PmtgOptions::PerLegDefaults();
  o.leg_phase_offsets[2] = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("leg_phase_offsets[2]:", 0), 0u) << error;

  o = PmtgOptions::PerLegDefaults();
  o.intensity.default_value = 2.0;  // above max
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("intensity:", 0), 0u) << error;

  o = PmtgOptions::PerLegDefaults();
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

TEST(Pmtg, FrequencyCouplingOutsideZeroToOneIsRefused) {
  std::string error;
  for (double c : {-0.1, 1.5, std::nan("")}) {
    PmtgOptions o = PmtgOptions::PerLegDefaults();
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
    PmtgOptions o = PmtgOptions::PerLegDefaults();
    o.frequency_coupling = coupling;
    const Pmtg pmtg(o);
    PmtgState s = pmtg.InitialState();
    for (int k = 0; k < 500; ++k) *tg = pmtg.Step(u, &s).tg;
    Eigen::Vector4d d;
    for (int l = 0; l < 4; ++l) d[l] = std::remainder(s.phase_rad[l] - s.phase_rad[0], 2 * std::numbers::pi);
    return d;
  };
  const PmtgOptions defaults = PmtgOptions::PerLegDefaults();
  Eigen::Vector4d f;
  for (int l = 0; l < 4; ++l) f[l] = MapUnitToRange(u[8 + l], defaults.frequency_hz);
  Eigen::Vector4d initial;
  for (int l = 0; l < 4; ++l)
    initial[l] = std::remainder(2 * std::numbers::pi * (defaults.leg_phase_offsets[l] - defaults.leg_phase_offsets[0]),
                                2 * std::numbers::pi);

  TgParameters tg;
  const Eigen::Vector4d coupled = offsets_after(1.0, &tg);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(tg.frequency_hz[l], f.mean()) << l;
    EXPECT_NEAR(std::remainder(coupled[l] - initial[l], 2 * std::numbers::pi), 0.0, 1e-9) << l;
  }
  const Eigen::Vector4d free = offsets_after(0.0, &tg);
  EXPECT_EQ(tg.frequency_hz, f);
  double drift = 0;
  for (int l = 1; l < 4; ++l)
    drift = std::max(drift, std::abs(std::remainder(free[l] - initial[l], 2 * std::numbers::pi)));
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
  EXPECT_EQ(PmtgOptions::PerLegDefaults().leg_phase_offsets, *GaitPhaseOffsets("trot"));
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
  PmtgOptions o = PmtgOptions::PerLegDefaults();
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
  Pmtg pmtg{PmtgOptions::PerLegDefaults()};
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
  const PmtgOptions o = PmtgOptions::PerLegDefaults();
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
  PmtgOptions o = PmtgOptions::PerLegDefaults();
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
  const PmtgOptions o = PmtgOptions::PerLegDefaults();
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
  Pmtg pmtg{PmtgOptions::PerLegDefaults()};
  PmtgState s = pmtg.InitialState();
  Vec16 u = Vec16::Constant(std::nan(""));
  const PmtgOutput out = pmtg.Step(u, &s);
  EXPECT_TRUE(out.motor_angles.allFinite());
  EXPECT_TRUE(s.phase_rad.allFinite());
}

TEST(Pmtg, ObservationIsSinAndCosPerLeg) {
  Pmtg pmtg{PmtgOptions::PerLegDefaults()};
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
  Pmtg pmtg{PmtgOptions::PerLegDefaults()};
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

// ---- tg_simple: the trajectory generator as its authors published it ----

TEST(TgSimple, DefaultsAreThePapersCounts) {
  const PmtgOptions o;
  EXPECT_EQ(o.generator, TgGenerator::kTgSimple);
  EXPECT_EQ(GroupCount(o.integrator_coupling), 4);      // an 8-D TG state
  EXPECT_EQ(GroupCount(o.walking_height_coupling), 2);  // 2 walking heights
  EXPECT_TRUE(o.variable_swing_stance);                 // a modulated ratio
  EXPECT_EQ(o.ParameterCount(), 8);                     // 4 + 1 + 2 + 1
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  // The public bounds, in our units where they differ.
  EXPECT_EQ(o.time_scale_hz.min, 0.0);
  EXPECT_EQ(o.time_scale_hz.max, 3.0);
  EXPECT_EQ(o.tg_intensity.max, 1.5);
  EXPECT_NEAR(PublicWalkingHeight(o.tg_walking_height.min), 1.0, 1e-12);
  EXPECT_NEAR(PublicWalkingHeight(o.tg_walking_height.max), -0.5, 1e-12);
  EXPECT_NEAR(o.residual_range, 0.15 * 4 / std::numbers::pi, 1e-12);
}

TEST(TgSimple, CouplingModesGroupTheLegs) {
  EXPECT_EQ(LegGroups(LegCoupling::kAllCoupled), (std::array<int, 4>{0, 0, 0, 0}));
  EXPECT_EQ(LegGroups(LegCoupling::kFrontBack), (std::array<int, 4>{0, 1, 0, 1}));
  EXPECT_EQ(LegGroups(LegCoupling::kLeftRight), (std::array<int, 4>{0, 0, 1, 1}));
  EXPECT_EQ(LegGroups(LegCoupling::kDiagonal), (std::array<int, 4>{0, 1, 1, 0}));
  EXPECT_EQ(LegGroups(LegCoupling::kDecoupled), (std::array<int, 4>{0, 1, 2, 3}));
}

TEST(TgSimple, MoreThanEightParametersAreRefused) {
  PmtgOptions o;
  o.walking_height_coupling = LegCoupling::kDecoupled;  // 4 + 1 + 4 + 1 = 10
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("walking_height_coupling:", 0), 0u) << error;
  o.integrator_coupling = LegCoupling::kDiagonal;  // 2 + 1 + 4 + 1 = 8
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

TEST(TgSimple, OutputsMapLinearlyOntoTheBounds) {
  const ParameterBounds b{0.2, 5.0};
  EXPECT_DOUBLE_EQ(MapUnitToBounds(-1, b), 0.2);
  EXPECT_DOUBLE_EQ(MapUnitToBounds(0, b), 2.6);
  EXPECT_DOUBLE_EQ(MapUnitToBounds(1, b), 5.0);
  EXPECT_DOUBLE_EQ(MapUnitToBounds(3, b), 5.0);
  EXPECT_DOUBLE_EQ(MapUnitToBounds(std::nan(""), b), 2.6);
  // One slope on both sides of zero (no kink).
  EXPECT_NEAR(MapUnitToBounds(0.5, b) - MapUnitToBounds(0, b), MapUnitToBounds(0, b) - MapUnitToBounds(-0.5, b), 1e-12);
}

TEST(TgSimple, ParametersReachTheirGroups) {
  PmtgOptions o;
  o.filter_order = 0;
  o.walking_height_coupling = LegCoupling::kLeftRight;
  const Pmtg pmtg(o);
  Vec16 u = Vec16::Zero();
  u[8] = -1;   // time scale of integrator 0 (leg FL): 0 Hz
  u[11] = 1;   // integrator 3 (leg BR): 3 Hz
  u[12] = 1;   // intensity: 1.5
  u[13] = -1;  // walking height of the left legs: min
  u[14] = 1;   // right legs: max
  u[15] = -1;  // swing/stance ratio: 0.2
  const TgParameters p = MapTgParameters(o, u);
  EXPECT_EQ(p.frequency_hz[0], 0.0);
  EXPECT_EQ(p.frequency_hz[1], 1.5);
  EXPECT_EQ(p.frequency_hz[3], 3.0);
  EXPECT_EQ(p.intensity, Eigen::Vector4d::Constant(1.5));
  EXPECT_EQ(p.walking_height[0], o.tg_walking_height.min);
  EXPECT_EQ(p.walking_height[1], o.tg_walking_height.min);
  EXPECT_EQ(p.walking_height[2], o.tg_walking_height.max);
  EXPECT_DOUBLE_EQ(p.swing_stance_ratio, 0.2);
  // A leg whose integrator has time scale 0 does not move.
  PmtgState s = pmtg.InitialState();
  const double start = s.phase_rad[0];
  for (int k = 0; k < 50; ++k) pmtg.Step(u, &s);
  EXPECT_EQ(s.phase_rad[0], start);
  EXPECT_NE(s.phase_rad[3], PmtgState{}.phase_rad[3]);
}

TEST(TgSimple, CoupledLegsKeepTheirPhaseOffset) {
  PmtgOptions o;
  o.integrator_coupling = LegCoupling::kFrontBack;  // 2 + 1 + 2 + 1 = 6 parameters
  o.filter_order = 0;
  const Pmtg pmtg(o);
  Rng rng(3);
  PmtgState s = pmtg.InitialState();
  for (int k = 0; k < 400; ++k) pmtg.Step(RandomAction(rng, -1, 1), &s);
  // Legs 0 and 2 share an integrator; the trot puts them half a cycle apart
  // (in cycles of the asymmetric integrator, so compare after a whole cycle:
  // the offset AdvancePhase gives from leg 0's phase).
  EXPECT_NEAR(s.phase_rad[2], AdvancePhase(s.phase_rad[0], 0.5, s.swing_stance_ratio), 1e-9);
  EXPECT_NEAR(s.phase_rad[3], AdvancePhase(s.phase_rad[1], 0.5, s.swing_stance_ratio), 1e-9);
}

TEST(TgSimple, FilterIsAButterworthLowPassAtItsCutOff) {
  PmtgOptions o;  // order 1, 3 Hz, at the 6 ms control period
  const Pmtg pmtg(o);
  // A sine at the cut-off comes out at 1/sqrt(2) of its amplitude (the
  // bilinear transform with pre-warping puts -3 dB exactly there); one at a
  // tenth of it passes almost whole; one at 30 Hz is cut to a tenth or less.
  const auto gain = [&](double f_hz) {
    PmtgState s = pmtg.InitialState();
    double peak = 0;
    const int n = 5000;
    for (int k = 0; k < n; ++k) {
      Vec16 u = Vec16::Zero();
      u[12] = 0.5 * std::sin(2 * std::numbers::pi * f_hz * k * o.control_period_s);  // intensity
      pmtg.Step(u, &s);
      if (k > n / 2) peak = std::max(peak, std::abs(s.filter_out1[12]));
    }
    return peak / 0.5;
  };
  EXPECT_NEAR(gain(3.0), 1 / std::sqrt(2.0), 0.01);
  EXPECT_GT(gain(0.3), 0.99);
  EXPECT_LT(gain(30.0), 0.11);
  // Order 2 falls off faster above the cut-off, same -3 dB point.
  PmtgOptions o2;
  o2.filter_order = 2;
  const Pmtg pmtg2(o2);
  PmtgState s = pmtg2.InitialState();
  double peak = 0;
  for (int k = 0; k < 5000; ++k) {
    Vec16 u = Vec16::Zero();
    u[12] = 0.5 * std::sin(2 * std::numbers::pi * 30.0 * k * o.control_period_s);
    pmtg2.Step(u, &s);
    if (k > 2500) peak = std::max(peak, std::abs(s.filter_out1[12]));
  }
  EXPECT_LT(peak / 0.5, 0.02);
}

TEST(TgSimple, IntensityRisesAtItsCapAndFallsAtOnce) {
  PmtgOptions o;
  o.filter_order = 0;
  const Pmtg pmtg(o);
  PmtgState s = pmtg.InitialState();
  Vec16 u = Vec16::Zero();
  u[12] = -1;  // intensity 0: falls from the controller's 1 in one step
  pmtg.Step(u, &s);
  EXPECT_EQ(s.intensity, 0.0);
  u[12] = 1;  // 1.5: rises by 0.1 per step
  for (int k = 1; k <= 15; ++k) {
    const PmtgOutput out = pmtg.Step(u, &s);
    EXPECT_NEAR(out.tg.intensity[0], std::min(1.5, 0.1 * k), 1e-12) << k;
  }
}

TEST(TgSimple, MirrorSwapsLeftAndRightGroups) {
  Rng rng(5);
  for (LegCoupling wh : {LegCoupling::kFrontBack, LegCoupling::kLeftRight, LegCoupling::kDiagonal}) {
    PmtgOptions o;
    o.walking_height_coupling = wh;
    const Pmtg pmtg(o);
    Eigen::VectorXd u = RandomAction(rng, -1, 1);
    Eigen::VectorXd m = u;
    pmtg.MirrorAction(m);
    Eigen::VectorXd mm = m;
    pmtg.MirrorAction(mm);
    EXPECT_EQ(mm, u);         // an involution
    EXPECT_EQ(m[0], u[4]);    // FL residual <- FR's
    EXPECT_EQ(m[8], u[10]);   // time scale FL <- FR's (decoupled)
    EXPECT_EQ(m[9], u[11]);   // BL <- BR
    EXPECT_EQ(m[12], u[12]);  // one intensity
    EXPECT_EQ(m[15], u[15]);  // swing/stance ratio
    if (wh == LegCoupling::kFrontBack) {
      EXPECT_EQ(m[13], u[13]);
      EXPECT_EQ(m[14], u[14]);
    } else {
      EXPECT_EQ(m[13], u[14]);
      EXPECT_EQ(m[14], u[13]);
    }
  }
}

TEST(TgSimple, OutputStaysWithinTheDocumentedBounds) {
  Rng rng(11);
  for (int filter : {0, 1, 2}) {
    PmtgOptions o;
    o.filter_order = filter;
    const Pmtg pmtg(o);
    const PmtgBounds b = ComputePmtgBounds(o);
    PmtgState s = pmtg.InitialState();
    for (int k = 0; k < 2000; ++k) {
      const PmtgOutput out = pmtg.Step(RandomAction(rng, -3, 3), &s);
      for (int l = 0; l < kNumLegs; ++l) {
        EXPECT_LE(std::abs(out.legs.swing[l]), b.max_abs_swing + 1e-12);
        EXPECT_GE(out.legs.extension[l], b.min_extension - 1e-12);
        EXPECT_LE(out.legs.extension[l], b.max_extension + 1e-12);
      }
      EXPECT_TRUE(out.motor_angles.allFinite());
    }
  }
}

TEST(TgSimple, OutputNamesListEveryParameter) {
  PmtgOptions o;
  o.integrator_coupling = LegCoupling::kAllCoupled;
  o.walking_height_coupling = LegCoupling::kAllCoupled;
  const std::vector<std::string> names = Pmtg(o).OutputNames();
  ASSERT_EQ(names.size(), 16u);
  EXPECT_EQ(names[8], "time_scale_hz[0]");
  EXPECT_EQ(names[9], "intensity");
  EXPECT_EQ(names[10], "walking_height[0]");
  EXPECT_EQ(names[11], "swing_stance_ratio");
  EXPECT_EQ(names[12], "unused");
  EXPECT_EQ(o.ParameterCount(), 4);
}

}  // namespace
}  // namespace hrlq
