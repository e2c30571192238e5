#include "control/rollout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "task/path_io.h"

namespace hrlq {
namespace {

std::shared_ptr<const Path> Path1() {
  static const auto p = LoadPathFile(std::string(HRLQ_SOURCE_DIR) + "/paths/path1.yaml");
  return p;
}

struct Fixture {
  SimOptions sim_options;
  std::shared_ptr<const RobotModel> model = RobotModel::Create(sim_options.model);
  MinitaurSim sim{model, sim_options};
};

// A latent policy whose high level picks a duration that grows with x:
// duration output = -1 + 4 x (x in m, unnormalised), so d = 100 at the start
// and more as the robot walks forward.
HierarchicalPolicy ScriptedLatent() {
  PolicySpec spec;
  spec.method = PolicyMethod::kLatent;
  spec.latent_dim = 2;
  spec.high_level_bias = true;
  HierarchicalPolicy p(spec);
  PolicyLevel hl = p.high_level();
  RowMatrixXd w = RowMatrixXd::Zero(3, 4);
  w(2, 0) = 4.0;  // duration from x
  w(0, 1) = 1.0;  // latent 0 from y (anything)
  hl.linear.SetWeights(w);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(3);
  b(2) = -1.0;
  hl.linear.SetBias(b);
  p.SetHighLevel(hl);
  return p;
}

TEST(Rollout, HighLevelRunsExactlyWhenAlgorithmOneSays) {
  Fixture f;
  const HierarchicalPolicy policy = ScriptedLatent();
  RolloutOptions ro;
  ro.task.time_limit_s = 4.0;
  ro.record_trajectory = true;
  const RolloutResult r = RunPathEpisode(policy, policy.normalisation(), Path1(), f.sim, ro);
  ASSERT_GE(r.decisions.size(), 3u);
  EXPECT_EQ(r.decisions.front().step, 0);              // d = 0 at the start: decide at once
  EXPECT_LE(r.decisions.front().duration_steps, 102);  // x ~ 0 at the start
  for (size_t i = 0; i + 1 < r.decisions.size(); ++i) {
    // The next decision comes exactly d low-level steps later.
    EXPECT_EQ(r.decisions[i + 1].step, r.decisions[i].step + r.decisions[i].duration_steps) << i;
    // And the duration is the rescaled, clipped output of what it saw.
    const double y = -1.0 + 4.0 * r.decisions[i].x_m;
    EXPECT_EQ(r.decisions[i].duration_steps, DurationFromOutput(y, 100, 700)) << i;
  }
  EXPECT_GT(r.decisions.back().duration_steps, 100);  // the durations did change
  // The trajectory marks the same steps, and holds each command until the next decision.
  ASSERT_EQ(r.trajectory.size(), static_cast<size_t>(r.steps) + 1);
  size_t k = 0;
  for (size_t i = 1; i < r.trajectory.size(); ++i) {
    const auto& s = r.trajectory[i];
    const bool expected = k < r.decisions.size() && r.decisions[k].step + 1 == s.step;
    EXPECT_EQ(s.decided, expected) << "step " << s.step;
    if (expected) {
      EXPECT_EQ(s.duration_steps, r.decisions[k].duration_steps);
      ++k;
    }
    EXPECT_EQ(s.command, r.decisions[k - 1].command) << "step " << s.step;
  }
  EXPECT_EQ(k, r.decisions.size());
}

// Under high_level_input kPathFrame the high level sees the path frame of
// the base pose (PolicyView), and the decisions still record the world pose:
// latent 0 = arc length, latent 1 = 10 x lateral offset, d = 100.
TEST(Rollout, APathFrameHighLevelSeesArcLengthAndOffset) {
  Fixture f;
  PolicySpec spec;
  spec.method = PolicyMethod::kLatent;
  spec.latent_dim = 2;
  spec.high_level_bias = true;
  spec.high_level_input = HighLevelInput::kPathFrame;
  HierarchicalPolicy policy(spec);
  PolicyLevel hl = policy.high_level();
  RowMatrixXd w = RowMatrixXd::Zero(3, 4);
  w(0, 1) = 1.0;   // latent 0 from the arc length
  w(1, 0) = 10.0;  // latent 1 from the lateral offset
  hl.linear.SetWeights(w);
  hl.linear.SetBias(Eigen::Vector3d(0, 0, -1));
  policy.SetHighLevel(hl);
  RolloutOptions ro;
  ro.task.time_limit_s = 4.0;
  const RolloutResult r = RunPathEpisode(policy, policy.normalisation(), Path1(), f.sim, ro);
  ASSERT_GE(r.decisions.size(), 5u);
  double s_max = 0;
  for (const HighLevelRecord& d : r.decisions) {
    const PathFramePose p = Path1()->PathFrameOf(Eigen::Vector2d(d.x_m, d.y_m), d.yaw_rad);
    EXPECT_DOUBLE_EQ(d.command[0], std::clamp(p.s_m, -1.0, 1.0)) << d.step;
    EXPECT_DOUBLE_EQ(d.command[1], std::clamp(10.0 * p.lateral_m, -1.0, 1.0)) << d.step;
    EXPECT_EQ(d.duration_steps, 100);
    s_max = std::max(s_max, p.s_m);
  }
  // The robot walked, and what was recorded is the world pose, not the frame.
  EXPECT_GT(s_max, 0.02);
  const Eigen::Vector2d start = Path1()->start().xy;
  EXPECT_LT((Eigen::Vector2d(r.decisions[0].x_m, r.decisions[0].y_m) - start).norm(), 0.05);
  PolicySpec pose = spec;
  pose.high_level_input = HighLevelInput::kPose;
  const PolicyObservation o = PolicyView(pose, *Path1(), Eigen::Vector2d(1.5, -2), 0.25, Eigen::Vector4d::Ones());
  EXPECT_EQ(o.x_m, 1.5);
  EXPECT_EQ(o.y_m, -2);
  EXPECT_EQ(o.yaw_rad, 0.25);
  EXPECT_EQ(o.imu, Eigen::Vector4d::Ones());
}

TEST(Rollout, ReturnsAddUpAndTheEpisodeEnds) {
  Fixture f;
  const HierarchicalPolicy policy = ScriptedLatent();
  RolloutOptions ro;
  ro.task.time_limit_s = 2.0;
  ro.record_trajectory = true;
  ro.collect_obs_stats = true;
  const RolloutResult r = RunPathEpisode(policy, policy.normalisation(), Path1(), f.sim, ro);
  EXPECT_NE(r.termination, Termination::kRunning);
  double sum = 0;
  for (const auto& s : r.trajectory) sum += s.reward;
  EXPECT_NEAR(sum, r.episode_return, 1e-12);
  EXPECT_DOUBLE_EQ(r.trajectory.back().episode_return, r.episode_return);
  EXPECT_EQ(r.obs_stats.count(), r.steps);  // one observation per low-level step
  EXPECT_EQ(r.obs_stats.dim(), 16);
  EXPECT_GT(r.episode_return, 0.2);  // the default trot walks toward the goal
  EXPECT_GT(r.along_path_m, 0.2);
}

TEST(Rollout, FlatPolicyHasNoDecisionsAndRunsAreDeterministic) {
  Fixture f;
  PolicySpec spec;
  spec.method = PolicyMethod::kFlat;
  const HierarchicalPolicy flat(spec);
  RolloutOptions ro;
  ro.task.time_limit_s = 1.0;
  ro.record_trajectory = true;
  const RolloutResult a = RunPathEpisode(flat, flat.normalisation(), Path1(), f.sim, ro);
  const RolloutResult b = RunPathEpisode(flat, flat.normalisation(), Path1(), f.sim, ro);
  EXPECT_TRUE(a.decisions.empty());
  std::ostringstream ca, cb;
  WriteTrajectoryCsv(a.trajectory, 0, ca);
  WriteTrajectoryCsv(b.trajectory, 0, cb);
  EXPECT_EQ(ca.str(), cb.str());
  const CsvTable t = ParseNumericCsv(ca.str(), "trajectory", {"step", "t", "x", "y", "com_x", "decided", "return"});
  EXPECT_EQ(t.rows.size(), a.trajectory.size());
}

TEST(Rollout, SensorNoiseFollowsTheEpisodeSeed) {
  SimOptions o;
  o.sensors.noise_rpy_rad = 0.02;
  auto model = RobotModel::Create(o.model);
  MinitaurSim sim(model, o);
  HierarchicalPolicy policy = ScriptedLatent();
  // The low level reacts to the roll it senses (input 8: roll), so that noise matters.
  PolicyLevel ll = policy.low_level();
  RowMatrixXd w = RowMatrixXd::Zero(16, ll.linear.inputs());
  w(0, 8) = 2.0;
  ll.linear.SetWeights(w);
  policy.SetLowLevel(ll);
  RolloutOptions ro;
  ro.task.time_limit_s = 0.5;
  ro.noise_seed = 1;
  const double r1 = RunPathEpisode(policy, policy.normalisation(), Path1(), sim, ro).episode_return;
  const double r1b = RunPathEpisode(policy, policy.normalisation(), Path1(), sim, ro).episode_return;
  ro.noise_seed = 2;
  const double r2 = RunPathEpisode(policy, policy.normalisation(), Path1(), sim, ro).episode_return;
  EXPECT_EQ(r1, r1b);
  EXPECT_NE(r1, r2);
}

TEST(Rollout, ControlPeriodMismatchIsAnInputError) {
  Fixture f;
  PolicySpec spec;
  spec.pmtg.control_period_s = 0.01;
  const HierarchicalPolicy p(spec);
  EXPECT_THROW(RunPathEpisode(p, p.normalisation(), Path1(), f.sim, RolloutOptions{}), InputError);
}

// A 200-step pre-training episode of the zero expert policy under command 0.5,
// recorded, with observation statistics.
ExpertEpisodeResult ZeroExpertEpisode(bool antithetic_command) {
  Fixture f;
  PolicySpec spec;
  spec.method = PolicyMethod::kExpert;
  const HierarchicalPolicy p(spec);
  ExpertRewardOptions eo;
  eo.episode_steps = 200;
  eo.antithetic_command = antithetic_command;
  return RunExpertEpisode(p, p.normalisation(), f.sim, eo, 0.5, true, true, 0);
}

TEST(Rollout, ExpertEpisodeHoldsTheCommand) {
  const ExpertEpisodeResult r = ZeroExpertEpisode(false);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.steps, 200);
  EXPECT_EQ(r.obs_stats.count(), 200);
  ASSERT_EQ(r.trajectory.size(), 201u);
  for (const auto& s : r.trajectory) EXPECT_DOUBLE_EQ(s.command[0], 0.5);
  EXPECT_GT(r.forward_m, 0.0);  // the default trot moves forward
}

TEST(Rollout, AntitheticExpertEpisodeNegatesTheCommandHalfway) {
  const ExpertEpisodeResult r = ZeroExpertEpisode(true);
  ASSERT_EQ(r.steps, 200);
  EXPECT_EQ(r.command, 0.5);
  // Sample k holds the command of step k - 1 (sample 0: the start).
  ASSERT_EQ(r.trajectory.size(), 201u);
  for (size_t k = 0; k < r.trajectory.size(); ++k)
    EXPECT_DOUBLE_EQ(r.trajectory[k].command[0], k <= 100 ? 0.5 : -0.5) << k;
}

}  // namespace
}  // namespace hrlq

namespace hrlq {
namespace {

TEST(TrajectoryCsv, RoundTripIsBitExact) {
  Fixture f;
  const HierarchicalPolicy policy = ScriptedLatent();
  RolloutOptions ro;
  ro.task.time_limit_s = 1.0;
  ro.record_trajectory = true;
  const RolloutResult a = RunPathEpisode(policy, policy.normalisation(), Path1(), f.sim, ro);
  ASSERT_GT(a.trajectory.size(), 10u);
  std::ostringstream csv;
  WriteTrajectoryCsv(a.trajectory, 2, csv);
  const TrajectoryCsv back = ParseTrajectoryCsv(csv.str(), "traj.csv");
  EXPECT_EQ(back.command_dim, 2);
  ASSERT_EQ(back.samples.size(), a.trajectory.size());
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    const TrajectorySample &x = a.trajectory[i], &y = back.samples[i];
    ASSERT_EQ(x.step, y.step);
    ASSERT_EQ(x.t_s, y.t_s);
    ASSERT_EQ(x.base, y.base);
    ASSERT_EQ(x.rpy, y.rpy);
    ASSERT_EQ(x.com, y.com);
    ASSERT_EQ(x.imu, y.imu);
    ASSERT_EQ(x.command, y.command);
    ASSERT_EQ(x.decided, y.decided);
    ASSERT_EQ(x.duration_steps, y.duration_steps);
    ASSERT_EQ(x.motor_command, y.motor_command);
    ASSERT_EQ(x.reward, y.reward);
    ASSERT_EQ(x.episode_return, y.episode_return);
    ASSERT_EQ(x.progress, y.progress);
    ASSERT_EQ(x.motor_joint, y.motor_joint);
    ASSERT_EQ(x.knee_joint, y.knee_joint);
  }
  EXPECT_TRUE(back.has_joint_angles);
  EXPECT_NE(back.samples.back().knee_joint, Vec8::Zero());
  EXPECT_EQ(back.Decisions().size(), a.decisions.size());
  // Written again, the same bytes.
  std::ostringstream again;
  WriteTrajectoryCsv(back.samples, back.command_dim, again);
  EXPECT_EQ(again.str(), csv.str());
}

std::string Header(int k) {
  std::ostringstream o;
  WriteTrajectoryCsv({}, k, o);
  return o.str();
}

TEST(TrajectoryCsv, BadFilesAreNamed) {
  try {
    ParseTrajectoryCsv(Header(2), "empty.csv");
    FAIL() << "no rows accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "empty.csv");
    EXPECT_NE(std::string(e.what()).find("no rows"), std::string::npos);
  }
  // A missing column.
  std::string h = Header(0);
  const size_t at = h.find(",com_y");
  std::string no_com = h.substr(0, at) + h.substr(at + 6);
  try {
    ParseTrajectoryCsv(no_com, "nocom.csv");
    FAIL() << "missing column accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("com_y"), std::string::npos) << e.what();
  }
  // A gap in the command columns.
  std::string gap = Header(3);
  gap.replace(gap.find("cmd_1,"), 6, "cmd_9,");
  EXPECT_THROW(ParseTrajectoryCsv(gap, "gap.csv"), InputError);
}

TEST(TrajectoryCsv, ExtraColumnsAreIgnored) {
  Fixture f;
  PolicySpec spec;
  spec.method = PolicyMethod::kFlat;
  const HierarchicalPolicy flat(spec);
  RolloutOptions ro;
  ro.task.time_limit_s = 0.1;
  ro.record_trajectory = true;
  const RolloutResult a = RunPathEpisode(flat, flat.normalisation(), Path1(), f.sim, ro);
  std::ostringstream csv;
  WriteTrajectoryCsv(a.trajectory, 0, csv);
  std::istringstream in(csv.str());
  std::string line, with_extra;
  bool header = true;
  while (std::getline(in, line)) {
    with_extra += line + (header ? ",joint_extra\n" : ",1.5\n");
    header = false;
  }
  const TrajectoryCsv back = ParseTrajectoryCsv(with_extra, "extra.csv");
  EXPECT_EQ(back.samples.size(), a.trajectory.size());
  EXPECT_EQ(back.command_dim, 0);
  EXPECT_TRUE(back.has_joint_angles);
  // A file from before the joint angles (its first 27 columns) still reads.
  std::istringstream in2(csv.str());
  std::string older;
  while (std::getline(in2, line)) {
    size_t pos = 0;
    for (int c = 0; c < 27; ++c) pos = line.find(',', pos) + 1;
    older += line.substr(0, pos - 1) + "\n";
  }
  const TrajectoryCsv old = ParseTrajectoryCsv(older, "older.csv");
  EXPECT_FALSE(old.has_joint_angles);
  EXPECT_EQ(old.samples.size(), a.trajectory.size());
}

}  // namespace
}  // namespace hrlq

namespace hrlq {
namespace {

TEST(FixedCommandEpisode, HoldsTheCommandFromTheStartPose) {
  Fixture f;
  HierarchicalPolicy policy = ScriptedLatent();
  // The low level reads latent 0 (input 12) into every output.
  PolicyLevel ll = policy.low_level();
  RowMatrixXd w = RowMatrixXd::Zero(16, ll.linear.inputs());
  for (int o = 0; o < 16; ++o) w(o, 12) = 0.5;
  ll.linear.SetWeights(w);
  policy.SetLowLevel(ll);
  Pose2 start;
  start.xy = {1.0, -2.0};
  start.yaw_rad = 0.7;
  const Eigen::Vector2d plus(1.0, 0.0), minus(-1.0, 0.0);
  const FixedCommandEpisode a = RunFixedCommandEpisode(policy, policy.normalisation(), f.sim, plus, 150, start, 3);
  const FixedCommandEpisode b = RunFixedCommandEpisode(policy, policy.normalisation(), f.sim, minus, 150, start, 3);
  const FixedCommandEpisode a2 = RunFixedCommandEpisode(policy, policy.normalisation(), f.sim, plus, 150, start, 3);
  ASSERT_EQ(a.trajectory.size(), static_cast<size_t>(a.steps) + 1);
  EXPECT_NEAR(a.trajectory[0].base.x(), 1.0, 0.01);  // after settling
  EXPECT_NEAR(a.trajectory[0].base.y(), -2.0, 0.01);
  EXPECT_NEAR(a.trajectory[0].rpy[2], 0.7, 0.05);
  for (const TrajectorySample& s : a.trajectory) ASSERT_EQ(s.command, Eigen::VectorXd(plus));
  for (const TrajectorySample& s : a.trajectory) ASSERT_FALSE(s.decided);
  // The command matters; the same command repeats exactly.
  EXPECT_NE(a.trajectory.back().base, b.trajectory.back().base);
  EXPECT_EQ(a.trajectory.back().base, a2.trajectory.back().base);
}

}  // namespace
}  // namespace hrlq
