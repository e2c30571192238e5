#include "control/hierarchical_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "core/error.h"
#include "core/random.h"
#include "sim/minitaur_sim.h"
#include "sim/sim_options.h"

namespace hrlq {
namespace {

PolicySpec Spec(PolicyMethod m, int k = 4, bool hb = false, bool lb = false) {
  PolicySpec s;
  s.method = m;
  s.latent_dim = k;
  s.high_level_bias = hb;
  s.low_level_bias = lb;
  return s;
}

Eigen::VectorXd RandomVector(int n, uint64_t seed, double scale = 1.0) {
  Rng rng(seed);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = scale * rng.Normal();
  return v;
}

ObsNormalisation Identity() { return {Eigen::VectorXd::Zero(kObsStatsDim), Eigen::VectorXd::Ones(kObsStatsDim)}; }

ObsNormalisation RandomNormalisation(uint64_t seed) {
  ObsNormalisation n;
  n.mean = RandomVector(kObsStatsDim, seed, 0.3);
  n.std = RandomVector(kObsStatsDim, seed + 1).cwiseAbs().array() + 0.5;
  return n;
}

PolicyObservation RandomObservation(Rng& rng) {
  PolicyObservation o;
  o.x_m = rng.Uniform(-3, 3);
  o.y_m = rng.Uniform(-3, 3);
  o.yaw_rad = rng.Uniform(-M_PI, M_PI);
  for (int i = 0; i < 4; ++i) o.imu[i] = rng.Uniform(-0.5, 0.5);
  return o;
}

TEST(PolicySpec, DefaultsAreValidAndLatent4) {
  PolicySpec s;
  std::string error;
  EXPECT_TRUE(s.IsValid(&error)) << error;
  EXPECT_EQ(s.method, PolicyMethod::kLatent);
  EXPECT_EQ(s.latent_dim, 4);
}

TEST(PolicySpec, DimensionsOfTheThreeMethods) {
  const PolicySpec latent = Spec(PolicyMethod::kLatent, 4);
  EXPECT_EQ(latent.HighLevelInputs(), 4);
  EXPECT_EQ(latent.HighLevelOutputs(), 5);
  EXPECT_EQ(latent.LowLevelInputs(), 16);
  EXPECT_EQ(latent.LowLevelOutputs(), 16);
  EXPECT_EQ(Spec(PolicyMethod::kLatent, 2).LowLevelInputs(), 14);

  const PolicySpec expert = Spec(PolicyMethod::kExpert);
  EXPECT_EQ(expert.CommandDim(), 1);
  EXPECT_EQ(expert.HighLevelOutputs(), 2);
  EXPECT_EQ(expert.LowLevelInputs(), 13);

  const PolicySpec flat = Spec(PolicyMethod::kFlat);
  EXPECT_FALSE(flat.HasHighLevel());
  EXPECT_EQ(flat.CommandDim(), 0);
  EXPECT_EQ(flat.LowLevelInputs(), 16);
  EXPECT_EQ(flat.LowLevelOutputs(), 16);

  EXPECT_EQ(HierarchicalPolicy(latent).NumParameters(), 5 * 4 + 16 * 16);
  EXPECT_EQ(HierarchicalPolicy(expert).NumParameters(), 2 * 4 + 16 * 13);
  EXPECT_EQ(HierarchicalPolicy(flat).NumParameters(), 16 * 16);
  EXPECT_EQ(HierarchicalPolicy(Spec(PolicyMethod::kLatent, 4, true, true)).NumParameters(), 5 * 4 + 5 + 16 * 16 + 16);
}

TEST(PolicySpec, InvalidSpecThrowsNamingTheField) {
  try {
    HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 17), "flags");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "latent_dim");
    EXPECT_STREQ(e.what(), "flags: latent_dim: 17 is not in [1, 16]");
  }
  PolicySpec s;
  s.pmtg.residual_range = -1;
  try {
    HierarchicalPolicy p(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "pmtg.residual_range");
  }
  s = {};
  s.max_duration_steps = 50;
  EXPECT_THROW(HierarchicalPolicy{s}, InputError);
}

TEST(HierarchicalPolicy, LayoutBlocks) {
  const HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 4, true, false));
  const auto& b = p.layout().blocks();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].name, "high_level.weights");
  EXPECT_EQ(b[0].offset, 0);
  EXPECT_EQ(b[0].size, 20);
  EXPECT_EQ(b[1].name, "high_level.bias");
  EXPECT_EQ(b[1].offset, 20);
  EXPECT_EQ(b[1].size, 5);
  EXPECT_EQ(b[2].name, "low_level.weights");
  EXPECT_EQ(b[2].offset, 25);
  EXPECT_EQ(b[2].size, 256);
  // Freezing the low level (transfer) leaves exactly the high level free.
  EXPECT_EQ(p.layout().FreeMask({"low_level"}).sum(), 25);

  const auto& n = p.normalisation_layout().blocks();
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0].name, "high_level");
  EXPECT_EQ(n[0].size, 4);
  EXPECT_EQ(n[1].name, "low_level");
  EXPECT_EQ(n[1].offset, 4);
  EXPECT_EQ(n[1].size, 12);
  const HierarchicalPolicy flat(Spec(PolicyMethod::kFlat));
  ASSERT_EQ(flat.layout().blocks().size(), 1u);
  EXPECT_EQ(flat.normalisation_layout().blocks()[0].size, 16);
}

TEST(HierarchicalPolicy, FlatParameterRoundTripAndBlocks) {
  HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 3, true, true));
  const Eigen::VectorXd theta = RandomVector(p.NumParameters(), 5);
  p.SetParameters(theta);
  const Eigen::VectorXd back = p.GetParameters();
  ASSERT_EQ(back.size(), theta.size());
  EXPECT_EQ(0, std::memcmp(back.data(), theta.data(), sizeof(double) * theta.size()));
  // Each block is where the layout says.
  const auto* hw = p.layout().Find("high_level.weights");
  const auto& W = p.high_level().linear.weights();
  for (int r = 0; r < W.rows(); ++r)
    for (int c = 0; c < W.cols(); ++c) EXPECT_EQ(W(r, c), theta[hw->offset + r * W.cols() + c]);
  const auto* lb = p.layout().Find("low_level.bias");
  EXPECT_EQ(p.low_level().linear.bias(), theta.segment(lb->offset, lb->size));
  // WithParameters leaves the original alone.
  const HierarchicalPolicy q = p.WithParameters(Eigen::VectorXd::Zero(p.NumParameters()));
  EXPECT_EQ(p.GetParameters(), theta);
  EXPECT_EQ(q.GetParameters(), Eigen::VectorXd::Zero(p.NumParameters()));
}

TEST(Duration, ClipsAndRescales) {
  EXPECT_EQ(DurationFromOutput(-1, 100, 700), 100);
  EXPECT_EQ(DurationFromOutput(0, 100, 700), 400);
  EXPECT_EQ(DurationFromOutput(1, 100, 700), 700);
  EXPECT_EQ(DurationFromOutput(0.5, 100, 700), 550);
  EXPECT_EQ(DurationFromOutput(3, 100, 700), 700);
  EXPECT_EQ(DurationFromOutput(-3, 100, 700), 100);
  EXPECT_EQ(DurationFromOutput(std::nan(""), 100, 700), 400);
  // Rounding half away from zero: 100 + 0.5 * 1 / 2 ... = 100.5 -> 101.
  EXPECT_EQ(DurationFromOutput(0, 100, 101), 101);
  EXPECT_EQ(DurationFromOutput(-0.001, 100, 700), 400);  // 399.7
  EXPECT_EQ(DurationFromOutput(-0.002, 100, 700), 399);  // 399.4
}

TEST(HierarchicalPolicy, DecisionClipsTheLatentAndRescalesTheDuration) {
  HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 4, /*hb=*/true));
  PolicyLevel hl = p.high_level();
  hl.linear.SetBias((Eigen::VectorXd(5) << 2.0, -3.0, 0.5, -0.25, 1.7).finished());
  p.SetHighLevel(hl);
  PolicyState s = p.NewState(Identity());
  const HighLevelDecision d = p.Decide(PolicyObservation{}, &s);
  EXPECT_EQ(d.command, (Eigen::VectorXd(4) << 1.0, -1.0, 0.5, -0.25).finished());
  EXPECT_EQ(d.duration_steps, 700);
  EXPECT_EQ(s.command, d.command);
  EXPECT_EQ(s.steps_left, 700);

  hl.linear.SetBias((Eigen::VectorXd(5) << 0, 0, 0, 0, -1).finished());
  p.SetHighLevel(hl);
  EXPECT_EQ(p.Decide(PolicyObservation{}, &s).duration_steps, 100);
  hl.linear.SetBias(Eigen::VectorXd::Zero(5));
  p.SetHighLevel(hl);
  EXPECT_EQ(p.Decide(PolicyObservation{}, &s).duration_steps, 400);
}

TEST(HierarchicalPolicy, HighLevelNormalisesThePose) {
  HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 4));
  PolicyLevel hl = p.high_level();
  RowMatrixXd w = RowMatrixXd::Zero(5, 4);
  w.topRows(4).setIdentity();  // latent = normalised o_h (clipped)
  hl.linear.SetWeights(w);
  p.SetHighLevel(hl);
  const ObsNormalisation norm = RandomNormalisation(9);
  PolicyState s = p.NewState(norm);
  PolicyObservation o;
  o.x_m = 0.3;
  o.y_m = -0.2;
  o.yaw_rad = 0.7;
  o.imu << 5, 5, 5, 5;  // must not matter
  const Eigen::Vector4d oh(0.3, -0.2, std::cos(0.7), std::sin(0.7));
  const Eigen::Vector4d z = ((oh - norm.mean.head<4>()).array() / norm.std.head<4>().array()).matrix();
  const HighLevelDecision d = p.Decide(o, &s);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(d.command[i], std::clamp(z[i], -1.0, 1.0));
}

TEST(HierarchicalPolicy, LowLevelNormalisesItsSensorsButNotTheCommand) {
  HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 4));
  PolicyLevel ll = p.low_level();
  ll.linear.SetWeights(RowMatrixXd::Identity(16, 16));  // outputs = inputs z
  p.SetLowLevel(ll);
  const ObsNormalisation norm = RandomNormalisation(21);
  PolicyState s = p.NewState(norm);
  const Eigen::Vector4d command(0.1, -0.2, 0.3, -0.9);
  p.SetCommand(&s, command);
  Rng rng(4);
  const PolicyObservation o = RandomObservation(rng);
  const Eigen::VectorXd raw = p.RawObservation(o, s);
  const LowLevelAction a = p.Act(o, &s);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(a.outputs[i], (raw[4 + i] - norm.mean[4 + i]) / norm.std[4 + i]) << i;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.outputs[12 + i], command[i]);
}

TEST(HierarchicalPolicy, FlatSeesPoseAndSensorsAllNormalised) {
  HierarchicalPolicy p(Spec(PolicyMethod::kFlat));
  PolicyLevel ll = p.low_level();
  ll.linear.SetWeights(RowMatrixXd::Identity(16, 16));
  p.SetLowLevel(ll);
  const ObsNormalisation norm = RandomNormalisation(33);
  PolicyState s = p.NewState(norm);
  Rng rng(5);
  const PolicyObservation o = RandomObservation(rng);
  const Eigen::VectorXd raw = p.RawObservation(o, s);
  EXPECT_EQ(raw[0], o.x_m);
  EXPECT_EQ(raw[3], std::sin(o.yaw_rad));
  EXPECT_EQ(raw.tail(4), o.imu);
  const LowLevelAction a = p.Act(o, &s);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(a.outputs[i], (raw[i] - norm.mean[i]) / norm.std[i]) << i;
  // Step never decides for flat.
  EXPECT_FALSE(p.Step(o, &s).decided);
}

TEST(HierarchicalPolicy, ExpertTakesAScalarSteeringCommand) {
  PolicySpec spec = Spec(PolicyMethod::kExpert);
  spec.pmtg = PmtgOptions::PerLegDefaults();  // per-leg intensity outputs
  HierarchicalPolicy p(spec);
  PolicyLevel ll = p.low_level();
  RowMatrixXd w = RowMatrixXd::Zero(16, 13);
  w(12, 12) = 1;  // intensity of leg 0 follows the steering command
  ll.linear.SetWeights(w);
  p.SetLowLevel(ll);
  PolicyState s = p.NewState(Identity());
  p.SetCommand(&s, Eigen::VectorXd::Constant(1, 1.0));
  const LowLevelAction a = p.Act(PolicyObservation{}, &s);
  EXPECT_EQ(a.outputs[12], 1.0);
  EXPECT_EQ(a.pmtg.tg.intensity[0], p.spec().pmtg.intensity.max);
  EXPECT_EQ(a.pmtg.tg.intensity[1], p.spec().pmtg.intensity.default_value);
  p.SetCommand(&s, Eigen::VectorXd::Constant(1, -4.0));  // clipped
  EXPECT_EQ(s.command[0], -1.0);
}

// The mirror image (legs 0 <-> 2, 1 <-> 3) of a PMTG state (both generators;
// tg_simple with its default decoupled integrators, integrator k = leg k).
PmtgState MirroredPhases(const PmtgState& p) {
  PmtgState m = p;
  for (int leg = 0; leg < 4; ++leg) {
    const int other = (leg + 2) % 4;
    m.phase_rad[leg] = p.phase_rad[other];
    m.sin_phase[leg] = p.sin_phase[other];
    m.cos_phase[leg] = p.cos_phase[other];
    m.integrator_phase_rad[leg] = p.integrator_phase_rad[other];
    m.walking_height[leg] = p.walking_height[other];
  }
  return m;
}

// The mirror image of 16 outputs, written out here for the per-leg layout
// (independently of Pmtg::MirrorAction); tg_simple's goes through it (its
// own test is in pmtg_test.cc).
Vec16 MirroredOutputs(const PmtgOptions& o, const Vec16& u) {
  Vec16 m;
  if (o.generator == TgGenerator::kTgSimple) {
    Eigen::VectorXd x = u;
    Pmtg(o).MirrorAction(x);
    return x;
  }
  for (int leg = 0; leg < 4; ++leg) {
    const int other = (leg + 2) % 4;
    m[2 * leg] = u[2 * other];
    m[2 * leg + 1] = u[2 * other + 1];
    m[8 + leg] = u[8 + other];
    m[12 + leg] = u[12 + other];
  }
  return m;
}

TEST(HierarchicalPolicy, MirroredExpertActsAsItsOwnMirrorImage) {
  for (const PmtgOptions& tg : {PmtgOptions::PerLegDefaults(), PmtgOptions{}})
    for (bool bias : {false, true}) {
      PolicySpec spec = Spec(PolicyMethod::kExpert, 1, false, bias);
      spec.pmtg = tg;
      HierarchicalPolicy plain(spec);
      spec.low_level_mirror = true;
      HierarchicalPolicy mirrored(spec);
      plain.SetParameters(RandomVector(plain.NumParameters(), 11, 0.5));
      mirrored.SetParameters(plain.GetParameters());
      const ObsNormalisation norm = RandomNormalisation(5);
      double plain_asymmetry = 0;
      for (int trial = 0; trial < 20; ++trial) {
        Rng rng(100 + trial);
        PolicyState s = mirrored.NewState(norm), sm = mirrored.NewState(norm);
        for (int leg = 0; leg < 4; ++leg) {
          s.pmtg.phase_rad[leg] = rng.Uniform(0, 2 * M_PI);
          s.pmtg.sin_phase[leg] = std::sin(s.pmtg.phase_rad[leg]);
          s.pmtg.cos_phase[leg] = std::cos(s.pmtg.phase_rad[leg]);
        }
        sm.pmtg = MirroredPhases(s.pmtg);
        const double l = rng.Uniform(-1, 1);
        mirrored.SetCommand(&s, Eigen::VectorXd::Constant(1, l));
        mirrored.SetCommand(&sm, Eigen::VectorXd::Constant(1, -l));
        PolicyObservation o;
        for (int i = 0; i < 4; ++i) o.imu[i] = rng.Normal() * 0.2;
        PolicyObservation om = o;
        om.imu[0] = -o.imu[0];  // roll
        om.imu[2] = -o.imu[2];  // roll rate
        PolicyState p = plain.NewState(norm), pm = plain.NewState(norm);
        p.pmtg = s.pmtg;
        pm.pmtg = sm.pmtg;
        p.command = s.command;
        pm.command = sm.command;
        const Vec16 a = mirrored.Act(o, &s).outputs, am = mirrored.Act(om, &sm).outputs;
        const Vec16 want = MirroredOutputs(tg, a);
        for (int i = 0; i < 16; ++i) EXPECT_NEAR(am[i], want[i], 1e-12) << "output " << i << ", trial " << trial;
        // The unmirrored policy with the same weights is not symmetric, and
        // the mirrored one is the average of it and its mirror image.
        const Vec16 b = plain.Act(o, &p).outputs, bm = plain.Act(om, &pm).outputs;
        plain_asymmetry = std::max(plain_asymmetry, (bm - MirroredOutputs(tg, b)).cwiseAbs().maxCoeff());
        const Vec16 average = 0.5 * (b + MirroredOutputs(tg, bm));
        for (int i = 0; i < 16; ++i) EXPECT_NEAR(a[i], average[i], 1e-12) << "output " << i;
        // The TGs then advance by the mirrored parameters: the next states are
        // mirror images too.
        const PmtgState next = MirroredPhases(s.pmtg);
        for (int leg = 0; leg < 4; ++leg) EXPECT_NEAR(sm.pmtg.phase_rad[leg], next.phase_rad[leg], 1e-12);
      }
      EXPECT_GT(plain_asymmetry, 0.1);
    }
  PolicySpec latent = Spec(PolicyMethod::kLatent, 4);
  latent.low_level_mirror = true;
  EXPECT_THROW(HierarchicalPolicy{latent}, InputError);
}

// In simulation: the mirrored low level turns one way at +l and the other way
// at -l. Not by the same amount: the simulated robot is not left-right
// symmetric (the public model's legs are not mirror images of each other:
// bench/studies/study_mirror.md, "A mirror-symmetric expert low level"), so from the
// mirror image of the start (the trot with the right legs leading) the turn
// at -l is the opposite of the turn at +l in sign only.
double TurnOf(const HierarchicalPolicy& p, double command) {
  static const auto model = RobotModel::Create();
  MinitaurSim sim(model, SimOptions::Preset("default"));
  sim.Reset();
  PolicyState s = p.NewState(Identity());
  p.SetCommand(&s, Eigen::VectorXd::Constant(1, command));
  double last = sim.TrueRollPitchYaw().z(), turned = 0;
  for (int t = 0; t < 1000; ++t) {
    PolicyObservation o;
    o.imu = sim.Observe().Imu();
    sim.Step(p.Act(o, &s).motor_angles());
    EXPECT_FALSE(sim.HasFallen()) << "command " << command << ", step " << t;
    const double now = sim.TrueRollPitchYaw().z();
    turned += std::remainder(now - last, 2 * M_PI);
    last = now;
  }
  return turned;
}

TEST(HierarchicalPolicy, MirroredExpertTurnsBothWaysInSimulation) {
  PolicySpec spec = Spec(PolicyMethod::kExpert, 1);
  spec.pmtg = PmtgOptions::PerLegDefaults();  // outputs 12..15: per-leg intensity
  spec.low_level_mirror = true;
  RowMatrixXd w = RowMatrixXd::Zero(16, 13);
  w(12, 12) = 0.6;  // intensity of the front-left leg grows with the command
  w(13, 12) = 0.6;  // and of the back-left leg
  HierarchicalPolicy p(spec);
  PolicyLevel ll = p.low_level();
  ll.linear.SetWeights(w);
  p.SetLowLevel(ll);
  PolicySpec mirrored_start = spec;
  mirrored_start.pmtg.leg_phase_offsets = Eigen::Vector4d(0.5, 0.0, 0.0, 0.5);
  HierarchicalPolicy pm(mirrored_start);
  pm.SetLowLevel(ll);
  const double plus = TurnOf(p, 1.0), minus = TurnOf(pm, -1.0);
  std::printf("turn over 6 s at +1: %+.4f rad; at -1 from the mirrored start: %+.4f rad\n", plus, minus);
  // +1 raises the left legs' intensity (they push harder in stance: a left
  // turn) and lowers the right legs'; -1 the reverse.
  EXPECT_GT(plus, 0.05);
  EXPECT_LT(minus, -0.05);
  // Without the mirror the same weights modulate the left legs only, and
  // lowering their intensity hardly turns the robot: no right turn at -1.
  spec.low_level_mirror = false;
  mirrored_start.low_level_mirror = false;
  HierarchicalPolicy q(spec), qm(mirrored_start);
  q.SetLowLevel(ll);
  qm.SetLowLevel(ll);
  const double q_plus = TurnOf(q, 1.0), q_minus = TurnOf(qm, -1.0);
  std::printf("without the mirror: %+.4f rad and %+.4f rad\n", q_plus, q_minus);
  EXPECT_GT(q_plus, 0.05);
  EXPECT_GT(q_minus, -0.02);
}

TEST(HierarchicalPolicy, OnlyTheHighLevelSeesThePoseOnlyTheLowLevelTheImu) {
  for (PolicyMethod m : {PolicyMethod::kLatent, PolicyMethod::kExpert}) {
    HierarchicalPolicy p(Spec(m, 4));
    p.SetParameters(RandomVector(p.NumParameters(), 8));
    Rng rng(1);
    PolicyObservation a = RandomObservation(rng), b = RandomObservation(rng);
    PolicyObservation a_pose_b_imu = a;
    a_pose_b_imu.imu = b.imu;
    PolicyState s1 = p.NewState(Identity()), s2 = p.NewState(Identity());
    // The decision depends on the pose only.
    EXPECT_EQ(p.Decide(a, &s1).command, p.Decide(a_pose_b_imu, &s2).command);
    EXPECT_NE(p.Decide(a, &s1).command, p.Decide(b, &s2).command);
    // The low-level action depends on the IMU (and command), not on the pose.
    p.SetCommand(&s1, s2.command);
    PolicyObservation b_pose_a_imu = b;
    b_pose_a_imu.imu = a.imu;
    PolicyState t1 = s1, t2 = s1;
    EXPECT_EQ(p.Act(a, &t1).outputs, p.Act(b_pose_a_imu, &t2).outputs);
    EXPECT_NE(p.Act(a, &t1).outputs, p.Act(b, &t2).outputs);
  }
}

TEST(HierarchicalPolicy, StepFollowsAlgorithmOne) {
  HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 2, /*hb=*/true));
  PolicyLevel hl = p.high_level();
  hl.linear.SetBias((Eigen::VectorXd(3) << 0.2, -0.4, -1.0).finished());  // d = 100
  p.SetHighLevel(hl);
  PolicyState s = p.NewState(Identity());
  std::vector<int> decided_at;
  for (int t = 0; t < 250; ++t) {
    const PolicyStep step = p.Step(PolicyObservation{}, &s);
    if (step.decided) {
      decided_at.push_back(t);
      EXPECT_EQ(step.decision.duration_steps, 100);
      EXPECT_EQ(step.decision.command, Eigen::Vector2d(0.2, -0.4));
    }
  }
  EXPECT_EQ(decided_at, (std::vector<int>{0, 100, 200}));
  EXPECT_EQ(s.steps, 250);
  EXPECT_EQ(s.steps_left, 50);
  p.Reset(&s);
  EXPECT_EQ(s.steps_left, 0);
  EXPECT_EQ(s.steps, 0);
  EXPECT_EQ(s.command, Eigen::Vector2d::Zero());
}

TEST(HierarchicalPolicy, ZeroPolicyRunsTheDefaultGait) {
  const HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 4));
  PolicyState s = p.NewState();
  Pmtg pmtg(p.spec().pmtg);
  PmtgState tg = pmtg.InitialState();
  Rng rng(2);
  for (int t = 0; t < 50; ++t) {
    const PolicyStep step = p.Step(RandomObservation(rng), &s);
    EXPECT_EQ(step.action.outputs, Vec16::Zero());
    EXPECT_EQ(step.action.motor_angles(), pmtg.Step(Vec16::Zero(), &tg).motor_angles);
  }
}

// One policy shared by threads, each with its own state: same results as
// running alone, bit for bit.
TEST(HierarchicalPolicy, SharedAcrossThreadsIsDeterministic) {
  HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 4));
  p.SetParameters(RandomVector(p.NumParameters(), 12, 0.3));
  const ObsNormalisation norm = RandomNormalisation(13);
  auto run = [&](Eigen::VectorXd* out) {
    PolicyState s = p.NewState(norm);
    Rng rng(99);
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(8);
    for (int t = 0; t < 2000; ++t) acc += p.Step(RandomObservation(rng), &s).action.motor_angles();
    *out = acc;
  };
  Eigen::VectorXd alone, a, b;
  run(&alone);
  std::thread t1(run, &a), t2(run, &b);
  t1.join();
  t2.join();
  EXPECT_EQ(a, alone);
  EXPECT_EQ(b, alone);
}

TEST(HierarchicalPolicyDeathTest, StateOfAnotherPolicyAborts) {
  const HierarchicalPolicy a(Spec(PolicyMethod::kLatent, 4));
  const HierarchicalPolicy b(Spec(PolicyMethod::kLatent, 2));
  PolicyState s = b.NewState(Identity());
  EXPECT_DEATH(a.Act(PolicyObservation{}, &s), "was not made by NewState");
  PolicyState blank;
  EXPECT_DEATH(a.Decide(PolicyObservation{}, &blank), "was not made by NewState");
}

// The point of the default gait: a zero-initialised policy already walks
// forward in the simulation (2 s, the paper's 6 ms control step).
TEST(HierarchicalPolicy, ZeroPolicyWalksForwardInSimulation) {
  auto model = RobotModel::Create();
  MinitaurSim sim(model, SimOptions::Preset("default"));
  sim.Reset();
  const HierarchicalPolicy p(Spec(PolicyMethod::kLatent, 4));
  ASSERT_EQ(p.spec().pmtg.control_period_s, sim.options().control_period_s);
  PolicyState s = p.NewState();
  const Eigen::Vector3d start = sim.CenterOfMass();
  for (int t = 0; t < 333; ++t) {
    const BaseState base = sim.TrueBase();
    PolicyObservation o;
    o.x_m = base.position.x();
    o.y_m = base.position.y();
    o.yaw_rad = sim.TrueRollPitchYaw().z();
    o.imu = sim.Observe().Imu();
    sim.Step(p.Step(o, &s).action.motor_angles());
    ASSERT_FALSE(sim.HasFallen()) << "step " << t;
  }
  const Eigen::Vector3d moved = sim.CenterOfMass() - start;
  EXPECT_GT(moved.x(), 0.4);
  EXPECT_LT(std::abs(moved.y()), 0.1);
  EXPECT_LT(std::abs(sim.TrueRollPitchYaw().z()), 0.1);
}

}  // namespace
}  // namespace hrlq
