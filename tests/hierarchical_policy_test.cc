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
  HierarchicalPolicy p(Spec(PolicyMethod::kExpert));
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
