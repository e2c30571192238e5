#include "control/path_episode.h"

#include <fmt/format.h>

#include <cmath>

#include "control/rollout.h"
#include "core/error.h"
#include "sim/robot_model.h"

namespace hrlq {
namespace {
PmtgOptions WithPeriod(PmtgOptions p, double period_s) {
  p.control_period_s = period_s;
  return p;
}
}  // namespace

PathTaskEpisode::PathTaskEpisode(std::shared_ptr<const Path> path, const SimOptions& sim, const PathTaskOptions& task)
    : path_(std::move(path)) {
  HRLQ_CHECK(path_ != nullptr, "a path episode needs a path");
  std::string err;
  if (!sim.IsValid(&err)) throw FieldError("sim", 0, err);
  sim_ = std::make_unique<MinitaurSim>(RobotModel::Create(sim.model), sim);
  task_ = std::make_unique<PathTask>(path_, task);
}

void PathTaskEpisode::ResetTask(uint64_t noise_seed) {
  const Pose2& start = path_->start();
  sim_->Reset(start.xy.x(), start.xy.y(), start.yaw_rad, noise_seed);
  task_->Reset(sim_->CenterOfMass().head<2>());
  steps_ = 0;
}

double PathTaskEpisode::StepTask(const Vec8& motor_angles) {
  HRLQ_CHECK(!task_->done(), "a path episode is not stepped once it is over");
  sim_->Step(motor_angles);
  ++steps_;
  return task_->Step(sim_->CenterOfMass().head<2>(), sim_->HasFallen(), sim_->time_s()).reward;
}

void PathTaskEpisode::Finish(PathEpisodeStep* r) const {
  r->termination = task_->termination();
  r->truncated = r->termination == Termination::kTimeLimit;
  r->terminated = task_->done() && !r->truncated;
}

PolicyObservation PathTaskEpisode::View(const PolicySpec& view) const {
  const BaseState b = sim_->TrueBase();
  return PolicyView(view, *path_, b.position.head<2>(), RollPitchYaw(b.orientation)[2], sim_->Observe().Imu());
}

PathEpisode::PathEpisode(std::shared_ptr<const Path> path, const PathEpisodeOptions& options)
    : PathTaskEpisode(std::move(path), options.sim, options.task),
      pmtg_(WithPeriod(options.pmtg, options.sim.control_period_s), "pmtg") {
  view_.high_level_input = options.input;
}

void PathEpisode::Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
  HRLQ_CHECK(obs.size() == kObsDim, "a path episode's observation has 16 values");
  const PolicyObservation o = View(view_);
  obs[0] = o.x_m;
  obs[1] = o.y_m;
  obs[2] = std::cos(o.yaw_rad);
  obs[3] = std::sin(o.yaw_rad);
  pmtg_.Observe(pmtg_state_, obs.segment(4, kPmtgStateDim));
  obs.segment(4 + kPmtgStateDim, kImuDim) = o.imu;
}

void PathEpisode::Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs) {
  ResetTask(noise_seed);
  pmtg_.Reset(&pmtg_state_);
  Observe(obs);
}

PathEpisodeStep PathEpisode::Step(const Eigen::Ref<const Vec16>& action, Eigen::Ref<Eigen::VectorXd> obs) {
  PathEpisodeStep r;
  r.reward = StepTask(pmtg_.Step(action, &pmtg_state_).motor_angles);
  r.low_level_steps = 1;
  Finish(&r);
  Observe(obs);
  return r;
}

HighLevelEpisode::HighLevelEpisode(std::shared_ptr<const Path> path, const HierarchicalPolicy& policy,
                                   const SimOptions& sim, const PathTaskOptions& task)
    : PathTaskEpisode(std::move(path), sim, task), policy_(policy), state_(policy_.NewState()) {
  if (!policy_.HasHighLevel())
    throw InputError("policy", 0, "method",
                     "a flat policy has no high level; the high-level episode needs latent or expert");
  CheckControlPeriod(policy_, this->sim());
}

void HighLevelEpisode::Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
  HRLQ_CHECK(obs.size() == kObsDim, "a high-level observation has 4 values");
  const PolicyObservation o = View(policy_.spec());
  obs << o.x_m, o.y_m, std::cos(o.yaw_rad), std::sin(o.yaw_rad);
}

void HighLevelEpisode::Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs) {
  ResetTask(noise_seed);
  state_ = policy_.NewState();  // as RunPathEpisode: a new state per episode
  Observe(obs);
}

PathEpisodeStep HighLevelEpisode::Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                                       Eigen::Ref<Eigen::VectorXd> obs) {
  const int k = policy_.spec().CommandDim();
  HRLQ_CHECK(action.size() == k + 1, "a high-level action is the command and the duration output");
  // As Decide: the command clipped, the duration from its output.
  policy_.SetCommand(&state_, action.head(k));
  const int duration =
      DurationFromOutput(action[k], policy_.spec().min_duration_steps, policy_.spec().max_duration_steps);
  PathEpisodeStep r;
  for (int i = 0; i < duration && !done(); ++i) {
    r.reward += StepTask(policy_.Act(View(policy_.spec()), &state_).motor_angles());
    ++r.low_level_steps;
  }
  Finish(&r);
  Observe(obs);
  return r;
}

Eigen::VectorXd HighLevelOutputs(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                                 const Eigen::Ref<const Eigen::VectorXd>& obs) {
  if (!policy.HasHighLevel()) throw InputError("policy", 0, "method", "a flat policy has no high level");
  HRLQ_CHECK(obs.size() == kHighLevelObsDim, "a high level reads 4 values");
  Eigen::VectorXd z(kHighLevelObsDim), y(policy.spec().HighLevelOutputs());
  NormaliseObservation(obs, norm.mean.head(kHighLevelObsDim), norm.std.head(kHighLevelObsDim), z);
  policy.high_level().linear.Apply(z, y);
  return y;
}

Vec16 FlatLowLevelOutputs(const HierarchicalPolicy& policy, const ObsNormalisation& norm,
                          const Eigen::Ref<const Eigen::VectorXd>& obs) {
  if (policy.method() != PolicyMethod::kFlat)
    throw InputError("policy", 0, "method",
                     fmt::format("a {} policy has a high level; the low-level path episode needs a flat one",
                                 MethodName(policy.method())));
  HRLQ_CHECK(obs.size() == PathEpisode::kObsDim, "a flat policy reads 16 values");
  // As HierarchicalPolicy::Act for a flat policy: every input normalised.
  Eigen::VectorXd z(PathEpisode::kObsDim), y(kPmtgActionDim);
  NormaliseObservation(obs, norm.mean, norm.std, z);
  policy.low_level().linear.Apply(z, y);
  return y;
}

}  // namespace hrlq
