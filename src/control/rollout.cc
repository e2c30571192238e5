#include "control/rollout.h"

#include <fmt/format.h>

#include <cmath>

#include "core/csv.h"
#include "core/error.h"

namespace hrlq {
namespace {

PolicyObservation Observe(const MinitaurSim& sim) {
  const BaseState b = sim.TrueBase();
  PolicyObservation o;
  o.x_m = b.position.x();
  o.y_m = b.position.y();
  o.yaw_rad = RollPitchYaw(b.orientation)[2];
  o.imu = sim.Observe().Imu();
  return o;
}

TrajectorySample Sample(const MinitaurSim& sim, int64_t step, const PolicyObservation& o,
                        const Eigen::VectorXd& command) {
  TrajectorySample s;
  s.step = step;
  s.t_s = sim.time_s();
  s.base = sim.TrueBase().position;
  s.rpy = sim.TrueRollPitchYaw();
  s.com = sim.CenterOfMass().head<2>();
  s.imu = o.imu;
  s.command = command;
  s.motor_angle = sim.TrueMotorAngles();
  s.motor_velocity = sim.TrueMotorVelocities();
  s.motor_torque = sim.AppliedTorques();
  s.motor_joint = sim.world().MotorJointAngles();
  s.knee_joint = sim.world().KneeJointAngles();
  return s;
}

}  // namespace

void CheckControlPeriod(const HierarchicalPolicy& policy, const MinitaurSim& sim) {
  const double a = policy.spec().pmtg.control_period_s, b = sim.options().control_period_s;
  if (std::abs(a - b) > 1e-12)
    throw InputError("policy", 0, "pmtg.control_period_s",
                     fmt::format("{} s differs from the simulation's control period {} s", a, b));
}

PolicyObservation PolicyView(const PolicySpec& spec, const Path& path, const Eigen::Vector2d& xy, double yaw_rad,
                             const Eigen::Vector4d& imu) {
  if (spec.high_level_input == HighLevelInput::kPose) return {xy.x(), xy.y(), yaw_rad, imu};
  const PathFramePose f = path.PathFrameOf(xy, yaw_rad);
  return {f.lateral_m, f.s_m, f.heading_error_rad, imu};
}

RolloutResult RunPathEpisode(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                             std::shared_ptr<const Path> path_ptr, MinitaurSim& sim, const RolloutOptions& options) {
  const Path& path = *path_ptr;
  CheckControlPeriod(policy, sim);
  RolloutResult r;
  if (options.collect_obs_stats) r.obs_stats = RunningStats(policy.ObsStatsDim());
  const Pose2& start = path.start();
  sim.Reset(start.xy.x(), start.xy.y(), start.yaw_rad, options.noise_seed);
  PathTask task(path_ptr, options.task);
  task.Reset(sim.CenterOfMass().head<2>());
  PolicyState state = policy.NewState(norm);
  Eigen::VectorXd raw(policy.ObsStatsDim());
  if (options.record_trajectory) {
    const PolicyObservation o0 = Observe(sim);
    TrajectorySample s = Sample(sim, 0, o0, state.command);
    s.progress = task.progress();
    r.trajectory.push_back(s);
  }
  while (!task.done()) {
    const PolicyObservation world = Observe(sim);
    const PolicyObservation o =
        PolicyView(policy.spec(), path, Eigen::Vector2d(world.x_m, world.y_m), world.yaw_rad, world.imu);
    if (options.collect_obs_stats) {
      policy.RawObservation(o, state, raw);
      r.obs_stats.Push(raw);
    }
    const PolicyStep step = policy.Step(o, &state);
    if (step.decided) {
      HighLevelRecord d;
      d.step = state.steps - 1;
      d.t_s = sim.time_s();
      d.x_m = world.x_m;
      d.y_m = world.y_m;
      d.yaw_rad = world.yaw_rad;
      d.command = step.decision.command;
      d.duration_steps = step.decision.duration_steps;
      r.decisions.push_back(std::move(d));
    }
    sim.Step(step.action.motor_angles());
    const PathTaskStep ts = task.Step(sim.CenterOfMass().head<2>(), sim.HasFallen(), sim.time_s());
    if (options.record_trajectory) {
      TrajectorySample s = Sample(sim, state.steps, o, state.command);
      s.decided = step.decided;
      s.duration_steps = step.decided ? step.decision.duration_steps : 0;
      s.motor_command = step.action.motor_angles();
      s.reward = ts.reward;
      s.episode_return = task.episode_return();
      s.progress = task.progress();
      r.trajectory.push_back(std::move(s));
    }
  }
  r.episode_return = task.episode_return();
  r.steps = state.steps;
  r.duration_s = sim.time_s();
  r.termination = task.termination();
  r.reached_goal = r.termination == Termination::kGoal;
  r.progress = r.reached_goal ? 1.0 : task.progress();
  r.along_path_m = task.along_path_m();
  return r;
}

ExpertEpisodeResult RunExpertEpisode(const HierarchicalPolicy& policy, const ObsNormalisation& norm, MinitaurSim& sim,
                                     const ExpertRewardOptions& options, double command, bool collect_obs_stats,
                                     bool record_trajectory, uint64_t noise_seed) {
  HRLQ_CHECK(policy.method() == PolicyMethod::kExpert, "expert episodes need an expert policy");
  CheckControlPeriod(policy, sim);
  ExpertEpisodeResult r;
  r.command = command;
  if (collect_obs_stats) r.obs_stats = RunningStats(policy.ObsStatsDim());
  sim.Reset(0, 0, 0, noise_seed);
  PolicyState state = policy.NewState(norm);
  policy.SetCommand(&state, Eigen::VectorXd::Constant(1, command));
  ExpertSteeringReward reward(options, command);
  PolicyObservation o = Observe(sim);
  reward.Reset(o.x_m, o.y_m, o.yaw_rad);
  Eigen::VectorXd raw(policy.ObsStatsDim());
  if (record_trajectory) r.trajectory.push_back(Sample(sim, 0, o, state.command));
  for (int i = 0; i < options.episode_steps; ++i) {
    const double l = ExpertCommandAt(options, command, i);
    if (l != reward.command()) {  // antithetic_command: the second half
      policy.SetCommand(&state, Eigen::VectorXd::Constant(1, l));
      reward.SetCommand(l);
    }
    if (collect_obs_stats) {
      policy.RawObservation(o, state, raw);
      r.obs_stats.Push(raw);
    }
    const LowLevelAction a = policy.Act(o, &state);
    sim.Step(a.motor_angles());
    const PolicyObservation next = Observe(sim);
    const ExpertRewardTerms terms = reward.Step(next.x_m, next.y_m, next.yaw_rad);
    r.episode_return += terms.reward;
    r.mean_steering += terms.steering;
    r.forward_m += terms.r_fw;
    ++r.steps;
    if (record_trajectory) {
      TrajectorySample s = Sample(sim, r.steps, o, state.command);
      s.motor_command = a.motor_angles();
      s.reward = terms.reward;
      s.episode_return = r.episode_return;
      r.trajectory.push_back(std::move(s));
    }
    o = next;
    if (sim.HasFallen()) {
      r.fell = true;
      break;
    }
  }
  if (r.steps > 0) r.mean_steering /= static_cast<double>(r.steps);
  return r;
}

FixedCommandEpisode RunFixedCommandEpisode(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                                           MinitaurSim& sim, const Eigen::Ref<const Eigen::VectorXd>& command,
                                           int steps, const Pose2& start, uint64_t noise_seed) {
  HRLQ_CHECK(policy.method() != PolicyMethod::kFlat, "a flat policy has no command");
  HRLQ_CHECK(command.size() == policy.spec().CommandDim(), "command of the wrong dimension");
  CheckControlPeriod(policy, sim);
  FixedCommandEpisode r;
  sim.Reset(start.xy.x(), start.xy.y(), start.yaw_rad, noise_seed);
  PolicyState state = policy.NewState(norm);
  policy.SetCommand(&state, command);
  PolicyObservation o = Observe(sim);
  r.trajectory.reserve(static_cast<size_t>(steps) + 1);
  r.trajectory.push_back(Sample(sim, 0, o, state.command));
  for (int i = 0; i < steps; ++i) {
    const LowLevelAction a = policy.Act(o, &state);
    sim.Step(a.motor_angles());
    ++r.steps;
    TrajectorySample s = Sample(sim, r.steps, o, state.command);
    s.motor_command = a.motor_angles();
    r.trajectory.push_back(std::move(s));
    o = Observe(sim);
    if (sim.HasFallen()) {
      r.fell = true;
      break;
    }
  }
  return r;
}

namespace {
// The trajectory CSV's columns, in order: the writer's header, and (without
// the command and joint-angle columns, which vary or are optional) what the
// reader requires.
std::vector<std::string> TrajectoryHeader(int command_dim, bool joint_angles) {
  std::vector<std::string> h = {"step", "t",     "x",     "y",        "z",         "roll",          "pitch",
                                "yaw",  "com_x", "com_y", "imu_roll", "imu_pitch", "imu_roll_rate", "imu_pitch_rate"};
  for (int i = 0; i < command_dim; ++i) h.push_back(fmt::format("cmd_{}", i));
  h.push_back("decided");
  h.push_back("duration_steps");
  for (int i = 0; i < 8; ++i) h.push_back(fmt::format("motor_cmd_{}", i));
  h.push_back("reward");
  h.push_back("return");
  h.push_back("progress");
  if (joint_angles) {
    for (int i = 0; i < 8; ++i) h.push_back(fmt::format("motor_joint_{}", i));
    for (int i = 0; i < 8; ++i) h.push_back(fmt::format("knee_joint_{}", i));
  }
  return h;
}
}  // namespace

void WriteTrajectoryCsv(const std::vector<TrajectorySample>& traj, int command_dim, std::ostream& out) {
  const std::vector<std::string> h = TrajectoryHeader(command_dim, /*joint_angles=*/true);
  CsvWriter w(out, h);
  std::vector<double> row;
  for (const auto& s : traj) {
    row.clear();
    row.insert(row.end(), {static_cast<double>(s.step), s.t_s, s.base.x(), s.base.y(), s.base.z(), s.rpy[0], s.rpy[1],
                           s.rpy[2], s.com.x(), s.com.y(), s.imu[0], s.imu[1], s.imu[2], s.imu[3]});
    for (int i = 0; i < command_dim; ++i) row.push_back(i < s.command.size() ? s.command[i] : 0.0);
    row.push_back(s.decided ? 1.0 : 0.0);
    row.push_back(static_cast<double>(s.duration_steps));
    for (int i = 0; i < 8; ++i) row.push_back(s.motor_command[i]);
    row.push_back(s.reward);
    row.push_back(s.episode_return);
    row.push_back(s.progress);
    for (int i = 0; i < 8; ++i) row.push_back(s.motor_joint[i]);
    for (int i = 0; i < 8; ++i) row.push_back(s.knee_joint[i]);
    w.Row(row);
  }
}

namespace {

const std::vector<std::string>& TrajectoryColumns() {
  static const std::vector<std::string> cols = TrajectoryHeader(0, /*joint_angles=*/false);
  return cols;
}

TrajectoryCsv FromTable(const CsvTable& t) {
  TrajectoryCsv out;
  out.source = t.source;
  if (t.rows.empty()) throw InputError(t.source, 0, "", "no rows (a trajectory needs at least the state at t = 0)");
  while (t.HasColumn(fmt::format("cmd_{}", out.command_dim))) ++out.command_dim;
  for (const std::string& h : t.header) {
    if (!h.starts_with("cmd_")) continue;
    bool known = false;
    for (int i = 0; i < out.command_dim; ++i) known = known || h == fmt::format("cmd_{}", i);
    if (!known)
      throw InputError(t.source, 1, h,
                       fmt::format("command columns must be cmd_0 .. cmd_{{k-1}} without gaps; found {} after cmd_{}",
                                   h, out.command_dim - 1));
  }
  auto col = [&t](const char* name) { return t.Column(name); };
  const size_t c_step = col("step"), c_t = col("t"), c_x = col("x"), c_y = col("y"), c_z = col("z"),
               c_roll = col("roll"), c_pitch = col("pitch"), c_yaw = col("yaw"), c_cx = col("com_x"),
               c_cy = col("com_y"), c_dec = col("decided"), c_dur = col("duration_steps"), c_r = col("reward"),
               c_ret = col("return"), c_prog = col("progress");
  const size_t c_imu[4] = {col("imu_roll"), col("imu_pitch"), col("imu_roll_rate"), col("imu_pitch_rate")};
  size_t c_motor[8];
  for (int i = 0; i < 8; ++i) c_motor[i] = t.Column(fmt::format("motor_cmd_{}", i));
  out.has_joint_angles = t.HasColumn("motor_joint_0");
  size_t c_mj[8] = {}, c_kj[8] = {};
  if (out.has_joint_angles)
    for (int i = 0; i < 8; ++i) {
      c_mj[i] = t.Column(fmt::format("motor_joint_{}", i));
      c_kj[i] = t.Column(fmt::format("knee_joint_{}", i));
    }
  std::vector<size_t> c_cmd(out.command_dim);
  for (int i = 0; i < out.command_dim; ++i) c_cmd[i] = t.Column(fmt::format("cmd_{}", i));
  out.samples.reserve(t.rows.size());
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const std::vector<double>& v = t.rows[r];
    TrajectorySample s;
    // Range first: converting a double outside the integer's range is undefined.
    if (!(std::abs(v[c_step]) <= 9.0e15) || !(std::abs(v[c_dur]) <= 1.0e9))
      throw InputError(t.source, t.line_of_row[r], std::abs(v[c_step]) <= 9.0e15 ? "duration_steps" : "step",
                       "out of range (at most 9e15 steps, 1e9 for a duration)");
    s.step = static_cast<int64_t>(v[c_step]);
    if (static_cast<double>(s.step) != v[c_step] || v[c_dec] != std::round(v[c_dec]) ||
        v[c_dur] != std::round(v[c_dur]))
      throw InputError(t.source, t.line_of_row[r], "", "step, decided and duration_steps must be whole numbers");
    if (r > 0 && s.step <= out.samples.back().step)
      throw InputError(t.source, t.line_of_row[r], "step", "steps must increase");
    s.t_s = v[c_t];
    s.base = {v[c_x], v[c_y], v[c_z]};
    s.rpy = {v[c_roll], v[c_pitch], v[c_yaw]};
    s.com = {v[c_cx], v[c_cy]};
    for (int i = 0; i < 4; ++i) s.imu[i] = v[c_imu[i]];
    s.command.resize(out.command_dim);
    for (int i = 0; i < out.command_dim; ++i) s.command[i] = v[c_cmd[i]];
    s.decided = v[c_dec] != 0;
    s.duration_steps = static_cast<int>(v[c_dur]);
    for (int i = 0; i < 8; ++i) s.motor_command[i] = v[c_motor[i]];
    s.reward = v[c_r];
    s.episode_return = v[c_ret];
    s.progress = v[c_prog];
    if (out.has_joint_angles)
      for (int i = 0; i < 8; ++i) s.motor_joint[i] = v[c_mj[i]], s.knee_joint[i] = v[c_kj[i]];
    out.samples.push_back(std::move(s));
  }
  return out;
}

}  // namespace

std::vector<const TrajectorySample*> TrajectoryCsv::Decisions() const {
  std::vector<const TrajectorySample*> d;
  for (const TrajectorySample& s : samples)
    if (s.decided) d.push_back(&s);
  return d;
}

TrajectoryCsv ReadTrajectoryCsv(const std::filesystem::path& path) {
  return FromTable(ReadNumericCsv(path, TrajectoryColumns()));
}

TrajectoryCsv ParseTrajectoryCsv(const std::string& text, const std::string& source) {
  return FromTable(ParseNumericCsv(text, source, TrajectoryColumns()));
}

}  // namespace hrlq
