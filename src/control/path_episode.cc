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

PathEpisode::PathEpisode(std::shared_ptr<const Path> path, const PathEpisodeOptions& options)
    : path_(std::move(path)), options_(options), pmtg_(WithPeriod(options.pmtg, options.sim.control_period_s), "pmtg") {
  HRLQ_CHECK(path_ != nullptr, "a path episode needs a path");
  std::string err;
  if (!options_.sim.IsValid(&err)) throw FieldError("sim", 0, err);
  options_.pmtg.control_period_s = options_.sim.control_period_s;
  sim_ = std::make_unique<MinitaurSim>(RobotModel::Create(options_.sim.model), options_.sim);
  task_ = std::make_unique<PathTask>(path_, options_.task);
}

void PathEpisode::Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
  HRLQ_CHECK(obs.size() == kObsDim, "a path episode's observation has 16 values");
  const BaseState b = sim_->TrueBase();
  PolicySpec view;
  view.high_level_input = options_.input;
  const PolicyObservation o =
      PolicyView(view, *path_, b.position.head<2>(), RollPitchYaw(b.orientation)[2], sim_->Observe().Imu());
  obs[0] = o.x_m;
  obs[1] = o.y_m;
  obs[2] = std::cos(o.yaw_rad);
  obs[3] = std::sin(o.yaw_rad);
  pmtg_.Observe(pmtg_state_, obs.segment(4, kPmtgStateDim));
  obs.segment(4 + kPmtgStateDim, kImuDim) = o.imu;
}

void PathEpisode::Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs) {
  const Pose2& start = path_->start();
  sim_->Reset(start.xy.x(), start.xy.y(), start.yaw_rad, noise_seed);
  task_->Reset(sim_->CenterOfMass().head<2>());
  pmtg_.Reset(&pmtg_state_);
  steps_ = 0;
  Observe(obs);
}

PathEpisodeStep PathEpisode::Step(const Eigen::Ref<const Vec16>& action, Eigen::Ref<Eigen::VectorXd> obs) {
  HRLQ_CHECK(!task_->done(), "a path episode is not stepped once it is over");
  const PmtgOutput out = pmtg_.Step(action, &pmtg_state_);
  sim_->Step(out.motor_angles);
  ++steps_;
  const PathTaskStep ts = task_->Step(sim_->CenterOfMass().head<2>(), sim_->HasFallen(), sim_->time_s());
  PathEpisodeStep r;
  r.reward = ts.reward;
  r.termination = task_->termination();
  r.truncated = r.termination == Termination::kTimeLimit;
  r.terminated = task_->done() && !r.truncated;
  Observe(obs);
  return r;
}

HighLevelEpisode::HighLevelEpisode(std::shared_ptr<const Path> path, const HierarchicalPolicy& policy,
                                   const SimOptions& sim, const PathTaskOptions& task)
    : path_(std::move(path)), policy_(policy), state_(policy_.NewState()) {
  HRLQ_CHECK(path_ != nullptr, "a high-level episode needs a path");
  if (!policy_.HasHighLevel())
    throw InputError("policy", 0, "method",
                     "a flat policy has no high level; the high-level episode needs latent or expert");
  std::string err;
  if (!sim.IsValid(&err)) throw FieldError("sim", 0, err);
  const double a = policy_.spec().pmtg.control_period_s, b = sim.control_period_s;
  if (std::abs(a - b) > 1e-12)
    throw InputError("policy", 0, "pmtg.control_period_s",
                     fmt::format("{} s differs from the simulation's control period {} s", a, b));
  sim_ = std::make_unique<MinitaurSim>(RobotModel::Create(sim.model), sim);
  task_ = std::make_unique<PathTask>(path_, task);
}

PolicyObservation HighLevelEpisode::View() const {
  const BaseState b = sim_->TrueBase();
  return PolicyView(policy_.spec(), *path_, b.position.head<2>(), RollPitchYaw(b.orientation)[2],
                    sim_->Observe().Imu());
}

void HighLevelEpisode::Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
  HRLQ_CHECK(obs.size() == kObsDim, "a high-level observation has 4 values");
  const PolicyObservation o = View();
  obs << o.x_m, o.y_m, std::cos(o.yaw_rad), std::sin(o.yaw_rad);
}

void HighLevelEpisode::Reset(uint64_t noise_seed, Eigen::Ref<Eigen::VectorXd> obs) {
  const Pose2& start = path_->start();
  sim_->Reset(start.xy.x(), start.xy.y(), start.yaw_rad, noise_seed);
  task_->Reset(sim_->CenterOfMass().head<2>());
  state_ = policy_.NewState();  // as RunPathEpisode: a new state per episode
  steps_ = 0;
  Observe(obs);
}

HighLevelStep HighLevelEpisode::Step(const Eigen::Ref<const Eigen::VectorXd>& action, Eigen::Ref<Eigen::VectorXd> obs) {
  HRLQ_CHECK(!task_->done(), "a high-level episode is not stepped once it is over");
  const int k = policy_.spec().CommandDim();
  HRLQ_CHECK(action.size() == k + 1, "a high-level action is the command and the duration output");
  // As Decide: the command clipped, the duration from its output.
  policy_.SetCommand(&state_, action.head(k));
  const int duration =
      DurationFromOutput(action[k], policy_.spec().min_duration_steps, policy_.spec().max_duration_steps);
  HighLevelStep r;
  for (int i = 0; i < duration && !task_->done(); ++i) {
    const LowLevelAction a = policy_.Act(View(), &state_);
    sim_->Step(a.motor_angles());
    ++steps_;
    ++r.low_level_steps;
    r.reward += task_->Step(sim_->CenterOfMass().head<2>(), sim_->HasFallen(), sim_->time_s()).reward;
  }
  r.termination = task_->termination();
  r.truncated = r.termination == Termination::kTimeLimit;
  r.terminated = task_->done() && !r.truncated;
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
  Eigen::VectorXd z = obs;
  z.array() = (z.array() - norm.mean.array()) / norm.std.array();
  Eigen::VectorXd y(kPmtgActionDim);
  policy.low_level().linear.Apply(z, y);
  return y;
}

}  // namespace hrlq
